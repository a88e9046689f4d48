"""The demo: a Braitenberg e-puck exploring an arena, its coverage and path."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.outputs import save_png, write_text
from evite.params import Config, cpp_values
from evite.progress import bar


#: the demo's own scale: a few epochs in one arena
DEMO = {"experiment.arenas": ("easy",), "experiment.epochs": 3}


def run_demo(config: Config, out: str | os.PathLike, *, progress: bool = False) -> dict:
    """Runs the reactive controller for ``experiment.epochs`` epochs of ``sim.steps`` steps in the first of
    ``experiment.arenas``; writes a CSV of p1/p2 and a PNG of the paths. ``progress``: a bar of the epochs on stderr.

    Returns the batch runner's dict (p1, p2, collisions, cumulative, poses, ...).
    """
    a = arenas.load(config.experiment.arenas[0])
    epochs = config.experiment.epochs
    with bar(f"braitenberg in {a.name}", epochs, unit="epoch", enabled=progress) as b:
        result = _core.simulate(a, _core.BraitenbergController(), epochs=epochs, steps=config.sim.steps,
                                seed=config.seed, record=True, on_epoch=b.update if progress else None,
                                **cpp_values(config.sim, "world"))
    out = Path(out)
    rows = ["epoch,p1,p2,collisions"] + [
        f"{e},{result['p1'][e]},{result['p2'][e]},{result['collisions'][e]}" for e in range(epochs)
    ]
    write_text(out / "coverage.csv", "\n".join(rows) + "\n")
    plot_paths(a, result["poses"], result["cumulative"], out / "path.png")
    return result


def plot_paths(arena: _core.Arena, poses: np.ndarray, cumulative: np.ndarray, png: Path) -> None:
    """Draws the cumulative visit map and each epoch's path over the arena."""
    from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second

    x0, y0, _, _ = arena.bounds
    side = arena.square_side
    fig = Figure(figsize=(5, 5), dpi=100)
    ax = fig.add_subplot()
    visits = np.ma.masked_equal(cumulative, 0)
    ax.imshow(visits, origin="lower", extent=(x0, x0 + side, y0, y0 + side), cmap="viridis", alpha=0.6)
    arenas.draw(ax, arena, grid=False)
    for e in range(poses.shape[0]):
        ax.plot(poses[e, :, 0], poses[e, :, 1], lw=0.7)
    save_png(fig, png)
