"""The demo: a Braitenberg e-puck exploring an arena, its coverage and path."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.io import atomic_path, write_text


def run_demo(*, arena: str = "easy", epochs: int = 3, steps: int = 2000, seed: int = 0, out: str | os.PathLike) -> dict:
    """Runs the reactive controller for a few epochs; writes a CSV of p1/p2 and a PNG of the paths.

    Returns the batch runner's dict (p1, p2, collisions, cumulative, poses, ...).
    """
    if epochs < 1:
        raise ValueError(f"epochs must be >= 1, got {epochs}")
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps}")
    a = arenas.load(arena)
    result = _core.simulate(a, _core.BraitenbergController(), epochs=epochs, steps=steps, seed=seed, record=True)
    out = Path(out)
    rows = ["epoch,p1,p2,collisions"] + [
        f"{e},{result['p1'][e]},{result['p2'][e]},{result['collisions'][e]}" for e in range(epochs)
    ]
    write_text(out / "coverage.csv", "\n".join(rows) + "\n")
    plot_paths(a, result["poses"], result["cumulative"], out / "path.png")
    return result


def plot_paths(arena: _core.Arena, poses: np.ndarray, cumulative: np.ndarray, png: Path) -> None:
    """Draws the cumulative visit map and each epoch's path over the arena."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x0, y0, _, _ = arena.bounds
    side = arena.square_side
    fig, ax = plt.subplots(figsize=(5, 5), dpi=100)
    visits = np.ma.masked_equal(cumulative, 0)
    ax.imshow(visits, origin="lower", extent=(x0, x0 + side, y0, y0 + side), cmap="viridis", alpha=0.6)
    arenas.draw(ax, arena, grid=False)
    for e in range(poses.shape[0]):
        ax.plot(poses[e, :, 0], poses[e, :, 1], lw=0.7)
    with atomic_path(png) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
