"""A full disk and a read-only folder: a write that fails with ENOSPC or EROFS leaves no partial file and no
temporary, says one line naming the file and the errno, exits 2 and keeps the previous result; resuming once the
disk takes writes again finishes with the bytes of an undisturbed run.

Where this machine lets the tests mount (root with CAP_SYS_ADMIN, as here and on CI), the disk is a real one: a
tmpfs of a few megabytes filled to the brim, and a read-only bind mount of a folder of the reproduction. Where it
does not, those tests skip and the same failures are injected as an OSError at the one function every write goes
through (``evite.outputs._commit``, inside ``atomic_path``); the injected tests run everywhere. Under
EVITE_REQUIRE_MOUNT=1, which make test sets, a refused mount fails the test instead of skipping it: there the real
disk is what is tested.
"""

import errno
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from evite import outputs
from evite.cli import main
from mounts import mounted, read_only

RUN = Path("runs/easy/curiosity/run00.npz")


def _resume(out: Path, options: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "evite", "reproduce", "--config", str(options), "--out", str(out),
                           "--resume", "--no-progress", *extra], capture_output=True, text=True, timeout=600)


def _snapshot(folder: Path) -> dict:
    """Every file under ``folder`` but its lock, whose record names the last holder."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != outputs.LOCK_NAME}


def _results(folder: Path) -> dict:
    files = ["table1.csv", "stats.md", *sorted(str(p.relative_to(folder)) for p in (folder / "runs").rglob("*.npz"))]
    return {f: (folder / f).read_bytes() for f in files}


def _temporaries(folder: Path) -> list[str]:
    return sorted(str(p) for p in folder.rglob(".*.tmp"))


def _refusal(path: Path, name: str, text: str) -> str:
    return (f"evite reproduce: error: {path}: cannot write it: {text} ({name}); the file is as it was before: free "
            f"space or make its folder writable, then run again (with --resume to continue)\n")


def _a_run_to_make_again(small_reproduction: Path, out: Path) -> Path:
    """The small reproduction copied to ``out`` less one run file, which a resume makes again; the options beside."""
    shutil.copytree(small_reproduction, out)
    (out / RUN).unlink()
    options = out.parent / "options.toml"
    shutil.copy(out / "config.toml", options)
    return options


def _fill(folder: Path, leave: int) -> Path:
    """A file that leaves ``leave`` bytes free on the file system of ``folder``."""
    st = os.statvfs(folder)
    ballast = folder / "ballast"
    with open(ballast, "wb") as f:
        f.write(b"\0" * max(st.f_bavail * st.f_frsize - leave, 0))
    return ballast


@pytest.mark.slow
def test_a_full_disk_names_the_file_and_enospc_keeps_what_was_there_and_resume_ends_the_same(small_reproduction,
                                                                                            tmp_path):
    with mounted(tmp_path / "disk", "-t", "tmpfs", "-o", "size=16m", "evite-test") as disk:
        out = disk / "repro"
        options = _a_run_to_make_again(small_reproduction, out)
        # room for config.toml, rewritten first, not for the run file (86 kB), written by a worker process
        ballast = _fill(disk, 48 * 1024)
        before = _snapshot(out)
        r = _resume(out, options, "--workers", "2")
        assert r.returncode == 2, r.stderr
        assert r.stderr == _refusal(out / RUN, "ENOSPC", "No space left on device")
        assert _temporaries(disk) == [] and not (out / RUN).exists()
        after = _snapshot(out)
        assert after == before  # every result there before is there byte for byte: table1.csv, the other runs
        # a report on a disk with no byte free keeps the report it had
        ballast.unlink()
        (out / RUN).write_bytes((small_reproduction / RUN).read_bytes())
        _fill(disk, 0)
        before = _snapshot(out)
        capture = subprocess.run([sys.executable, "-m", "evite", "report", str(out)], capture_output=True, text=True)
        assert capture.returncode == 2 and capture.stderr.count("\n") == 1, capture.stderr
        assert "cannot write it: No space left on device (ENOSPC); the file is as it was before" in capture.stderr
        assert _temporaries(disk) == [] and _snapshot(out) == before
        # space freed: the resume finishes as an undisturbed run did
        (disk / "ballast").unlink()
        (out / RUN).unlink()
        r = _resume(out, options, "--workers", "2")
        assert r.returncode == 0, r.stderr
        assert _results(out) == _results(small_reproduction) and _temporaries(disk) == []


@pytest.mark.slow
def test_a_read_only_folder_names_the_file_and_erofs_keeps_what_was_there_and_resume_ends_the_same(small_reproduction,
                                                                                                  tmp_path):
    out = tmp_path / "repro"
    options = _a_run_to_make_again(small_reproduction, out)
    runs = out / RUN.parent
    before = _snapshot(out)
    with read_only(runs):
        r = _resume(out, options, "--executor", "local")
        assert r.returncode == 2, r.stderr
        assert r.stderr == _refusal(out / RUN, "EROFS", "Read-only file system")
        # a whole reproduction folder read-only: its lock is the first file written
        with read_only(out):
            capture = subprocess.run([sys.executable, "-m", "evite", "report", str(out)], capture_output=True, text=True)
            assert capture.returncode == 2
            # report takes no --resume, so its advice does not name it
            assert capture.stderr == _refusal(out / outputs.LOCK_NAME, "EROFS", "Read-only file system").replace(
                "evite reproduce", "evite report").replace(" (with --resume to continue)", "")
    assert _temporaries(out) == [] and _snapshot(out) == before
    r = _resume(out, options, "--executor", "local")
    assert r.returncode == 0, r.stderr
    assert _results(out) == _results(small_reproduction)


# ---------------------------------------------------------------- the same failures, injected


# ENOSPC in make check too, as a sample of the faults (make test runs both)
@pytest.mark.parametrize("code", [errno.ENOSPC, pytest.param(errno.EROFS, marks=pytest.mark.slow)], ids=["ENOSPC", "EROFS"])
def test_an_injected_write_failure_is_named_with_its_errno_and_resume_ends_the_same(small_reproduction, tmp_path,
                                                                                  monkeypatch, capsys, code):
    out = tmp_path / "repro"
    options = _a_run_to_make_again(small_reproduction, out)
    before = _snapshot(out)
    commit = outputs._commit

    def failing(tmp: str, path: Path) -> None:
        if Path(path).name == RUN.name and Path(path).parent.name == "curiosity":
            assert Path(tmp).stat().st_size > 0  # the bytes were written to the temporary, the rename is missing
            raise OSError(code, os.strerror(code))
        commit(tmp, path)

    monkeypatch.setattr(outputs, "_commit", failing)
    args = ["reproduce", "--config", str(options), "--out", str(out), "--resume", "--executor", "local", "--no-progress"]
    capsys.readouterr()
    assert main(args) == 2
    assert capsys.readouterr().err == _refusal(out / RUN, errno.errorcode[code], os.strerror(code))
    assert _temporaries(out) == [] and _snapshot(out) == before
    monkeypatch.setattr(outputs, "_commit", commit)
    assert main(args) == 0
    assert _results(out) == _results(small_reproduction)


def test_an_error_that_is_not_the_disks_passes_through_atomic_path_as_it_is(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("before")
    with pytest.raises(ValueError, match="not a disk error"):
        with outputs.atomic_path(target):
            raise ValueError("not a disk error")
    with pytest.raises(OSError) as e:
        with outputs.atomic_path(target):
            raise OSError(errno.ENOENT, "No such file or directory", str(tmp_path / "elsewhere"))
    assert not isinstance(e.value, outputs.WriteFailed) and target.read_text() == "before" and _temporaries(tmp_path) == []
