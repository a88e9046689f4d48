"""The replay page (docs/replay.md): one self-contained HTML file that plays recorded epochs step by step.

The data and the script are inline: the page needs no network and opens from disk. Each panel's per-step arrays
are quantised, then deflated and base64-encoded; the browser inflates them with its own ``DecompressionStream``:

* every real-valued array (poses, readings, ray distances, wheel speeds, scores, Q and stay rows) as 16-bit
  unsigned steps over its own range, ``value = lo + q * step`` with ``step = (max - min) / 65535``: at most
  half a step off (4.6 µm on a 0.6 m arena, 0.03 of a reading, 0.0001 nat);
* the integers (mode, state, action; p1, p2 and collisions so far; visit counts) exactly, as 16- or 32-bit
  integers.

All multi-byte values are little-endian, as every browser's typed arrays are.
"""

from __future__ import annotations

import base64
import html
import json
import math
import os
import zlib
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.outputs import write_text

#: the world's options at their defaults (the C++ field table's), for a replay that does not give one
_WORLD_DEFAULTS = {d["name"]: d["default"] for d in _core.FIELDS["world"]}

#: the page's data format, written into it
PAGE_FORMAT = "evite-replay-1"
#: the EvITE controller's modes, in the order of the record's mode index
MODES = ("babbling", "curious", "exploratory")
_HERE = Path(__file__).parent
#: the element that holds the page's data
_DATA_OPEN = '<script type="application/json" id="evite-data">'


def _packed(a: np.ndarray, dtype: str) -> str:
    return base64.b64encode(zlib.compress(np.ascontiguousarray(a, dtype=np.dtype(dtype).newbyteorder("<")).tobytes(),
                                          9)).decode("ascii")


def quantised(a) -> dict:
    """A real-valued array as 16-bit steps over its range: {dtype, shape, lo, step, data}."""
    a = np.asarray(a, dtype=np.float64)
    if not np.isfinite(a).all():
        raise ValueError("a replayed array holds non-finite values")
    lo, hi = (float(a.min()), float(a.max())) if a.size else (0.0, 0.0)
    step = (hi - lo) / 65535 if hi > lo else 0.0
    q = np.zeros(a.shape) if step == 0 else np.rint((a - lo) / step)
    return {"dtype": "uint16", "shape": list(a.shape), "lo": lo, "step": step, "data": _packed(q, "<u2")}


def exact(a, dtype: str = "int32") -> dict:
    """An integer array as it is: {dtype, shape, data}."""
    a = np.asarray(a)
    info = np.iinfo(dtype)
    if a.size and (a.min() < info.min or a.max() > info.max):
        raise ValueError(f"a replayed array's values exceed {dtype}")
    return {"dtype": dtype, "shape": list(a.shape), "data": _packed(a, f"<{np.dtype(dtype).str[1:]}")}


def unpacked(spec: dict) -> np.ndarray:
    """What the page decodes from an array of :func:`quantised` or :func:`exact` (its reader, for tests)."""
    raw = np.frombuffer(zlib.decompress(base64.b64decode(spec["data"])), dtype=np.dtype(spec["dtype"]).newbyteorder("<"))
    raw = raw.reshape(spec["shape"])
    return raw.astype(np.int64) if "lo" not in spec else spec["lo"] + raw * spec["step"]


def panel_data(r) -> dict:
    """One replayed epoch (:class:`evite.experiment.replay.Replay`) as the page's panel: its facts and arrays.

    Frame t < T is step t as the controller met it: the pose it sensed at (the start, then the pose after step
    t - 1), its readings, rays, wheels and decision, and the counts before it moved; frame T is the epoch's end.
    """
    s = r.source
    arena = arenas.load(s.arena)
    poses = np.concatenate([r.start[None, :], r.poses]).astype(np.float64)
    # the heading in (-pi, pi]: the simulator's angle turns on with each lap
    poses[:, 2] = np.arctan2(np.sin(poses[:, 2]), np.cos(poses[:, 2]))
    counts = np.concatenate([np.array([[r.start_counts[0], r.start_counts[1], 0]]), r.so_far]).astype(np.int64)
    arrays = {"x": quantised(poses[:, 0]), "y": quantised(poses[:, 1]), "theta": quantised(poses[:, 2]),
              "ir": quantised(r.sensors), "ray": quantised(r.rays), "wheels": quantised(r.motors),
              "decision": exact(r.decisions, "int16"), "score": quantised(r.scores), "counts": exact(counts),
              "visits": exact(r.visits)}
    learns = r.q_rows is not None
    if learns:
        arrays["q"] = quantised(r.q_rows)
        arrays["stay"] = quantised(r.stay_rows)
    x0, y0, x1, y1 = arena.bounds
    return {
        "label": s.label, "method": s.method, "arena": {
            "name": arena.name, "walls": arena.walls.tolist(), "bounds": [x0, y0, x1, y1], "grid": arena.grid,
            "square": arena.square_side},
        "run": s.run, "epoch": r.epoch, "epochs": s.epochs, "seed": str(s.seed), "steps": int(r.poses.shape[0]),
        "dt": float(s.world.get("time_step", _WORLD_DEFAULTS["time_step"])),
        "p1": r.p1, "p2": r.p2, "collisions": r.collisions, "checked": r.checked,
        "learns": learns, "n_a": int(r.q_rows.shape[1]) if learns else None,
        # Q(i, j) is the entropy of a window of at most lambda next states among n_s: at most ln min(lambda, n_s)
        "q_max": math.log(max(2, min(r.lam, r.n_s))) if learns else None,
        "arrays": arrays,
    }


def robot_data() -> dict:
    """The e-puck as the page draws it: body radius, IR mounts and range, the readings' span (m, degrees)."""
    return {"radius": _core.BODY_RADIUS, "ir_mounts": [list(m) for m in _core.IR_MOUNTS], "ir_range": _core.IR_RANGE,
            "ir_far": _core.ir_lookup(_core.IR_RANGE)[0], "ir_max": _core.IR_MAX_VALUE, "max_speed": _core.MAX_SPEED,
            "modes": list(MODES)}


def page_html(panels: list[dict], *, title: str, note: str = "") -> str:
    """The whole page: the template with the style, the script and the data inline.

    Raises:
        ValueError: no panel, or panels of different lengths (they play in step).
    """
    if not panels:
        raise ValueError("a replay page needs at least one panel")
    steps = {p["steps"] for p in panels}
    if len(steps) != 1:
        raise ValueError(f"the panels of one page play in step: their epochs must have as many steps, got {sorted(steps)}")
    dts = {p["dt"] for p in panels}
    if len(dts) != 1:
        raise ValueError(f"the panels of one page play in step: their control steps must be equal, got {sorted(dts)} s")
    robot = {**robot_data(), "dt": dts.pop()}
    data = {"format": PAGE_FORMAT, "title": title, "note": note, "steps": steps.pop(), "robot": robot,
            "panels": panels}
    # inside <script>, "</" could close the element: JSON allows "<\/" for it
    blob = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    template = (_HERE / "replay.html").read_text(encoding="utf-8")
    return (template.replace("{{title}}", html.escape(title))
            .replace("{{step_ms}}", f"{1000 * robot['dt']:g}")
            .replace("/*{{style}}*/", (_HERE / "replay.css").read_text(encoding="utf-8"))
            .replace("/*{{script}}*/", (_HERE / "replay.js").read_text(encoding="utf-8"))
            .replace("{{data}}", blob))


def page_data(text: str) -> dict:
    """The data of a replay page's text, as :func:`page_html` put it there (ValueError: not a replay page)."""
    start = text.find(_DATA_OPEN)
    end = text.find("</script>", start)
    if start < 0 or end < 0:
        raise ValueError("not an evite replay page: no evite-data element")
    data = json.loads(text[start + len(_DATA_OPEN):end])
    if data.get("format") != PAGE_FORMAT:
        raise ValueError(f"not an evite replay page of format {PAGE_FORMAT}")
    return data


def write_page(replays, path: str | os.PathLike, *, title: str | None = None, note: str = "") -> Path:
    """Writes the page of replayed epochs (or of their :func:`panel_data`) atomically; returns its path."""
    panels = [r if isinstance(r, dict) else panel_data(r) for r in replays]
    if title is None:
        p = panels[0]
        run = f", run {p['run']}" if p["run"] is not None else ""
        title = f"evite replay: {p['arena']['name']}{run}, epoch {p['epoch']}"
    return write_text(path, page_html(panels, title=title, note=note))
