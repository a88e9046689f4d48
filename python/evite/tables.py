"""The EvITE table file: the learned discretisation and the S(i, j) and mu-windows of the controller, in one
versioned little-endian binary file (docs/table-format.md).

Python writes every table file of the pipeline (:func:`to_bytes` of a controller's :func:`from_controller`); the C++
reader reads and checks every file, here as in ``evite-controller`` and on the robot (:func:`read_controller`). The
writer types nothing of the format: the header's fields, each parameter's byte and kind, the sections' offsets and
types and the version come from the C++ format through the binding (``_core.TABLE_FORMAT``,
``_core.FIELDS["controller"]``, ``_core.table_layout``, ``_core.table_version``), and what it writes is checked by the
C++ reader first (``_core.check_table``). ``tests/python/table_oracle.py`` reads the format on its own, from the
document, to test both sides. Nothing is pickled.
"""

from __future__ import annotations

import dataclasses
import os
import struct
import zlib
from typing import Union

import numpy as np

from evite import _core
from evite.outputs import write_bytes

SENSOR_DIM = _core.Controller.SENSOR_DIM  #: IR sensors per reading (8)
MOTOR_DIM = _core.Controller.MOTOR_DIM  #: wheels per motor command (2)

#: each parameter's header byte and kind (``_core.FIELDS["controller"]``)
_PARAMS = _core.FIELDS["controller"]
#: how the header stores a parameter of each kind (an option: its code, one byte)
_PACK = {"int": "<I", "float": "<f"}

PathLike = Union[str, "os.PathLike[str]"]


@dataclasses.dataclass(eq=False)
class ControllerTables:
    """Everything a table file holds.

    Attributes:
        sensor_centres: (n_s, 8) float32, in the sensor space (raw IR units for ``raw``).
        motor_centres: (n_a, 2) float32, wheel speeds in steps/s.
        box_lo: (n_a, 2) float32, lower corner of each action cluster's sampling box.
        box_hi: (n_a, 2) float32, upper corner (box_lo <= box_hi).
        window_sizes: (n_s, n_a) uint32, |S(i, j)| <= lam.
        window_states: (n_s, n_a, lam) uint16, S(i, j) oldest first, zero after its size.
        mu_sizes: (n_s,) uint32, entries of each state's mu-window (<= mu).
        mu_actions: (n_s, mu) uint16, each state's last actions, oldest first, zero padded.
        params: the controller's parameters by name, as ``Controller.params`` gives them (``_core.FIELDS["controller"]``).
    """

    sensor_centres: np.ndarray
    motor_centres: np.ndarray
    box_lo: np.ndarray
    box_hi: np.ndarray
    window_sizes: np.ndarray
    window_states: np.ndarray
    mu_sizes: np.ndarray
    mu_actions: np.ndarray
    params: dict

    @property
    def n_s(self) -> int:
        """Number of sensor clusters."""
        return int(self.sensor_centres.shape[0])

    @property
    def n_a(self) -> int:
        """Number of action clusters."""
        return int(self.motor_centres.shape[0])

    def shapes(self) -> dict[str, tuple[int, ...]]:
        """The shape each array must have for the sizes and window lengths."""
        n_s, n_a, lam, mu = self.n_s, self.n_a, self.params["lam"], self.params["mu"]
        return {"sensor_centres": (n_s, SENSOR_DIM), "motor_centres": (n_a, MOTOR_DIM), "box_lo": (n_a, MOTOR_DIM),
                "box_hi": (n_a, MOTOR_DIM), "window_sizes": (n_s, n_a), "window_states": (n_s, n_a, lam),
                "mu_sizes": (n_s,), "mu_actions": (n_s, mu)}

    def equals(self, other: "ControllerTables") -> bool:
        """True when every array and parameter is identical."""
        for name in self.shapes():
            a, b = getattr(self, name), getattr(other, name)
            if a.shape != b.shape or a.dtype != b.dtype or a.tobytes() != b.tobytes():
                return False
        return self.params == other.params


def from_controller(controller: _core.Controller) -> ControllerTables:
    """The tables of a configured ``_core.Controller``: its discretisation, parameters and windows.

    ``to_bytes(from_controller(c))`` is the table file of ``c``; the C++ writer (``c.to_table_bytes()``, kept for
    the robot and ``evite-controller``) gives the same bytes.
    """
    return ControllerTables(**controller.tables(), params=controller.params)


def empty_tables(sensor_centres: np.ndarray, motor_centres: np.ndarray, box_lo: np.ndarray, box_hi: np.ndarray,
                 **params) -> ControllerTables:
    """Tables with a discretisation and empty windows (the IM start): those of a C++ controller configured with them.

    Args:
        sensor_centres: (n_s, 8) sensor cluster centres.
        motor_centres: (n_a, 2) action cluster centres, steps/s.
        box_lo, box_hi: (n_a, 2) corners of the sampling boxes.
        params: the controller's parameters by name (``_core.FIELDS["controller"]``), the C++ defaults for the others.
    """
    return from_controller(_core.Controller(sensor_centres, motor_centres, box_lo, box_hi, **params))


def sampling_boxes(motor_vectors: np.ndarray, labels: np.ndarray, motor_centres: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounding boxes of each action cluster's members.

    Args:
        motor_vectors: (T, 2) motor commands, steps/s.
        labels: (T,) action cluster of each command.
        motor_centres: (n_a, 2) centres; a cluster without members gets the
            degenerate box at its centre.

    Returns:
        (box_lo, box_hi), each (n_a, 2) float32.
    """
    mv = np.asarray(motor_vectors, dtype=np.float32)
    lab = np.asarray(labels)
    mc = np.asarray(motor_centres, dtype=np.float32)
    if mv.ndim != 2 or mv.shape[1] != MOTOR_DIM:
        raise ValueError(f"motor_vectors: expected shape (T, {MOTOR_DIM}), got {mv.shape}")
    if lab.shape != (mv.shape[0],):
        raise ValueError(f"labels: expected shape ({mv.shape[0]},), got {lab.shape}")
    lo = mc.copy()
    hi = mc.copy()
    for j in range(mc.shape[0]):
        members = mv[lab == j]
        if len(members):
            lo[j] = members.min(axis=0)
            hi[j] = members.max(axis=0)
    return lo, hi


def to_bytes(t: ControllerTables, name: str = "<tables>") -> bytes:
    """Encode tables as a table file, checked by the C++ reader before it is returned (ValueError naming `name`)."""
    for field, shape in t.shapes().items():
        if np.shape(getattr(t, field)) != shape:
            raise ValueError(f"{name}: {field}: expected shape {shape}, got {np.shape(getattr(t, field))}")
    fmt, p = _core.TABLE_FORMAT, t.params
    lay = _core.table_layout(t.n_s, t.n_a, p["lam"], p["mu"])
    buf = bytearray(lay["file_bytes"])
    buf[0:len(fmt["magic"])] = fmt["magic"]
    own = {"version": _core.table_version(**p), "header_bytes": fmt["header_bytes"], "file_bytes": lay["file_bytes"],
           "n_s": t.n_s, "n_a": t.n_a, "sensor_dim": SENSOR_DIM, "motor_dim": MOTOR_DIM}
    for field, offset in fmt["header"].items():
        struct.pack_into("<I", buf, offset, own[field])
    for d in _PARAMS:
        value = p[d["name"]]
        if d["kind"] == "option":
            buf[d["header"]] = d["choices"].index(value)
        else:
            struct.pack_into(_PACK[d["kind"]], buf, d["header"], value)
    for field, dtype in fmt["sections"]:
        raw = np.ascontiguousarray(getattr(t, field), dtype=dtype).tobytes()
        buf[lay[field]:lay[field] + len(raw)] = raw
    struct.pack_into("<I", buf, lay["crc"], zlib.crc32(bytes(buf[:lay["crc"]])) & 0xFFFFFFFF)
    data = bytes(buf)
    try:
        _core.check_table(data)
    except ValueError as e:
        raise ValueError(f"{name}: {e}") from None
    return data


def write_tables(path: PathLike, t: ControllerTables) -> None:
    """Write a table file to `path`, atomically (ValueError names the file when `t` is bad)."""
    write_bytes(path, to_bytes(t, os.fspath(path)))


def read_controller(path: PathLike, *, seed: int) -> _core.Controller:
    """A C++ controller loaded from a table file by the C++ reader, its generator seeded with `seed`.

    Raises:
        FileNotFoundError: no such file.
        ValueError: a directory, or a file the reader refuses, naming the file and the reason.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such table file")
    if os.path.isdir(path):
        raise ValueError(f"{path}: a directory, not a table file")
    with open(path, "rb") as f:
        data = f.read()
    try:
        return _core.Controller.from_table_bytes(data, seed=seed)
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None


def read_tables(path: PathLike) -> ControllerTables:
    """The tables of a table file, read and checked by the C++ reader (FileNotFoundError or ValueError naming it)."""
    return from_controller(read_controller(path, seed=0))  # the tables alone: no draw is made


def describe(controller: _core.Controller, *, file_bytes: int) -> dict:
    """What a loaded table file holds, in numbers a reader can check: sizes, parameters, options, how full the
    windows are, how many states still babble and the entropies Q(i, j) of the non-empty windows, all from the C++
    controller's own accessors (``babbling(i)``, ``q_matrix()``)."""
    p, a = controller.params, controller.tables()
    z, m = a["window_sizes"], a["mu_sizes"]
    q = controller.q_matrix()[z > 0].astype(float)
    sc = a["sensor_centres"]
    n_s, n_a = controller.n_sensor_clusters, controller.n_action_clusters
    return {
        "n_s": n_s, "n_a": n_a, "lam": p["lam"], "mu": p["mu"], "version": _core.table_version(**p),
        "file_bytes": file_bytes, **{k: v for k, v in p.items() if k not in ("lam", "mu")},
        "pairs_nonempty": int((z > 0).sum()), "pairs_full": int((z == p["lam"]).sum()), "transitions": int(z.sum()),
        "mu_nonempty": int((m > 0).sum()), "mu_full": int((m == p["mu"]).sum()),
        "babbling_states": sum(controller.babbling(i) for i in range(n_s)),
        "q_median": float(np.median(q)) if q.size else None, "q_max": float(q.max()) if q.size else None,
        "sensor_range": [[float(lo), float(hi)] for lo, hi in zip(sc.min(axis=0), sc.max(axis=0))],
        "motor_centres": a["motor_centres"].tolist(),
    }
