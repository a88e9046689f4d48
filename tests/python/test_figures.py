"""Figures are drawn on their own Figure objects: the caller's matplotlib backend and pyplot are left alone."""

import subprocess
import sys

import pytest

_DRAW_EVERY_FIGURE = """
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("svg")  # the caller's own choice, which no evite figure may change
out = Path(sys.argv[1])

from evite import arenas
from evite.evolution.plots import plot_fitness
from evite.demo import plot_paths

arenas.render("easy", out / "arena.png")
arena = arenas.load("easy")
plot_paths(arena, np.zeros((1, 5, 3), np.float32), np.zeros((arena.grid, arena.grid), np.uint32), out / "path.png")
row = {"generation": 0, "best": 1.0, "mean": 0.5, "elite": 1.0, "n_s": 3, "n_a": 2}
plot_fitness([row, {**row, "generation": 1}], out / "fitness.png")
assert "matplotlib.pyplot" not in sys.modules, "a figure imported pyplot"
import matplotlib.pyplot as plt

print(matplotlib.get_backend(), plt.get_fignums())
"""


@pytest.mark.slow
def test_every_figure_leaves_the_backend_and_pyplot_as_they_were(tmp_path):
    r = subprocess.run([sys.executable, "-c", _DRAW_EVERY_FIGURE, str(tmp_path)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["svg", "[]"]
    for name in ("arena.png", "path.png", "fitness.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
