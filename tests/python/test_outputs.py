"""Atomic writes, stale temporaries of killed writers, and the lock of an output folder."""

import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from evite.outputs import (LOCK_NAME, atomic_path, clean_stale_temporaries, folder_lock, remove_unwritten, write_files,
                           write_text)

_WRITE_AND_HANG = """
import sys, time
from evite.outputs import atomic_path
with atomic_path(sys.argv[1]) as tmp:
    open(tmp, "w").write("half a figure")
    print(tmp, flush=True)
    time.sleep(600)
"""

_HOLD_LOCK = """
import sys, time
from evite.outputs import folder_lock
with folder_lock(sys.argv[1], "evite reproduce"):
    print("locked", flush=True)
    time.sleep(600)
"""


def _child(script: str, *args: str) -> tuple[subprocess.Popen, str]:
    p = subprocess.Popen([sys.executable, "-c", script, *args], stdout=subprocess.PIPE, text=True)
    return p, p.stdout.readline().strip()


def test_a_killed_writer_leaves_a_temporary_that_cleaning_removes_and_a_live_one_stays(tmp_path):
    target = tmp_path / "sub" / "fig2.png"
    killed, tmp = _child(_WRITE_AND_HANG, str(target))
    killed.send_signal(signal.SIGKILL)
    killed.wait()
    assert Path(tmp).is_file() and not target.exists()  # what the kill left
    live, live_tmp = _child(_WRITE_AND_HANG, str(tmp_path / "table1.csv"))
    try:
        unrelated = tmp_path / ".notes.tmp"
        unrelated.write_text("not ours")
        assert clean_stale_temporaries(tmp_path) == [Path(tmp)]
        assert not Path(tmp).exists()
        assert Path(live_tmp).is_file() and unrelated.is_file()
    finally:
        live.kill()
        live.wait()


def test_a_second_holder_is_refused_naming_the_first_and_a_kill_frees_the_lock(tmp_path):
    holder, ready = _child(_HOLD_LOCK, str(tmp_path))
    assert ready == "locked"
    try:
        with pytest.raises(ValueError) as e:
            with folder_lock(tmp_path, "evite reproduce"):
                pass
        assert str(e.value) == (f"{tmp_path}: in use by evite reproduce (pid {holder.pid} on host {socket.gethostname()}); "
                                "wait for it to end or choose another folder")
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    with folder_lock(tmp_path, "evite evolve") as lock:
        assert lock.read_text() == f"evite evolve (pid {os.getpid()} on host {socket.gethostname()})\n"


@pytest.mark.slow
def test_a_second_reproduction_into_a_held_folder_exits_2_saying_who_holds_it(tmp_path):
    out = tmp_path / "out"
    holder, _ = _child(_HOLD_LOCK, str(out))
    try:
        before = sorted(p.name for p in out.iterdir())
        r = subprocess.run([sys.executable, "-m", "evite", "reproduce", "--preset", "quick", "--resume", "--out", str(out),
                            "--no-progress"], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2
        assert r.stderr == (f"evite reproduce: error: {out}: in use by evite reproduce (pid {holder.pid} on host "
                            f"{socket.gethostname()}); wait for it to end or choose another folder\n")
        assert sorted(p.name for p in out.iterdir()) == before == [LOCK_NAME]
    finally:
        holder.kill()
        holder.wait()


def test_a_run_refused_after_taking_its_lock_leaves_no_folder_and_a_run_that_wrote_keeps_its_results(tmp_path, capsys):
    from types import SimpleNamespace

    from evite.cli import run

    def refused_in_the_lock(args):
        with folder_lock(args.out, "evite test"):
            raise ValueError("a bad argument found late")

    def failed_after_a_result(args):
        with folder_lock(args.out, "evite test"):
            write_text(Path(args.out) / "log.csv", "generation\n")
            raise ValueError("a failure after some work")

    out = tmp_path / "new" / "out"
    assert run(SimpleNamespace(command="test", out=str(out), func=refused_in_the_lock)) == 2
    assert capsys.readouterr().err == "evite test: error: a bad argument found late\n"
    assert not (tmp_path / "new").exists()
    assert run(SimpleNamespace(command="test", out=str(out), func=failed_after_a_result)) == 2
    assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME, "log.csv"]  # kept, to resume


def test_a_folder_whose_lock_is_held_is_not_removed(tmp_path):
    held = tmp_path / "held"
    holder, _ = _child(_HOLD_LOCK, str(held))
    try:
        assert not remove_unwritten(held) and (held / LOCK_NAME).is_file()
    finally:
        holder.kill()
        holder.wait()
    assert remove_unwritten(held) and not held.exists()


def test_atomic_write_replaces_in_one_rename(tmp_path):
    f = tmp_path / "a.txt"
    write_text(f, "one")
    with atomic_path(f) as tmp:
        Path(tmp).write_text("two")
        assert f.read_text() == "one"
    assert f.read_text() == "two"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_write_files_writes_text_bytes_and_figures_in_the_mappings_order_and_stops_at_a_failure(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    import evite.outputs as outputs

    fig = Figure(figsize=(1, 1), dpi=10)
    order = []
    real = outputs.atomic_path

    def recorded(path, **kw):
        order.append(Path(path).name)
        return real(path, **kw)

    monkeypatch.setattr(outputs, "atomic_path", recorded)
    paths = write_files(tmp_path, {"b.txt": "text", "a.bin": b"\x00\x01", "c.png": fig})
    assert order == ["b.txt", "a.bin", "c.png"]
    assert paths == {"b.txt": tmp_path / "b.txt", "a.bin": tmp_path / "a.bin", "c.png": tmp_path / "c.png"}
    assert (tmp_path / "b.txt").read_text() == "text" and (tmp_path / "a.bin").read_bytes() == b"\x00\x01"
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # a content that is none of the three fails there, and what follows it is not written
    with pytest.raises(AttributeError):
        write_files(tmp_path / "x", {"first.txt": "1", "bad.png": object(), "last.txt": "3"})
    assert sorted(p.name for p in (tmp_path / "x").iterdir()) == ["first.txt"]
