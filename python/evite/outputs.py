"""Writing results atomically (a reader never sees half a file), and the lock and leftovers of an output folder."""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import re
import shutil
import socket
import sys
import uuid
from pathlib import Path

from evite.readback import BadFile, quoted
from evite.testpoints import reach


class WriteFailed(OSError):
    """A file that could not be written (a full disk, a read-only folder): ``str()`` is one line naming the file,
    not its temporary, and the errno. Nothing of the new content is left: the file keeps what it held before.

    Constructed as an OSError, ``WriteFailed(errno, strerror, filename)``, so that it crosses from a worker process.
    """

    def __str__(self) -> str:
        return self.message()

    def message(self, *, resume: bool = True) -> str:
        """The one line; ``resume``: whether the command that failed takes ``--resume``, which the advice names."""
        name = errno.errorcode.get(self.errno, str(self.errno))
        return (f"{self.filename}: cannot write it: {self.strerror} ({name}); the file is as it was before: free space "
                f"or make its folder writable, then run again" + (" (with --resume to continue)" if resume else ""))


#: the errors of a write that say the disk, not the data, is at fault
_WRITE_ERRORS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EFBIG, errno.EIO, errno.EACCES, errno.EPERM}


def _write_failed(path: Path, e: OSError, tmp: str | None = None) -> OSError:
    """``e`` as a WriteFailed naming ``path``, when it is a failure to write ``path`` (its temporary, or its folder);
    any other error as it is."""
    if isinstance(e, WriteFailed) or e.errno not in _WRITE_ERRORS:
        return e
    if e.filename not in (None, tmp, str(path)) and not str(path).startswith(str(e.filename)):
        return e
    return WriteFailed(e.errno, e.strerror or os.strerror(e.errno), str(path))


def _commit(tmp: str, path: Path) -> None:
    """The bytes of ``tmp`` reach the disk, then ``path`` names them, in one rename."""
    with open(tmp, "rb+") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, *, point: str | None = None):
    """Yields a temporary path beside ``path``; on success it replaces ``path`` in one rename.

    This is the one function through which every result is written. A write that fails (an exception in the
    block, or in the fsync and rename after it) removes the temporary and leaves ``path`` as it was; a failure
    of the disk (ENOSPC, EROFS, EDQUOT, ...) is raised as :class:`WriteFailed`, naming ``path``.

    ``point`` names the write's test points (:mod:`evite.testpoints`: ``POINT:before``, ``:during``, ``:after``);
    by default ``write:PATH``.
    """
    path = Path(path)
    point = point or f"write:{path}"
    reach(f"{point}:before")
    # a fresh name beside the target, created with the usual permissions (umask), unlike mkstemp's 0600
    tmp = str(path.parent / f".{path.name}.{os.getpid()}.{uuid.uuid4().hex}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(tmp, "xb"):
            pass
    except OSError as e:
        raise _write_failed(path, e, tmp) from None
    try:
        yield tmp
        reach(f"{point}:during")
        _commit(tmp, path)
    except BaseException as e:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(e, OSError):
            failed = _write_failed(path, e, tmp)
            if failed is not e:
                raise failed from None
        raise
    reach(f"{point}:after")


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Writes text atomically."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)
    return Path(path)


def write_bytes(path: str | os.PathLike, data: bytes, *, point: str | None = None) -> Path:
    """Writes bytes atomically (``point``: as :func:`atomic_path`'s)."""
    with atomic_path(path, point=point) as tmp:
        Path(tmp).write_bytes(data)
    return Path(path)


def save_png(fig, path: str | os.PathLike) -> Path:
    """Writes a ``matplotlib.figure.Figure`` as a PNG atomically. The figure is drawn by its own Agg canvas:
    neither pyplot nor the session's backend is touched."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    return Path(path)


def write_files(folder: str | os.PathLike, files) -> dict[str, Path]:
    """Writes the files of a mapping of names to contents into ``folder``, each atomically and in the mapping's
    order (so that the last can mark the others as written): a ``str`` as text, ``bytes`` as they are, and a
    figure as a PNG (:func:`save_png`). Returns each name's path."""
    folder, paths = Path(folder), {}
    for name, content in files.items():
        if isinstance(content, str):
            paths[name] = write_text(folder / name, content)
        elif isinstance(content, bytes):
            paths[name] = write_bytes(folder / name, content)
        else:
            paths[name] = save_png(content, folder / name)
    return paths


#: what atomic_path names its temporaries: .NAME.PID.UUID.tmp
_TEMPORARY = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)\.(?P<uuid>[0-9a-f]{32})\.tmp$")

#: the lock file of an output folder
LOCK_NAME = ".evite.lock"
#: what a lock file records of its holder
_HOLDER = re.compile(r"evite [a-z]+ \(pid \d+ on host [^\s()]+\)")


def check_out(out: str | os.PathLike, *, resume: bool = False, force: bool = False) -> list[Path]:
    """Refuses what :func:`prepare_out` refuses, touching nothing; returns what ``out`` holds besides its lock.

    Raises:
        ValueError: ``out`` is a file, or not empty without ``resume`` or ``force``.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"{out}: --out exists and is not a folder")
    held = [p for p in out.iterdir() if p.name != LOCK_NAME] if out.is_dir() else []
    if held and not (resume or force):
        raise ValueError(f"{out}: --out is not empty: add --resume to continue what is there, or --force to clear it")
    return held


def prepare_out(out: str | os.PathLike, *, resume: bool = False, force: bool = False) -> Path:
    """The one rule of every command's ``--out``: a folder (made if missing) that is empty, unless ``resume``
    continues what is there or ``force`` clears it first.

    Raises:
        ValueError: ``out`` is a file, not empty without ``resume`` or ``force``, or cannot be made or written (a
            read-only file system, a full disk): checked with a file made and removed there, before any work.
    """
    out = Path(out)
    held = check_out(out, resume=resume, force=force)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".evite-probe.{os.getpid()}.{uuid.uuid4().hex}.tmp"
        probe.touch(exist_ok=False)  # a folder that takes no file is refused before any work, not after it
        probe.unlink()
    except OSError as e:
        if e.errno not in _WRITE_ERRORS:
            raise
        name = errno.errorcode.get(e.errno, str(e.errno))
        raise ValueError(f"{out}: --out cannot be written: {e.strerror} ({name}): make it writable, or choose another "
                         "--out") from None
    if force:
        for p in held:
            shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
    return out


def missing_root(path: str | os.PathLike) -> Path | None:
    """The outermost folder of ``path`` that does not exist yet (``path`` itself or one of its parents), or None
    when ``path`` exists: what a run into ``path`` would make."""
    path = Path(path).absolute()
    if os.path.lexists(path):
        return None
    while not os.path.lexists(path.parent):
        path = path.parent
    return path


def remove_unwritten(folder: str | os.PathLike) -> bool:
    """Removes ``folder``, made by a run that was then refused, when it holds nothing but folders and lock files
    no process holds; a folder holding anything else is kept. Returns whether it was removed."""
    folder = Path(folder)
    if not folder.is_dir() or folder.is_symlink():
        return False
    for p in folder.rglob("*"):
        if p.is_symlink() or not (p.is_dir() or p.name == LOCK_NAME):
            return False
        if p.name == LOCK_NAME:
            fd = os.open(p, os.O_RDONLY)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # held: another run uses the folder
            except BlockingIOError:
                return False
            finally:
                os.close(fd)
    shutil.rmtree(folder)
    return True


def _running(pid: int) -> bool:
    """Whether a process of this id runs on this host."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Removes, under ``folder``, the temporaries of :func:`atomic_path` whose writer no longer runs.

    A writer killed between creating its temporary and renaming it leaves
    ``.NAME.PID.UUID.tmp`` behind; a resumed run calls this (holding the
    folder's lock) before it writes. Returns the files removed.
    """
    removed = []
    for p in Path(folder).rglob(".*.tmp"):
        m = _TEMPORARY.match(p.name)
        if m and p.is_file() and not _running(int(m["pid"])):
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
                removed.append(p)
    return removed


@contextlib.contextmanager
def folder_lock(folder: str | os.PathLike, command: str):
    """Holds an exclusive lock on an output folder (created if needed) while the block runs.

    The lock is ``flock`` on ``FOLDER/.evite.lock``, which also records who holds
    it; the system releases it when its holder ends, however it ends.

    Raises:
        ValueError: another process holds the lock, naming its command, pid and host.
    """
    folder = Path(folder)
    path = folder / LOCK_NAME
    if path.is_symlink() or (path.exists() and not path.is_file()):
        what = "a link" if path.is_symlink() else "a folder" if path.is_dir() else "not a regular file"
        raise BadFile(path, f"{what}, not a lock file", "remove it")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as e:
        raise _write_failed(path, e) from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ValueError(f"{folder}: in use by {_holder(os.pread(fd, 512, 0))}; wait for it to end or choose "
                             f"another folder") from None
        _take_over(path, os.pread(fd, 512, 0))
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{command} (pid {os.getpid()} on host {socket.gethostname()})\n".encode(), 0)
        except OSError as e:
            raise _write_failed(path, e) from None
        yield path
    finally:
        os.close(fd)


def _take_over(path: Path, record: bytes) -> None:
    """Says so, in one line on stderr, when a lock taken over records a holder no evite wrote: the file is a record,
    not data, and is rewritten (an empty one is a holder killed before it wrote its record)."""
    text = record.decode("utf-8", "replace").strip()
    if text and not _HOLDER.fullmatch(text):
        print(f"evite: {path}: records no holder evite wrote ({quoted(text)}); nobody holds it: taking it over",
              file=sys.stderr)


def _holder(record: bytes) -> str:
    """Who holds a lock, as its file records it: the command, pid and host, or, for a record no evite wrote (the
    file is a record, not data: a lock nobody holds is taken over and rewritten), what it holds, escaped."""
    text = record.decode("utf-8", "replace").strip()
    if _HOLDER.fullmatch(text):
        return text
    return f"another process (its lock file records {quoted(text)})" if text else "another process"
