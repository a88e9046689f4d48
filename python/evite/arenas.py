"""Arena files: finding them, checking their free space, drawing them.

An arena is read by the C++ loader (``evite._core.load_arena``), the same code
the standalone binary uses; this module adds the checks and pictures.
"""

from __future__ import annotations

import functools
import hashlib
import os
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from evite import _core
from evite.outputs import save_png

ARENA_NAMES = ("easy", "graph", "maze")


def arenas_dir() -> Path:
    """The folder holding the shipped arena files."""
    packaged = Path(str(resources.files("evite"))) / "arenas"
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / "arenas"


def search_dirs() -> list[Path]:
    """Where arena names are looked up: ``$EVITE_ARENAS`` (if set), then the shipped arenas."""
    dirs = [Path(os.environ["EVITE_ARENAS"])] if os.environ.get("EVITE_ARENAS") else []
    return dirs + [arenas_dir()]


def arena_path(name_or_path: str | os.PathLike) -> Path:
    """Resolves an arena's name (``easy``, looked up in :func:`search_dirs`) or a path to an ``.arena`` file.

    Raises:
        FileNotFoundError: naming the arena and the names known.
    """
    p = Path(name_or_path)
    if p.suffix == ".arena" or os.sep in str(name_or_path) or p.exists():
        if p.is_dir():
            raise ValueError(f"{p}: is a directory, not an arena file")
        if not p.exists():
            raise FileNotFoundError(f"unknown arena '{name_or_path}': no such file")
        return p
    for d in search_dirs():
        f = d / f"{name_or_path}.arena"
        if f.is_file():
            return f
    known = ", ".join(sorted({q.stem for d in search_dirs() for q in d.glob("*.arena")}))
    raise FileNotFoundError(f"unknown arena '{name_or_path}': not a file, and not one of {known}")


def resolve_arena(arena: str | os.PathLike) -> Path:
    """The file of an arena given by name or path (:func:`arena_path`), resolved.

    Raises:
        ValueError: the name is not a file and no ``NAME.arena`` is found.
    """
    try:
        return arena_path(arena).resolve()
    except FileNotFoundError as e:
        raise ValueError(str(e)) from None


def arena_text(arena: str | os.PathLike) -> tuple[str, str, str]:
    """(source path, file text, SHA-256 of the text) of an arena name or path (:func:`resolve_arena`)."""
    path = resolve_arena(arena)
    text = path.read_text()
    return str(path), text, hashlib.sha256(text.encode()).hexdigest()


def load(name_or_path: str | os.PathLike) -> _core.Arena:
    """Loads an arena by name or path (raises ``_core.ArenaError``, a ValueError, on a bad file)."""
    return _core.load_arena(str(arena_path(name_or_path)))


def load_closed(name_or_path: str | os.PathLike) -> _core.Arena:
    """Loads an arena a robot is to run in: as :func:`load`, and an arena whose walls do not close the robot in
    (:func:`leaks`) is refused too, a ValueError naming the file. The narrowest passage is not measured."""
    path = arena_path(name_or_path)
    arena = _core.load_arena(str(path))
    if leaks(arena):
        raise ValueError(f"{path}: {NOT_CLOSED}")
    return arena


#: why an arena whose free space reaches the edge of its bounds is refused
NOT_CLOSED = "the robot's free space leaks out of the walls to the edge of the bounds: the arena is not closed"


def shipped() -> list[Path]:
    """Every ``.arena`` file shipped with the package, sorted by name."""
    return sorted(arenas_dir().glob("*.arena"))


def distance_field(arena: _core.Arena, xs: np.ndarray, ys: np.ndarray, cap: float = np.inf) -> np.ndarray:
    """Distance (m) from each point of the grid ``xs × ys`` (ascending) to the nearest wall, shape (len(ys), len(xs)).

    Distances of ``cap`` or more are written as ``cap``: each wall then only
    visits the cells within ``cap`` of it, so the cost follows the walls' length.
    """
    return _core.distance_field(arena, np.asarray(xs, np.float64), np.asarray(ys, np.float64), float(cap))


def _raster(arena: _core.Arena, resolution: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres over the arena's bounds, ``resolution`` (m) apart."""
    x0, y0, x1, y1 = arena.bounds
    return np.arange(x0 + resolution / 2, x1, resolution), np.arange(y0 + resolution / 2, y1, resolution)


def _start_label(arena: _core.Arena, labels: np.ndarray, free: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> int:
    """The label of the start's cell; for a disk that does not fit there, of the nearest free cell."""
    resolution = xs[1] - xs[0] if len(xs) > 1 else 1.0
    sx = int(np.clip(round((arena.start.x - xs[0]) / resolution), 0, len(xs) - 1))
    sy = int(np.clip(round((arena.start.y - ys[0]) / resolution), 0, len(ys) - 1))
    label = int(labels[sy, sx])
    if not label and free.any():
        fy, fx = np.nonzero(free)
        k = int(np.argmin((fx - sx) ** 2 + (fy - sy) ** 2))
        label = int(labels[fy[k], fx[k]])
    return label


@dataclass(frozen=True)
class FreeSpace:
    """The free space of a disk in an arena, rasterised."""

    resolution: float  #: metres per raster cell
    free: np.ndarray  #: bool (rows = y, columns = x): the disk fits here
    reachable: np.ndarray  #: bool: free and connected to the start
    xs: np.ndarray
    ys: np.ndarray

    @property
    def connected(self) -> bool:
        """Every free cell is reachable from the start."""
        return bool(self.free.any()) and bool((self.free == self.reachable).all())

    @property
    def unreachable_fraction(self) -> float:
        return float((self.free & ~self.reachable).sum() / max(1, self.free.sum()))


def free_space(arena: _core.Arena, radius: float = _core.BODY_RADIUS, resolution: float = 0.002, *,
               distance: np.ndarray | None = None) -> FreeSpace:
    """Where a disk of ``radius`` (m) fits inside the arena, and which of it the start reaches.

    Cells are 8-connected; a cell is free when its centre is farther than
    ``radius`` from every wall and inside the bounds by ``radius``.
    ``distance`` is this arena's :func:`distance_field` on this raster,
    capped above ``radius``, to share between radii.
    """
    from scipy import ndimage  # imported here: scipy takes most of a second

    x0, y0, x1, y1 = arena.bounds
    xs, ys = _raster(arena, resolution)
    d = distance_field(arena, xs, ys, cap=2 * radius + resolution) if distance is None else distance
    inside = (
        (xs[None, :] >= x0 + radius) & (xs[None, :] <= x1 - radius) & (ys[:, None] >= y0 + radius) & (ys[:, None] <= y1 - radius)
    )
    free = (d > radius) & inside
    labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=int))
    start_label = _start_label(arena, labels, free, xs, ys)
    reachable = (labels == start_label) if start_label else np.zeros_like(free)
    return FreeSpace(resolution, free, reachable, xs, ys)


def leaks(arena: _core.Arena, radius: float = _core.BODY_RADIUS, resolution: float = 0.002, *,
          distance: np.ndarray | None = None) -> bool:
    """Whether a disk of ``radius`` (m) can drive from the start to the edge of the bounds.

    No wall lies outside the bounds, so a disk that reaches their edge can
    leave: the walls do not close the arena around the start.
    """
    from scipy import ndimage  # imported here: scipy takes most of a second

    xs, ys = _raster(arena, resolution)
    d = distance_field(arena, xs, ys, cap=2 * radius + resolution) if distance is None else distance
    open_ = d > radius
    labels, _ = ndimage.label(open_, structure=np.ones((3, 3), dtype=int))
    label = _start_label(arena, labels, open_, xs, ys)
    if not label:
        return False
    edge = np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    return bool((edge == label).any())


#: the widest disk radius (m) the narrowest-passage search tries
_PASSAGE_MAX_RADIUS = 0.075


@dataclass(frozen=True)
class ArenaCheck:
    """What ``evite arenas --check`` reports of one arena; the narrowest passage is measured when first read."""

    name: str
    path: str
    walls: int
    robot_space_connected: bool  #: the e-puck's disk reaches all its free space from the start
    closed: bool  #: the walls keep the e-puck's disk inside the bounds (see :func:`leaks`)
    unreachable_fraction: float
    _arena: _core.Arena = field(repr=False, compare=False)
    _distance: np.ndarray = field(repr=False, compare=False)

    @property
    def ok(self) -> bool:
        return self.robot_space_connected and self.closed

    @property
    def reason(self) -> str:
        """Why the arena fails, or '' when it passes."""
        if not self.closed:
            return NOT_CLOSED
        if not self.robot_space_connected:
            return f"{self.unreachable_fraction:.1%} of the robot's free space is unreachable from the start"
        return ""

    @functools.cached_property
    def narrowest_passage(self) -> float:
        """metres, see :func:`narrowest_passage`"""
        return narrowest_passage(self._arena, distance=self._distance)


def check(name_or_path: str | os.PathLike) -> ArenaCheck:
    """Loads an arena and checks its free space (see :func:`free_space` and :func:`leaks`)."""
    path = arena_path(name_or_path)
    arena = _core.load_arena(str(path))
    # one distance field serves the checks and, when asked, the narrowest passage
    distance = distance_field(arena, *_raster(arena, 0.002), cap=_PASSAGE_MAX_RADIUS + 0.005)
    robot = free_space(arena, distance=distance)
    closed = not leaks(arena, distance=distance)
    return ArenaCheck(arena.name, str(path), len(arena.walls), robot.connected, closed, robot.unreachable_fraction,
                      arena, distance)


def draw(ax, arena: _core.Arena, *, grid: bool = True, free: FreeSpace | None = None,
         robot: _core.Pose | None = None) -> None:
    """Draws an arena's walls, start pose and (lightly) its coverage grid on a matplotlib axis.

    With ``robot``, the robot is drawn at that pose (a red disk and heading)
    and the start as a grey outline.
    """
    from matplotlib.patches import Circle  # imported here: matplotlib takes most of a second

    x0, y0, x1, y1 = arena.bounds
    side = arena.square_side
    if free is not None:
        img = np.where(free.reachable, 1.0, np.where(free.free, 0.5, 0.0))
        ax.imshow(img, origin="lower", extent=(x0, x1, y0, y1), cmap="Greens", vmin=0, vmax=3, interpolation="nearest")
    if grid:
        step = side / arena.grid
        for k in range(0, arena.grid + 1, 10):
            ax.axvline(x0 + k * step, color="0.85", lw=0.4, zorder=0)
            ax.axhline(y0 + k * step, color="0.85", lw=0.4, zorder=0)
    for xa, ya, xb, yb in arena.walls:
        ax.plot([xa, xb], [ya, yb], color="k", lw=2, solid_capstyle="round")
    s = arena.start
    if robot is not None:
        ax.add_patch(Circle((s.x, s.y), _core.BODY_RADIUS, fc="none", ec="0.5", ls="--", lw=0.8))
        s = robot
    ax.add_patch(Circle((s.x, s.y), _core.BODY_RADIUS, fc="tab:red", alpha=0.6))
    ax.arrow(s.x, s.y, 0.05 * np.cos(s.theta), 0.05 * np.sin(s.theta), width=0.004, color="tab:red")
    ax.set_xlim(x0 - 0.01, x0 + side + 0.01)
    ax.set_ylim(y0 - 0.01, y0 + side + 0.01)
    ax.set_aspect("equal")
    ax.set_title(f"{arena.name} ({x1 - x0:.2f} m x {y1 - y0:.2f} m)")


def render(name_or_path: str | os.PathLike, out_png: str | os.PathLike) -> Path:
    """Draws an arena (walls, start pose, grid, the robot's reachable free space) to a PNG."""
    from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second

    arena = load(name_or_path)
    fig = Figure(figsize=(5, 5), dpi=100)
    draw(fig.add_subplot(), arena, free=free_space(arena))
    fig.tight_layout()
    return save_png(fig, out_png)


def narrowest_passage(arena: _core.Arena, *, resolution: float = 0.002, tol: float = 0.001,
                      distance: np.ndarray | None = None) -> float:
    """The widest disk (diameter, m) whose free space is still connected: the arena's narrowest passage.

    Bisection over the disk's radius, from the robot's up to 0.15 m diameter; a
    disk that does not fit at the start grows from the nearest free cell.
    ``distance``: the arena's :func:`distance_field` on this raster, capped
    above 0.075 m (computed once here when not given).
    """
    lo, hi = _core.BODY_RADIUS, _PASSAGE_MAX_RADIUS
    if distance is None:
        distance = distance_field(arena, *_raster(arena, resolution), cap=hi + 0.005)

    def connected(radius: float) -> bool:
        return free_space(arena, radius=radius, resolution=resolution, distance=distance).connected

    if not connected(lo):
        return 0.0
    if connected(hi):
        return 2 * hi
    while hi - lo > tol / 2:
        mid = 0.5 * (lo + hi)
        if connected(mid):
            lo = mid
        else:
            hi = mid
    return 2 * lo
