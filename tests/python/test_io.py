"""Atomic writes, stale temporaries of killed writers, and the lock of an output folder."""

import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from evite.io import LOCK_NAME, atomic_path, clean_stale_temporaries, folder_lock, write_text

_WRITE_AND_HANG = """
import sys, time
from evite.io import atomic_path
with atomic_path(sys.argv[1]) as tmp:
    open(tmp, "w").write("half a figure")
    print(tmp, flush=True)
    time.sleep(600)
"""

_HOLD_LOCK = """
import sys, time
from evite.io import folder_lock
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


def test_atomic_write_replaces_in_one_rename(tmp_path):
    f = tmp_path / "a.txt"
    write_text(f, "one")
    with atomic_path(f) as tmp:
        Path(tmp).write_text("two")
        assert f.read_text() == "one"
    assert f.read_text() == "two"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]
