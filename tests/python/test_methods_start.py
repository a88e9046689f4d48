"""A run's controller made by its method, and what a method's code gets wrong, each one line naming the method."""

import pytest

from evite import arenas
from evite.cli import main
from evite.phase2.discretise import discretisation_path
from evite.phase2.explore import method_controller, run_controller
from evite.params import Config, read_toml


@pytest.fixture(scope="module")
def phase1(small_reproduction):
    config = read_toml(small_reproduction / "config.toml")
    d = small_reproduction / "phase1" / "easy"
    return config, d, discretisation_path(d, config)


def _start_and_run(phase1, method, **params):
    config, d, disc = phase1
    config = config.with_values({"experiment.methods": ("im", method),
                                 **{f"method.{method}.{k}": v for k, v in params.items()}})
    arena = arenas.load("easy")
    c = method_controller(config, method, arena=arena, phase1=d, run=0, run_seed=11, disc=disc)
    return c, run_controller(arena, c, epochs=2, steps=20, seed=11, method=method)


def test_a_plug_in_is_given_its_parameters_and_the_runs_discretisation(phase1):
    c, r = _start_and_run(phase1, "plugin_methods:spin", speed=250.0)
    assert type(c).__name__ == "Spinner" and c.speed == 250.0 and c.epochs == 2
    n_s, n_a = c.space
    assert r["decisions"].shape == (n_s, n_a) and r["decisions"][0, 1] == 40  # state 0, action 1 at every step
    c, r = _start_and_run(phase1, "plugin_methods:slow_braitenberg", cruise=200.0)
    assert type(c).__name__ == "BraitenbergController" and "decisions" not in r


@pytest.mark.parametrize("method, says", [
    ("raising", "method 'plugin_methods:raising': its factory plugin_methods:raising raised RuntimeError: no luck today "
                "("),
    ("not_a_controller", "its factory plugin_methods:not_a_controller returned a list, not a controller"),
    ("nan_wheels", "method 'plugin_methods:nan_wheels': its controller's act() returned wheels (nan, 300) at step 5 of "
                   "epoch 0"),
    ("too_fast", "its controller's act() returned wheels (1500, 300) at step 0 of epoch 0"),
    ("one_wheel", "its controller's act() must return two wheel speeds (left, right), got array([1.])"),
    ("act_raises", "method 'plugin_methods:act_raises': its controller raised ZeroDivisionError: division by zero ("),
])
def test_what_a_methods_code_gets_wrong_is_one_error_naming_the_method(phase1, method, says):
    with pytest.raises(ValueError) as e:
        _start_and_run(phase1, f"plugin_methods:{method}")
    assert says in str(e.value) and len(str(e.value).splitlines()) == 1
    if "(" in says[-1]:
        assert "plugin_methods.py:" in str(e.value)  # where in its code


@pytest.mark.slow
@pytest.mark.parametrize("method, says", [
    ("nope", "config field 'experiment.methods': unknown method 'nope'"),
    ("plugin_methods:raising", "method 'plugin_methods:raising': its factory plugin_methods:raising raised RuntimeError"),
    ("plugin_methods:nan_wheels", "method 'plugin_methods:nan_wheels': its controller's act() returned wheels (nan,"),
    ("plugin_methods:wrong_space", "method 'plugin_methods:wrong_space': its controller's decision_space() is (3, 2), "
                                   "not the discretisation's"),
])
def test_reproduce_exits_2_with_one_line_naming_the_method(tmp_path, capsys, method, says):
    args = ["reproduce", "--methods", f"im,{method}", "--arenas", "easy", "--runs", "1", "--epochs", "2", "--steps",
            "100", "--generations", "2", "--offspring", "4", "--parents", "2", "--archive-epochs", "1", "--restarts",
            "1", "--lam", "40", "--mu", "10", "--out", str(tmp_path / "o"), "--executor", "local", "--no-progress",
            "--phase1-runs", "shared", "--lineages", "1"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("evite reproduce: error: ") and says in err and len(err.splitlines()) == 1
    # an unknown name is refused before any work; the others once the phase 1 they read is there, kept for a rerun
    assert (tmp_path / "o" / "phase1" / "easy" / "archive.npz").is_file() == (method != "nope")
