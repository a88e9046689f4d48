"""The replay page's file: its arrays' encoding, what it holds inline, and its size."""

import math
import re

import numpy as np
import pytest

from evite.viewer.page import exact, page_data, page_html, quantised, unpacked


def test_a_quantised_array_comes_back_within_half_a_step_of_its_range():
    rng = np.random.default_rng(0)
    for a in (rng.uniform(-3.2, 3.2, (500, 3)), rng.uniform(0, 4095, (100, 8)), np.full(7, 0.25), np.zeros((0, 2))):
        spec = quantised(a)
        back = unpacked(spec)
        assert back.shape == a.shape
        if a.size:
            assert np.abs(back - a).max() <= (a.max() - a.min()) / 65535 / 2 + 1e-12
    with pytest.raises(ValueError, match="non-finite"):
        quantised(np.array([1.0, np.nan]))


def test_an_exact_array_comes_back_as_it_was_and_one_that_does_not_fit_is_refused():
    a = np.array([[-1, 0, 2], [32767, -32768, 5]])
    assert (unpacked(exact(a, "int16")) == a).all()
    assert (unpacked(exact(np.arange(10**6, 10**6 + 5))) == np.arange(10**6, 10**6 + 5)).all()
    with pytest.raises(ValueError, match="exceed int16"):
        exact(np.array([40000]), "int16")


def _panel(steps: int, n_a: int, seed: int, label: str = "EvITE", dt: float = 0.032) -> dict:
    """A panel of random data: what no compression helps, so its size is the page's most."""
    rng = np.random.default_rng(seed)
    u = lambda *shape: quantised(rng.uniform(0, 1, shape))  # noqa: E731
    arrays = {"x": u(steps + 1), "y": u(steps + 1), "theta": u(steps + 1), "ir": u(steps, 8), "ray": u(steps, 8),
              "wheels": u(steps, 2), "score": u(steps), "q": u(steps, n_a), "stay": u(steps, n_a),
              "decision": exact(rng.integers(-1, 1000, (steps, 3)), "int16"),
              "counts": exact(rng.integers(0, 10**4, (steps + 1, 3))), "visits": exact(rng.integers(0, 10**5, (100, 100)))}
    return {"label": label, "method": "evite", "arena": {"name": "easy", "walls": [[0, 0, 1, 0]], "bounds": [0, 0, 1, 1],
                                                        "grid": 100, "square": 1.0},
            "run": 0, "epoch": 0, "epochs": 1, "seed": "1", "steps": steps, "dt": dt, "p1": 1, "p2": 1, "collisions": 0,
            "checked": "", "learns": True, "n_a": n_a, "q_max": math.log(24), "arrays": arrays}


def test_one_epoch_of_three_methods_stays_under_3_mb_even_with_the_most_actions_and_no_redundancy():
    from evite import _core
    from evite.params import Config

    steps = Config().sim.steps
    n_a = _core.Controller.MAX_ACTION_CLUSTERS
    text = page_html([_panel(steps, n_a, k) for k in range(3)], title="size")
    assert len(text.encode()) < 3_000_000
    assert len(text.encode()) > 3 * steps * (2 * n_a) * 2  # the rows are there, not dropped


def test_the_page_loads_nothing_from_outside_and_its_data_reads_back():
    text = page_html([_panel(50, 4, 1, label="</script><b>x")], title="a & b")
    # no external resource: no src or href attribute, no stylesheet link, no URL
    assert not re.search(r"\b(src|href)\s*=", text) and "<link" not in text and "://" not in text
    assert "<title>a &amp; b</title>" in text
    # a label cannot close the data's element early
    assert text.count("</script>") == 2
    assert page_data(text)["panels"][0]["label"] == "</script><b>x"


def test_panels_of_different_control_steps_are_refused_and_the_page_names_its_step():
    with pytest.raises(ValueError, match="control steps must be equal"):
        page_html([_panel(50, 4, 1), _panel(50, 4, 2, dt=0.064)], title="t")
    text = page_html([_panel(50, 4, 1, dt=0.064), _panel(50, 4, 2, dt=0.064)], title="t")
    assert "one control step of 64 ms" in text and page_data(text)["robot"]["dt"] == 0.064


def test_panels_of_different_lengths_are_refused():
    with pytest.raises(ValueError, match="as many steps"):
        page_html([_panel(50, 4, 1), _panel(60, 4, 2)], title="t")
    with pytest.raises(ValueError, match="not an evite replay page"):
        page_data("<html></html>")
