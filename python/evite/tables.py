"""The EvITE table file: the learned discretisation and the S(i, j) and
mu-windows of the controller, in one versioned little-endian binary file.

The layout is described in ``docs/table-format.md`` and matches the C++
reader and writer in ``cpp/controller/include/evite/controller/``. NumPy and
the standard library encode and decode it (the core gives only the
dimensions); nothing is pickled.
"""

from __future__ import annotations

import dataclasses
import os
import zlib
from typing import Union

import numpy as np

from evite import _core
from evite.params import Config

MAGIC = b"EVITETBL"
#: version 1: every option at its default, header bytes 68..79 zero
VERSION_1 = 1
#: version 2: the four options in header bytes 68..71 (one u8 each), one at least not the default
VERSION_2 = 2
VERSION = VERSION_2  #: the newest version read and written
HEADER_BYTES = 80
ALIGN = 8
SENSOR_DIM = _core.Controller.SENSOR_DIM  #: IR sensors per reading (8)
MOTOR_DIM = _core.Controller.MOTOR_DIM  #: wheels per motor command (2)

#: the options' values in header order; a value's index is its byte, the first is the default
OPTIONS = {
    "sensor_space": ("raw", "distance", "log"),
    "ir_table": ("webots2022", "webots6"),
    "babble_test": ("all_below", "some_untried", "sum_below"),
    "motor_vector": ("redraw", "hold"),
}
_OFF_OPTIONS = 68

_U32 = np.dtype("<u4")
_U16 = np.dtype("<u2")
_F32 = np.dtype("<f4")

PathLike = Union[str, "os.PathLike[str]"]


@dataclasses.dataclass(eq=False)
class ControllerTables:
    """Everything a table file holds.

    Attributes:
        sensor_centres: (n_s, 8) float32, raw IR units.
        motor_centres: (n_a, 2) float32, wheel speeds in steps/s.
        box_lo: (n_a, 2) float32, lower corner of each action cluster's sampling box.
        box_hi: (n_a, 2) float32, upper corner (box_lo <= box_hi).
        window_sizes: (n_s, n_a) uint32, |S(i, j)| <= lam.
        window_states: (n_s, n_a, lam) uint16, S(i, j) oldest first, zero after its size.
        mu_sizes: (n_s,) uint32, entries of each state's mu-window (<= mu).
        mu_actions: (n_s, mu) uint16, each state's last actions, oldest first, zero padded.
        lam: window length lambda.
        mu: mu-window length.
        babble_threshold: the babbling test's threshold, in [1, lam] (``sum_below``: [1, lam * n_a]).
        sample_tries: motor draws before falling back to the cluster centre.
        alpha: weight of the leaving term in the curious score, in [0, 1].
        curious_probability: probability of the curious mode out of babbling, in [0, 1].
        epsilon_sensor: epsilon of the sensor discretisation, raw IR units.
        epsilon_motor: epsilon of the motor discretisation, steps/s.
        sensor_space: the space of the sensor centres (``raw``, ``distance``, ``log``).
        ir_table: the IR table whose curve the ``distance`` space inverts.
        babble_test: ``all_below``, ``some_untried`` or ``sum_below``.
        motor_vector: ``redraw`` or ``hold``.
    """

    sensor_centres: np.ndarray
    motor_centres: np.ndarray
    box_lo: np.ndarray
    box_hi: np.ndarray
    window_sizes: np.ndarray
    window_states: np.ndarray
    mu_sizes: np.ndarray
    mu_actions: np.ndarray
    lam: int
    mu: int
    babble_threshold: int
    sample_tries: int
    alpha: float
    curious_probability: float
    epsilon_sensor: float
    epsilon_motor: float
    sensor_space: str
    ir_table: str
    babble_test: str
    motor_vector: str

    @property
    def n_s(self) -> int:
        """Number of sensor clusters."""
        return int(self.sensor_centres.shape[0])

    @property
    def n_a(self) -> int:
        """Number of action clusters."""
        return int(self.motor_centres.shape[0])

    def equals(self, other: "ControllerTables") -> bool:
        """True when every field, arrays included, is identical."""
        for f in dataclasses.fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                if a.shape != b.shape or a.dtype != b.dtype or a.tobytes() != b.tobytes():
                    return False
            elif a != b:
                return False
        return True


#: the fields of ControllerTables that the controller's ``params`` property holds
_PARAM_FIELDS = ("lam", "mu", "babble_threshold", "sample_tries", "alpha", "curious_probability", "epsilon_sensor",
                 "epsilon_motor", "sensor_space", "ir_table", "babble_test", "motor_vector")

#: the configuration tree's defaults: those of the tables a controller starts with
_DEFAULTS = Config()


def empty_tables(
    sensor_centres: np.ndarray,
    motor_centres: np.ndarray,
    box_lo: np.ndarray,
    box_hi: np.ndarray,
    *,
    lam: int = _DEFAULTS.phase2.lam,
    mu: int = _DEFAULTS.phase2.mu,
    babble_threshold: int | None = None,
    sample_tries: int = _DEFAULTS.phase2.sample_tries,
    alpha: float = _DEFAULTS.phase2.alpha,
    curious_probability: float = _DEFAULTS.phase2.curious_probability,
    epsilon_sensor: float = _DEFAULTS.clusters.eps_sensor,
    epsilon_motor: float = _DEFAULTS.clusters.eps_motor,
    sensor_space: str = _DEFAULTS.clusters.sensor_space,
    ir_table: str = _DEFAULTS.sim.ir_table,
    babble_test: str = _DEFAULTS.phase2.babble_test,
    motor_vector: str = _DEFAULTS.phase2.motor_vector,
) -> ControllerTables:
    """Tables with a discretisation and empty windows (the IM start).

    Args:
        sensor_centres: (n_s, 8) sensor cluster centres, raw IR units.
        motor_centres: (n_a, 2) action cluster centres, steps/s.
        box_lo: (n_a, 2) lower corners of the sampling boxes.
        box_hi: (n_a, 2) upper corners.
        lam: window length lambda.
        mu: mu-window length.
        babble_threshold: defaults to lam.
        sample_tries: motor draws before the centre is used.
        alpha: weight of the leaving term.
        curious_probability: probability of the curious mode.
        epsilon_sensor: recorded sensor epsilon.
        epsilon_motor: recorded motor epsilon.
        sensor_space, ir_table, babble_test, motor_vector: the controller's options (OPTIONS).
    """
    sc = np.asarray(sensor_centres, dtype=np.float32)
    mc = np.asarray(motor_centres, dtype=np.float32)
    n_s, n_a = sc.shape[0], mc.shape[0]
    t = ControllerTables(
        sensor_centres=sc,
        motor_centres=mc,
        box_lo=np.asarray(box_lo, dtype=np.float32),
        box_hi=np.asarray(box_hi, dtype=np.float32),
        window_sizes=np.zeros((n_s, n_a), dtype=np.uint32),
        window_states=np.zeros((n_s, n_a, lam), dtype=np.uint16),
        mu_sizes=np.zeros((n_s,), dtype=np.uint32),
        mu_actions=np.zeros((n_s, mu), dtype=np.uint16),
        lam=int(lam),
        mu=int(mu),
        babble_threshold=int(lam if babble_threshold is None else babble_threshold),
        sample_tries=int(sample_tries),
        alpha=float(np.float32(alpha)),
        curious_probability=float(np.float32(curious_probability)),
        epsilon_sensor=float(np.float32(epsilon_sensor)),
        epsilon_motor=float(np.float32(epsilon_motor)),
        sensor_space=sensor_space,
        ir_table=ir_table,
        babble_test=babble_test,
        motor_vector=motor_vector,
    )
    _check(t, "<tables>")
    return t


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


def _layout(n_s: int, n_a: int, lam: int, mu: int) -> dict[str, int]:
    def up(x: int) -> int:
        return (x + ALIGN - 1) // ALIGN * ALIGN

    off = HEADER_BYTES
    lay = {}
    for name, nbytes in (
        ("sensor_centres", 4 * n_s * SENSOR_DIM),
        ("motor_centres", 4 * n_a * MOTOR_DIM),
        ("box_lo", 4 * n_a * MOTOR_DIM),
        ("box_hi", 4 * n_a * MOTOR_DIM),
        ("window_sizes", 4 * n_s * n_a),
        ("window_states", 2 * n_s * n_a * lam),
        ("mu_sizes", 4 * n_s),
        ("mu_actions", 2 * n_s * mu),
    ):
        lay[name] = off
        off = up(off + nbytes)
    lay["crc"] = off
    lay["file_bytes"] = off + 4
    return lay


def _check(t: ControllerTables, name: str) -> None:
    """Raise ValueError naming `name` and the first problem in `t`."""
    n_s, n_a, lam, mu = t.n_s, t.n_a, t.lam, t.mu

    def bad(reason: str) -> ValueError:
        return ValueError(f"{name}: {reason}")

    if n_s < 1 or n_a < 1 or lam < 1 or mu < 1:
        raise bad(f"sizes must be >= 1 (n_s={n_s}, n_a={n_a}, lambda={lam}, mu={mu})")
    if max(n_s, n_a, lam, mu) > 65535:
        raise bad("sizes must fit in 16 bits")
    shapes = {
        "sensor_centres": (n_s, SENSOR_DIM),
        "motor_centres": (n_a, MOTOR_DIM),
        "box_lo": (n_a, MOTOR_DIM),
        "box_hi": (n_a, MOTOR_DIM),
        "window_sizes": (n_s, n_a),
        "window_states": (n_s, n_a, lam),
        "mu_sizes": (n_s,),
        "mu_actions": (n_s, mu),
    }
    for field, shape in shapes.items():
        got = np.shape(getattr(t, field))
        if got != shape:
            raise bad(f"{field}: expected shape {shape}, got {got}")
    for field, accepted in OPTIONS.items():
        if getattr(t, field) not in accepted:
            raise bad(f"{field} {getattr(t, field)!r} not one of {', '.join(accepted)}")
    most = lam * n_a if t.babble_test == "sum_below" else lam
    if not 1 <= t.babble_threshold <= most:
        raise bad(f"babble_threshold {t.babble_threshold} not in [1, {most}]")
    if not 0 <= t.sample_tries <= 65535:
        raise bad(f"sample_tries {t.sample_tries} not in [0, 65535]")
    if not 0.0 <= t.alpha <= 1.0:
        raise bad(f"alpha {t.alpha} not in [0, 1]")
    if not 0.0 <= t.curious_probability <= 1.0:
        raise bad(f"curious_probability {t.curious_probability} not in [0, 1]")
    for field in ("epsilon_sensor", "epsilon_motor"):
        v = getattr(t, field)
        if not (np.isfinite(v) and v >= 0.0):
            raise bad(f"{field} {v} must be finite and >= 0")
    for field in ("sensor_centres", "motor_centres"):
        if not np.all(np.isfinite(getattr(t, field))):
            raise bad(f"{field}: non-finite centre (NaN or infinity)")
    lo, hi = np.asarray(t.box_lo), np.asarray(t.box_hi)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo <= hi)):
        raise bad("sampling box non-finite or with lo > hi")
    sizes = np.asarray(t.window_sizes, dtype=np.int64)
    states = np.asarray(t.window_states, dtype=np.int64)
    if np.any(sizes < 0) or np.any(sizes > lam):
        raise bad(f"S(i, j) window longer than lambda={lam}")
    used = np.arange(lam)[None, None, :] < sizes[:, :, None]
    if np.any(states[used] >= n_s) or np.any(states[used] < 0):
        raise bad(f"S(i, j) window names a state >= n_s={n_s}")
    if np.any(states[~used] != 0):
        raise bad("S(i, j) window has non-zero padding")
    msz = np.asarray(t.mu_sizes, dtype=np.int64)
    acts = np.asarray(t.mu_actions, dtype=np.int64)
    if np.any(msz < 0) or np.any(msz > mu):
        raise bad(f"mu-window longer than mu={mu}")
    mused = np.arange(mu)[None, :] < msz[:, None]
    if np.any(acts[mused] >= n_a) or np.any(acts[mused] < 0):
        raise bad(f"mu-window names an action >= n_a={n_a}")
    if np.any(acts[~mused] != 0):
        raise bad("mu-window has non-zero padding")


def _option_codes(t: ControllerTables) -> list[int]:
    return [OPTIONS[field].index(getattr(t, field)) for field in OPTIONS]


def _version(codes: list[int]) -> int:
    """Version 2 only when an option is not its default, so that one set of tables has one encoding."""
    return VERSION_2 if any(codes) else VERSION_1


def to_bytes(t: ControllerTables, name: str = "<tables>") -> bytes:
    """Encode tables as a table file (checked first; ValueError names `name`)."""
    _check(t, name)
    lay = _layout(t.n_s, t.n_a, t.lam, t.mu)
    buf = bytearray(lay["file_bytes"])
    buf[0:8] = MAGIC
    codes = _option_codes(t)
    ints = [_version(codes), HEADER_BYTES, lay["file_bytes"], t.n_s, t.n_a, SENSOR_DIM, MOTOR_DIM, t.lam, t.mu,
            t.babble_threshold, t.sample_tries]
    buf[8:52] = np.asarray(ints, dtype=_U32).tobytes()
    floats = [t.alpha, t.curious_probability, t.epsilon_sensor, t.epsilon_motor]
    buf[52:68] = np.asarray(floats, dtype=_F32).tobytes()
    if any(codes):
        buf[_OFF_OPTIONS : _OFF_OPTIONS + 4] = bytes(codes)
    for field, dt in (
        ("sensor_centres", _F32),
        ("motor_centres", _F32),
        ("box_lo", _F32),
        ("box_hi", _F32),
        ("window_sizes", _U32),
        ("window_states", _U16),
        ("mu_sizes", _U32),
        ("mu_actions", _U16),
    ):
        raw = np.ascontiguousarray(getattr(t, field), dtype=dt).tobytes()
        buf[lay[field] : lay[field] + len(raw)] = raw
    crc = zlib.crc32(bytes(buf[: lay["crc"]])) & 0xFFFFFFFF
    buf[lay["crc"] : lay["crc"] + 4] = crc.to_bytes(4, "little")
    return bytes(buf)


def from_bytes(data: bytes, name: str = "<bytes>") -> ControllerTables:
    """Decode and check a table file; ValueError names `name` and the reason."""
    data = bytes(data)
    n = len(data)

    def bad(reason: str) -> ValueError:
        return ValueError(f"{name}: {reason}")

    if n < 8:
        raise bad(f"truncated: {n} bytes, the header alone needs {HEADER_BYTES}")
    if data[:8] != MAGIC:
        raise bad(f"wrong magic {data[:8]!r}, expected {MAGIC!r}")
    if n < 12:
        raise bad(f"truncated: {n} bytes, the header alone needs {HEADER_BYTES}")
    version = int.from_bytes(data[8:12], "little")
    if version not in (VERSION_1, VERSION_2):
        raise bad(f"unknown format version {version}, this reader knows {VERSION_1} and {VERSION_2}")
    if n < HEADER_BYTES:
        raise bad(f"truncated: {n} bytes, the header alone needs {HEADER_BYTES}")
    h = np.frombuffer(data, dtype=_U32, count=HEADER_BYTES // 4)
    header_bytes, file_bytes, n_s, n_a, sdim, mdim, lam, mu, thr, tries = (int(x) for x in h[3:13])
    if header_bytes != HEADER_BYTES:
        raise bad(f"header size {header_bytes}, expected {HEADER_BYTES}")
    if sdim != SENSOR_DIM or mdim != MOTOR_DIM:
        raise bad(f"dimensions {sdim}x{mdim}, expected {SENSOR_DIM}x{MOTOR_DIM}")
    if min(n_s, n_a, lam, mu) == 0:
        raise bad(f"zero size (n_s={n_s}, n_a={n_a}, lambda={lam}, mu={mu})")
    lay = _layout(n_s, n_a, lam, mu)
    if file_bytes != lay["file_bytes"]:
        raise bad(f"header declares {file_bytes} bytes, the sizes imply {lay['file_bytes']}")
    if n < file_bytes:
        raise bad(f"truncated: {n} bytes of {file_bytes}")
    if n > file_bytes:
        raise bad(f"{n - file_bytes} trailing bytes after the declared {file_bytes}")
    crc = zlib.crc32(data[: lay["crc"]]) & 0xFFFFFFFF
    stored = int.from_bytes(data[lay["crc"] : lay["crc"] + 4], "little")
    if crc != stored:
        raise bad(f"CRC mismatch: stored {stored:#010x}, computed {crc:#010x}")
    if any(int(x) != 0 for x in h[18:20]):
        raise bad("reserved header fields are not zero")
    codes = data[_OFF_OPTIONS : _OFF_OPTIONS + 4]
    if version == VERSION_1 and any(codes):
        raise bad("version 1 has options set (bytes 68..71 must be zero)")
    if version == VERSION_2 and not any(codes):
        raise bad("version 2 with every option at its default (that file is version 1)")
    for (field, accepted), code in zip(OPTIONS.items(), codes):
        if code >= len(accepted):
            raise bad(f"{field} code {code} not in [0, {len(accepted)})")
    sizes = {
        "sensor_centres": 4 * n_s * SENSOR_DIM,
        "motor_centres": 4 * n_a * MOTOR_DIM,
        "box_lo": 4 * n_a * MOTOR_DIM,
        "box_hi": 4 * n_a * MOTOR_DIM,
        "window_sizes": 4 * n_s * n_a,
        "window_states": 2 * n_s * n_a * lam,
        "mu_sizes": 4 * n_s,
        "mu_actions": 2 * n_s * mu,
    }
    order = list(sizes) + ["crc"]
    for sec, nxt in zip(order[:-1], order[1:]):
        if any(data[lay[sec] + sizes[sec] : lay[nxt]]):
            raise bad(f"non-zero alignment padding after {sec}")
    alpha, pcur, eps_s, eps_a = (float(x) for x in np.frombuffer(data, dtype=_F32, count=4, offset=52))

    def arr(field: str, dt: np.dtype, shape: tuple[int, ...]) -> np.ndarray:
        count = int(np.prod(shape))
        a = np.frombuffer(data, dtype=dt, count=count, offset=lay[field]).reshape(shape)
        return a.astype(dt.newbyteorder("="), copy=True)

    t = ControllerTables(
        sensor_centres=arr("sensor_centres", _F32, (n_s, SENSOR_DIM)),
        motor_centres=arr("motor_centres", _F32, (n_a, MOTOR_DIM)),
        box_lo=arr("box_lo", _F32, (n_a, MOTOR_DIM)),
        box_hi=arr("box_hi", _F32, (n_a, MOTOR_DIM)),
        window_sizes=arr("window_sizes", _U32, (n_s, n_a)),
        window_states=arr("window_states", _U16, (n_s, n_a, lam)),
        mu_sizes=arr("mu_sizes", _U32, (n_s,)),
        mu_actions=arr("mu_actions", _U16, (n_s, mu)),
        lam=lam,
        mu=mu,
        babble_threshold=thr,
        sample_tries=tries,
        alpha=alpha,
        curious_probability=pcur,
        epsilon_sensor=eps_s,
        epsilon_motor=eps_a,
        **{field: accepted[code] for (field, accepted), code in zip(OPTIONS.items(), codes)},
    )
    _check(t, name)
    return t


def from_controller(controller) -> ControllerTables:
    """The tables of a configured ``_core.Controller``: its discretisation, parameters and windows.

    ``to_bytes(from_controller(c))`` is the table file of ``c``; the C++ writer
    (``c.to_table_bytes()``, kept for the robot and ``evite-controller``) gives the same bytes.
    """
    a = controller.tables()
    p = controller.params
    return ControllerTables(**a, **{f: p[f] for f in _PARAM_FIELDS})


def describe(t: ControllerTables) -> dict:
    """What a table file holds, in numbers a reader can check: sizes, parameters, options, how full the
    windows are, how many states still babble and the entropies Q(i, j) of the non-empty windows.

    The last two are the C++ controller's own (``babbling(i)``, ``q_matrix()``) once the tables are loaded
    into it, so tables larger than the host build's capacities are refused (ValueError).
    """
    z, m = t.window_sizes, t.mu_sizes
    c = _core.Controller.from_table_bytes(to_bytes(t))
    q = c.q_matrix()[z > 0].astype(float)
    lo, hi = t.sensor_centres.min(axis=0), t.sensor_centres.max(axis=0)
    return {
        "n_s": t.n_s, "n_a": t.n_a, "lam": t.lam, "mu": t.mu,
        "version": _version(_option_codes(t)),
        "file_bytes": _layout(t.n_s, t.n_a, t.lam, t.mu)["file_bytes"],
        **{f: getattr(t, f) for f in _PARAM_FIELDS if f not in ("lam", "mu")},
        "pairs_nonempty": int((z > 0).sum()), "pairs_full": int((z == t.lam).sum()), "transitions": int(z.sum()),
        "mu_nonempty": int((m > 0).sum()), "mu_full": int((m == t.mu).sum()),
        "babbling_states": sum(c.babbling(i) for i in range(t.n_s)),
        "q_median": float(np.median(q)) if q.size else None, "q_max": float(q.max()) if q.size else None,
        "sensor_range": [[float(a), float(b)] for a, b in zip(lo, hi)],
        "motor_centres": t.motor_centres.tolist(),
    }


def write_tables(path: PathLike, t: ControllerTables) -> None:
    """Write a table file to `path`, atomically (ValueError names the file when `t` is bad)."""
    from evite.outputs import write_bytes

    write_bytes(path, to_bytes(t, os.fspath(path)))


def read_tables(path: PathLike) -> ControllerTables:
    """Read and check a table file; FileNotFoundError or ValueError naming the file."""
    if not os.path.exists(path):
        raise FileNotFoundError(f"{os.fspath(path)}: no such table file")
    if os.path.isdir(path):
        raise ValueError(f"{os.fspath(path)}: a directory, not a table file")
    with open(path, "rb") as f:
        data = f.read()
    return from_bytes(data, os.fspath(path))
