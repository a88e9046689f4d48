"""The test points (evite.testpoints): a run freezes where EVITE_TEST_STOP_AT names, and nowhere without it."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from evite.testpoints import ENV, reach

#: a write of x.txt through atomic_path, then a line on stdout
_WRITE = """
import sys
from evite.outputs import write_text
write_text(sys.argv[1], "new")
print("written", flush=True)
"""


def _state(pid: int) -> str:
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]


def _frozen(tmp_path, point: str):
    """A process that writes x.txt (holding "old") with EVITE_TEST_STOP_AT=point, once it has frozen."""
    (tmp_path / "x.txt").write_text("old")
    proc = subprocess.Popen([sys.executable, "-c", _WRITE, str(tmp_path / "x.txt")], env={**os.environ, ENV: point},
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    lines = [proc.stderr.readline(), proc.stderr.readline()]
    deadline = time.monotonic() + 60  # a guard against a hang
    while _state(proc.pid) != "T" and time.monotonic() < deadline:
        time.sleep(0.01)
    return proc, lines


@pytest.mark.parametrize("depth, held", [("before", "old"), ("during", "old"), ("after", "new")])
def test_a_write_freezes_at_each_depth_and_goes_on_when_continued(tmp_path, depth, held):
    proc, lines = _frozen(tmp_path, f"write:*/x.txt:{depth}")
    try:
        assert lines == ["\n", f"evite: test stop at write:{tmp_path / 'x.txt'}:{depth} (pid {proc.pid})\n"]
        assert _state(proc.pid) == "T"
        # during: the temporary holds the new bytes, the file the old ones; before: no temporary yet
        temporaries = [p.read_text() for p in tmp_path.glob(".x.txt.*.tmp")]
        assert (tmp_path / "x.txt").read_text() == held
        assert temporaries == (["new"] if depth == "during" else [])
        os.killpg(proc.pid, signal.SIGCONT)
        out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 0 and out == "written\n"
        assert (tmp_path / "x.txt").read_text() == "new" and not list(tmp_path.glob(".x.txt.*.tmp"))
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def test_a_kill_at_a_point_during_a_write_leaves_the_old_file_and_a_temporary(tmp_path):
    proc, _ = _frozen(tmp_path, "write:*/x.txt:during")
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert (tmp_path / "x.txt").read_text() == "old" and len(list(tmp_path.glob(".x.txt.*.tmp"))) == 1


def test_no_point_stops_a_run_without_the_variable_or_when_none_matches(tmp_path, monkeypatch, capfd):
    monkeypatch.delenv(ENV, raising=False)
    reach("write:/x:during")
    monkeypatch.setenv(ENV, "write:*/y:during")
    reach("write:/x:during")
    reach("write:/y:before")
    assert capfd.readouterr() == ("", "")
    for env in ({k: v for k, v in os.environ.items() if k != ENV}, {**os.environ, ENV: "kmeans:*"}):
        r = subprocess.run([sys.executable, "-c", _WRITE, str(tmp_path / "x.txt")], env=env, capture_output=True,
                           text=True, timeout=60)
        assert (r.returncode, r.stdout, r.stderr) == (0, "written\n", "")
