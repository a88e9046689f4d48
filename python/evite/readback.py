"""Reading back what the tools wrote into their own folders: every file checked before it is used, and a bad one
named in one line that says what is wrong with it and what to do (docs/reliability.md, "Files read back").

A file is checked for its format and that format's version, its keys, each array's dtype and shape, and the
fields it recorded of the config that made it. Nothing is unpickled: ``np.load`` runs with ``allow_pickle=False``,
and what numpy or zipfile raise on a damaged file is put in words here, never shown bare.
"""

from __future__ import annotations

import dataclasses
import re
import zipfile
import zlib
from pathlib import Path

import numpy as np

#: what to do about a result of a run that is bad: the run is made again when its file is gone
RERUN = "remove it and resume (--resume makes it again), or start over with --force"
#: what to do about a file written by a newer evite
NEWER = "read it with the evite that wrote it, or start over with --force"


class BadFile(ValueError):
    """A file the tools wrote that cannot be read back: ``str()`` is one line naming the file, what is wrong and
    what to do.

    Attributes:
        path: the file.
        what: what is wrong with it.
        todo: what to do about it.
    """

    def __init__(self, path, what: str, todo: str):
        self.path, self.what, self.todo = Path(path), what, todo
        super().__init__(f"{path}: {what}; {todo}")


def quoted(text: str, limit: int = 40) -> str:
    """``text`` in quotes with every character outside printable ASCII escaped, cut after ``limit`` characters."""
    shown = "".join(c if " " <= c <= "~" else c.encode("unicode_escape").decode("ascii") if ord(c) < 256
                    else f"\\u{ord(c):04x}" for c in text[:limit])
    return f"'{shown}{'...' if len(text) > limit else ''}'"


def check_format(path, got: str, want: str, *, kind: str, todo: str) -> None:
    """Refuses a file whose format is not ``want`` (``NAME-VERSION``, e.g. ``evite-run-1``), naming both: a file
    of a newer version of the same format is said to be newer.

    Raises:
        BadFile: another format, or another version of it.
    """
    if got == want:
        return
    family, _, version = want.rpartition("-")
    m = re.fullmatch(re.escape(family) + r"-(\d+)", got)
    if m and int(m[1]) > int(version):
        raise BadFile(path, f"written in format {got}, newer than this evite reads ({want})", NEWER)
    if m:
        raise BadFile(path, f"written in format {got}, older than this evite reads ({want})", todo)
    raise BadFile(path, f"not {kind}: its format is {quoted(got)}, expected {want}", todo)


@dataclasses.dataclass(frozen=True)
class Array:
    """What one key of an ``.npz`` must hold.

    Attributes:
        dtype: an exact dtype (``"float32"``) or a family: ``"int"``, ``"float"``, ``"number"`` or ``"text"``.
        shape: one entry per axis: a length, a name (every axis of that name, in any key, has one length, which
            ``sizes`` may give) or None (any length); ``()`` is a scalar.
    """

    dtype: str
    shape: tuple = ()


_FAMILIES = {"int": "iu", "float": "f", "number": "iuf", "text": "U"}
_ZIP_MAGIC = (b"PK\x03\x04", b"PK\x05\x06")


class Arrays(dict):
    """The arrays read from an ``.npz``, by key; ``files`` lists the keys, as an open ``np.load`` does."""

    @property
    def files(self) -> list[str]:
        return list(self)


def _unreadable(e: BaseException) -> str:
    """What a member of an ``.npz`` that numpy or zipfile refused has, in words."""
    if isinstance(e, zipfile.BadZipFile):
        return "fails its CRC check: the file is damaged" if "CRC" in str(e) else "is damaged"
    if isinstance(e, (EOFError, zlib.error)):
        return "is cut short: the file is truncated"
    if isinstance(e, ValueError) and "pickle" in str(e).lower():
        return "holds pickled objects, which evite never reads"
    if isinstance(e, OSError) and e.strerror:
        return f"cannot be read: {e.strerror}"
    return f"cannot be read ({type(e).__name__})"


def open_npz(path, *, kind: str, todo: str) -> np.lib.npyio.NpzFile:
    """An ``.npz`` opened without pickle, or BadFile naming it: empty, not a zip archive (garbage), cut short."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            head = f.read(4)
    except IsADirectoryError:
        raise BadFile(path, f"a folder, not {kind}", "remove it") from None
    except OSError as e:
        raise BadFile(path, f"cannot be read: {e.strerror}", todo) from None
    if not head:
        raise BadFile(path, f"an empty file, not {kind}", todo)
    if head not in _ZIP_MAGIC:
        raise BadFile(path, f"not {kind}: not an .npz file (garbage, or another kind of file)", todo)
    try:
        return np.load(path, allow_pickle=False)
    except Exception:  # noqa: BLE001  (whatever numpy and zipfile raise on a damaged archive)
        raise BadFile(path, f"not {kind}: a damaged .npz file (cut short, or overwritten)", todo) from None


def read_npz(path, keys: dict[str, Array], *, kind: str, todo: str, fmt: str | None = None, optional=(),
             sizes: dict | None = None) -> Arrays:
    """Reads the ``keys`` of an ``.npz`` the tools wrote, each checked for its dtype and shape.

    Args:
        path: the file.
        keys: what each key must hold; those in ``optional`` may be missing (files written before they were).
        kind: what the file is, for messages ("a run file").
        todo: what to do about a bad one, for messages.
        fmt: the format (``NAME-VERSION``) its ``format`` key must hold (:func:`check_format`), or None.
        sizes: lengths of named axes known beforehand (from the config that made the file).

    Raises:
        BadFile: the file is unreadable, of another format or version, misses a key, or a key's dtype or shape
            is not what it must be (naming the key and both).
    """
    path = Path(path)
    with open_npz(path, kind=kind, todo=todo) as z:
        names = set(z.files)
        want = ({"format": Array("text")} if fmt else {}) | keys
        missing = [k for k in want if k not in names and k not in optional]
        if fmt and "format" in missing:
            raise BadFile(path, f"not {kind}: it has no format key", todo)
        got = Arrays()
        for k in want:
            if k not in names:
                continue
            try:
                got[k] = z[k]
            except Exception as e:  # noqa: BLE001
                raise BadFile(path, f"key '{k}' {_unreadable(e)}", todo) from None
    if fmt:
        if got["format"].shape != () or got["format"].dtype.kind != "U":
            raise BadFile(path, f"not {kind}: its format key holds no name", todo)
        check_format(path, str(got["format"]), fmt, kind=kind, todo=todo)
    if missing:
        raise BadFile(path, f"not {kind}: key(s) {', '.join(missing)} missing", todo)
    bound = dict(sizes or {})
    for k, spec in keys.items():
        if k in got:
            _check_array(path, k, got[k], spec, bound, todo)
    return got


def _check_array(path: Path, key: str, a: np.ndarray, spec: Array, bound: dict, todo: str) -> None:
    family = _FAMILIES.get(spec.dtype)
    if (a.dtype.kind not in family) if family else a.dtype != np.dtype(spec.dtype):
        raise BadFile(path, f"key '{key}' holds {a.dtype} values, expected {spec.dtype}", todo)
    want = tuple(bound.get(s, s) if isinstance(s, str) else s for s in spec.shape)
    ok = a.ndim == len(spec.shape) and all(w is None or isinstance(w, str) or n == w for n, w in zip(a.shape, want))
    if not ok:
        shown = "(" + ", ".join("n" if w is None or isinstance(w, str) else str(w) for w in want) + \
                ("," if len(want) == 1 else "") + ")"
        raise BadFile(path, f"key '{key}' has shape {a.shape}, expected {shown}", todo)
    for n, s in zip(a.shape, spec.shape):
        if isinstance(s, str):
            bound.setdefault(s, n)
