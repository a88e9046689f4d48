"""An independent reading of the table file format, from docs/table-format.md alone: a decoder and an encoder with
the file's own fields, the sections and every rule written out again here, on purpose, and the controller's
parameters read from the document's header table (each row's byte, type and name; an option's codes from its
meaning, "0 `raw`, 1 `distance`, ..."). The package writes through the C++ format's descriptors and reads through
the C++ reader; these tests hold both to the document with this oracle."""

from __future__ import annotations

import re
import zlib
from pathlib import Path

import numpy as np

from evite.tables import ControllerTables

DOCUMENT = Path(__file__).resolve().parents[2] / "docs" / "table-format.md"
MAGIC = b"EVITETBL"
HEADER_BYTES = 80
ALIGN = 8
SENSOR_DIM, MOTOR_DIM = 8, 2
#: the header's fields that describe the file itself, in the document's first rows (u32 each, from byte 8)
OWN_FIELDS = ("version", "header_bytes", "file_bytes", "n_s", "n_a", "sensor_dim", "motor_dim")


def _document_params() -> tuple[list[tuple[int, str, str]], dict[str, tuple[str, ...]]]:
    """(byte, type, field) of each parameter row of the document's header table, and each option's codes."""
    params, options = [], {}
    for line in DOCUMENT.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if (len(cells) != 4 or not cells[0].isdigit() or cells[2] in (*OWN_FIELDS, "reserved")
                or cells[1] not in ("u32", "f32", "u8")):
            continue
        byte, kind, name = int(cells[0]), cells[1], cells[2]
        params.append((byte, kind, name))
        if kind == "u8":
            codes = re.findall(r"(\d+) `(\w+)`", cells[3])
            assert [int(c) for c, _ in codes] == list(range(len(codes))), line
            options[name] = tuple(n for _, n in codes)
    return params, options


#: the document's header: (byte, type, field) of each parameter, and the option codes in order
PARAMS, OPTIONS = _document_params()
#: the payload sections in file order: (name, dtype)
SECTIONS = [("sensor_centres", "<f4"), ("motor_centres", "<f4"), ("box_lo", "<f4"), ("box_hi", "<f4"),
            ("window_sizes", "<u4"), ("window_states", "<u2"), ("mu_sizes", "<u4"), ("mu_actions", "<u2")]


def _shapes(n_s: int, n_a: int, lam: int, mu: int) -> dict:
    return {"sensor_centres": (n_s, SENSOR_DIM), "motor_centres": (n_a, MOTOR_DIM), "box_lo": (n_a, MOTOR_DIM),
            "box_hi": (n_a, MOTOR_DIM), "window_sizes": (n_s, n_a), "window_states": (n_s, n_a, lam),
            "mu_sizes": (n_s,), "mu_actions": (n_s, mu)}


def blank(n_s: int, n_a: int, lam: int, mu: int) -> ControllerTables:
    """Tables of any sizes the format holds, the host build's or not: sensor centre i at (i, 0, ..., 0), action
    centres along a line with boxes of +-100, empty windows, the C++ parameters' defaults (babble_threshold: lam)."""
    sc = np.zeros((n_s, SENSOR_DIM), np.float32)
    sc[:, 0] = np.arange(n_s)
    mc = np.stack([np.linspace(-500, 500, n_a), np.linspace(500, -500, n_a)], axis=1).astype(np.float32)
    from evite import _core

    p = {**_core.defaults()["controller"], "lam": lam, "mu": mu, "babble_threshold": lam}
    p = {k: float(np.float32(v)) if isinstance(v, float) else v for k, v in p.items()}
    z = lambda shape, dtype: np.zeros(shape, dtype)  # noqa: E731
    return ControllerTables(sc, mc, mc - 100, mc + 100, z((n_s, n_a), np.uint32), z((n_s, n_a, lam), np.uint16),
                            z((n_s,), np.uint32), z((n_s, mu), np.uint16), params=p)


def layout(n_s: int, n_a: int, lam: int, mu: int) -> dict[str, int]:
    """Each section's offset: the end of the previous one rounded up to 8; then the CRC and the file's size."""
    off, lay = HEADER_BYTES, {}
    for (name, dtype), shape in zip(SECTIONS, _shapes(n_s, n_a, lam, mu).values()):
        lay[name] = off
        off = (off + np.dtype(dtype).itemsize * int(np.prod(shape)) + ALIGN - 1) // ALIGN * ALIGN
    lay["crc"] = off
    lay["file_bytes"] = off + 4
    return lay


def encode(t: ControllerTables) -> bytes:
    """The file of `t`, with no check of its values (so that a test can write what the C++ reader must refuse)."""
    p = t.params
    lay = layout(t.n_s, t.n_a, p["lam"], p["mu"])
    buf = bytearray(lay["file_bytes"])
    codes = [OPTIONS[name].index(p[name]) for name in OPTIONS]
    buf[0:8] = MAGIC
    head = [2 if any(codes) else 1, HEADER_BYTES, lay["file_bytes"], t.n_s, t.n_a, SENSOR_DIM, MOTOR_DIM]
    buf[8:8 + 4 * len(OWN_FIELDS)] = np.asarray(head, "<u4").tobytes()
    for byte, kind, name in PARAMS:
        if kind == "u8":
            buf[byte] = OPTIONS[name].index(p[name])
        else:
            buf[byte:byte + 4] = np.asarray([p[name]], "<u4" if kind == "u32" else "<f4").tobytes()
    for name, dtype in SECTIONS:
        raw = np.ascontiguousarray(getattr(t, name), dtype=dtype).tobytes()
        buf[lay[name]:lay[name] + len(raw)] = raw
    buf[lay["crc"]:lay["crc"] + 4] = (zlib.crc32(bytes(buf[:lay["crc"]])) & 0xFFFFFFFF).to_bytes(4, "little")
    return bytes(buf)


def decode(data: bytes) -> ControllerTables:
    """The tables of a file, every rule of the document checked; ValueError with the reason otherwise."""
    n = len(data)
    if n < 12 or data[:8] != MAGIC:
        raise ValueError("truncated" if n < 8 or data[:8] == MAGIC else "wrong magic")
    version = int.from_bytes(data[8:12], "little")
    if version not in (1, 2):
        raise ValueError("unknown format version")
    if n < HEADER_BYTES:
        raise ValueError("truncated")
    h = np.frombuffer(data, "<u4", count=9, offset=0)
    header_bytes, file_bytes, n_s, n_a, sdim, mdim = (int(x) for x in h[3:9])
    p = {}
    for byte, kind, name in PARAMS:
        if kind == "u8":
            p[name] = data[byte]
        else:
            p[name] = np.frombuffer(data, "<u4" if kind == "u32" else "<f4", count=1, offset=byte)[0].item()
    if header_bytes != HEADER_BYTES:
        raise ValueError("header size")
    if sdim != SENSOR_DIM or mdim != MOTOR_DIM:
        raise ValueError("dimensions")
    if min(n_s, n_a, p["lam"], p["mu"]) == 0:
        raise ValueError("zero size")
    lay = layout(n_s, n_a, p["lam"], p["mu"])
    if file_bytes != lay["file_bytes"]:
        raise ValueError("file size")
    if n < file_bytes:
        raise ValueError("truncated")
    if n > file_bytes:
        raise ValueError("trailing bytes")
    if zlib.crc32(data[:lay["crc"]]) & 0xFFFFFFFF != int.from_bytes(data[lay["crc"]:lay["crc"] + 4], "little"):
        raise ValueError("CRC mismatch")
    held = {b for byte, kind, _ in PARAMS for b in range(byte, byte + (1 if kind == "u8" else 4))}
    if any(data[b] for b in range(36, HEADER_BYTES) if b not in held):
        raise ValueError("reserved header bytes")
    if (version == 2) != any(data[byte] for byte, kind, _ in PARAMS if kind == "u8"):
        raise ValueError("version 1 has options set" if version == 1 else "version 2 with every option at its default")
    shapes = _shapes(n_s, n_a, p["lam"], p["mu"])
    arrays = {}
    names = [name for name, _ in SECTIONS] + ["crc"]
    for (name, dtype), nxt in zip(SECTIONS, names[1:]):
        count = int(np.prod(shapes[name]))
        end = lay[name] + np.dtype(dtype).itemsize * count
        if any(data[end:lay[nxt]]):
            raise ValueError("alignment padding")
        a = np.frombuffer(data, dtype, count=count, offset=lay[name]).reshape(shapes[name])
        arrays[name] = a.astype(np.dtype(dtype).newbyteorder("="), copy=True)
    for name, accepted in OPTIONS.items():
        if p[name] >= len(accepted):
            raise ValueError(f"{name} code {p[name]}")
        p[name] = accepted[p[name]]
    t = ControllerTables(**arrays, params=p)
    check(t)
    return t


def check(t: ControllerTables) -> None:
    """The document's ranges of a file's parameters and contents; ValueError with the reason otherwise."""
    p, n_s, n_a = t.params, t.n_s, t.n_a
    lam, mu = p["lam"], p["mu"]
    most = lam * n_a if p["babble_test"] == "sum_below" else lam
    if not 1 <= p["babble_threshold"] <= most:
        raise ValueError(f"babble_threshold {p['babble_threshold']} not in [1, {most}]")
    if not 0 <= p["sample_tries"] <= 65535:
        raise ValueError("sample_tries")
    for name in ("alpha", "curious_probability"):
        if not 0.0 <= p[name] <= 1.0:
            raise ValueError(name)
    for name in ("eps_sensor", "eps_motor"):
        if not (np.isfinite(p[name]) and p[name] > 0.0):
            raise ValueError(name)
    if not (np.isfinite(t.sensor_centres).all() and np.isfinite(t.motor_centres).all()):
        raise ValueError("non-finite centre")
    if not (np.isfinite(t.box_lo).all() and np.isfinite(t.box_hi).all() and (t.box_lo <= t.box_hi).all()):
        raise ValueError("sampling box")
    for sizes, entries, length, bound, what in ((t.window_sizes, t.window_states, lam, n_s, "S(i, j) window"),
                                                (t.mu_sizes, t.mu_actions, mu, n_a, "mu-window")):
        sizes = np.asarray(sizes, np.int64)
        entries = np.asarray(entries, np.int64)
        if (sizes > length).any():
            raise ValueError(f"{what} longer than its length")
        used = np.arange(length) < sizes[..., None]
        if (entries[used] >= bound).any():
            raise ValueError(f"{what} names an index out of range")
        if (entries[~used] != 0).any():
            raise ValueError(f"{what} has non-zero padding")
