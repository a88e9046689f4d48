"""The report's figures: what a reader needs to read them is on them."""

import numpy as np
import pytest

from evite import arenas
from evite.experiment import report


def _results(epochs=6, runs=3, grid=100):
    rng = np.random.default_rng(0)
    out = []
    for arena in ("easy", "maze"):
        for method in report.METHODS:
            if method == "evite_local" and arena == "easy":
                continue
            for run in range(runs):
                visits = rng.poisson(3.0, (grid, grid)) * (rng.random((grid, grid)) < 0.3)
                out.append(report.RunResult(arena=arena, method=method, run=run,
                                            p1=rng.integers(200, 1200, epochs), p2=rng.integers(50, 400, epochs),
                                            collisions=np.zeros(epochs, int), visits_early=visits // 2,
                                            visits_all=visits, n_s=10, n_a=4, measure="footprint"))
    return out


def test_fig2_says_median_and_quartiles_and_keeps_its_legend_off_the_data():
    fig = report.fig2_figure(_results())
    assert "median over 3 runs" in fig._suptitle.get_text() and "quartiles" in fig._suptitle.get_text()
    assert all(ax.get_legend() is None for ax in fig.axes)  # no legend inside a panel
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == ["Curiosity", "IM", "EvITE", "EvITE, phase 1 on this arena",
                                                          "Braitenberg", "random actions"]
    # the legend lies below every panel
    fig.canvas.draw()
    top = legend.get_window_extent().y1
    assert all(top <= ax.get_window_extent().y0 for ax in fig.axes)


@pytest.mark.slow
def test_fig3_has_a_log_colour_bar_walls_axes_in_metres_and_epoch_titles():
    results = _results()
    fig = report.fig3_figure(results, early_epoch=2)
    bars = [ax for ax in fig.axes if "visits per square" in ax.get_ylabel()]
    assert len(bars) == 1 and "log scale" in bars[0].get_ylabel() and "3 runs" in bars[0].get_ylabel()
    panels = [ax for ax in fig.axes if ax not in bars]
    assert len(panels) == len(report.METHODS) * 4
    titles = [ax.get_title() for ax in panels]
    assert sum(t.endswith("after 2 epochs") for t in titles) == sum(t.endswith("after 6 epochs") for t in titles) == \
        2 * len(report.METHODS)
    walls = {"easy": len(arenas.load("easy").walls), "maze": len(arenas.load("maze").walls)}
    for ax, title in zip(panels, titles):
        name = title.split(",")[-1].split(":")[0].strip()
        # every wall drawn over the map, as one collection of segments
        (drawn,) = [c for c in ax.collections if hasattr(c, "get_segments")]
        np.testing.assert_array_equal(np.asarray(drawn.get_segments()).reshape(-1, 4), np.asarray(arenas.load(name).walls))
        assert len(drawn.get_segments()) == walls[name]
        side = arenas.load(name).square_side
        assert ax.get_xlim() == pytest.approx((0.0, side)) and ax.get_ylim() == pytest.approx((0.0, side))
    assert panels[-1].get_xlabel() == "x (m)" and panels[0].get_ylabel() == "y (m)"
    # the colours are visits on a log scale, one scale for every panel
    images = [im for ax in panels for im in ax.get_images()]
    assert len({id(im.norm) for im in images}) == 1
    assert type(images[0].norm).__name__ == "LogNorm"


@pytest.mark.slow
def test_figures_leave_matplotlibs_global_state_alone(tmp_path):
    import matplotlib
    import matplotlib.pyplot as plt

    backend, figures = matplotlib.get_backend(), plt.get_fignums()
    report.fig2(_results(), tmp_path / "fig2.png")
    report.fig3(_results(), tmp_path / "fig3.png", early_epoch=2)
    assert matplotlib.get_backend() == backend and plt.get_fignums() == figures
    assert (tmp_path / "fig3.png").read_bytes()[:4] == b"\x89PNG"
