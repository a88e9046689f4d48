"""Executors: the same seed gives the same run whatever runs the rollouts."""

import contextlib
import os
from pathlib import Path

import numpy as np
import pytest

from evite.evolution import load_archive, run_evolution
from evite.params import Config
from evite.executors import DaskExecutor, LocalExecutor, ProcessExecutor, make_executor

#: a quick reproduction's phase 1 as one run of one lineage per arena, shared by the runs (phase1/ARENA/): the
#: layout the tests of processes below watch
ONE_PHASE1 = ["--phase1-runs", "shared", "--lineages", "1"]

CFG = Config().with_values({"phase1.arena": "easy", "phase1.generations": 3, "phase1.parents": 2, "phase1.offspring": 5,
                            "sim.steps": 250, "seed": 7, "phase1.archive_epochs": 1})


def _run(tmp_path, name, executor):
    with executor as ex:
        r = run_evolution(CFG, tmp_path / name, executor=ex, progress=False)
    return (tmp_path / name / "log.csv").read_bytes(), r


@pytest.mark.slow
def test_process_pool_matches_in_process_run(tmp_path):
    log_local, local = _run(tmp_path, "local", LocalExecutor())
    log_pool, pool = _run(tmp_path, "pool", ProcessExecutor(workers=2))
    assert log_local == log_pool
    np.testing.assert_array_equal(local.best_genomes, pool.best_genomes)
    np.testing.assert_array_equal(load_archive(local.archive_path).sensors, load_archive(pool.archive_path).sensors)


@pytest.mark.slow
def test_dask_local_cluster_matches_process_pool(tmp_path):

    log_pool, pool = _run(tmp_path, "pool", ProcessExecutor(workers=2))
    log_dask, dask = _run(tmp_path, "dask", DaskExecutor(workers=2, processes=True))
    assert log_pool == log_dask
    np.testing.assert_array_equal(pool.best_genomes, dask.best_genomes)
    np.testing.assert_array_equal(load_archive(pool.archive_path).motors, load_archive(dask.archive_path).motors)


def test_process_pool_trajectories_through_shared_memory_equal_in_process_ones():
    # a small call, a larger one (the block grows), a smaller one again (the block is reused)
    from evite import _core
    from evite.arenas import arena_text
    from evite.executors import RolloutSpec

    source, text, _ = arena_text("easy")
    rng = np.random.default_rng(3)
    calls = [(3, 1), (7, 2), (2, 1)]
    pool = ProcessExecutor(workers=2)
    names = set()
    try:
        for n, epochs in calls:
            spec = RolloutSpec(text, source, {"epochs": epochs, "steps": 120})
            genomes = rng.normal(0, 1, (n, _core.GENOME_SIZE)).astype(np.float32)
            seeds = np.arange(n, dtype=np.uint64) + 10
            want = LocalExecutor().rollout(spec, genomes, seeds)
            got = pool.rollout(spec, genomes, seeds)
            names.add(pool._shm.name)
            for field in ("sensors", "motors", "collisions"):
                np.testing.assert_array_equal(getattr(got, field), getattr(want, field))
            assert got.sensors.shape == (n, epochs, 120, 8) and got.collisions.shape == (n, epochs)
    finally:
        pool.close()
    assert len(names) == 2  # grown once, then reused
    for name in names:  # every block is unlinked
        assert not (Path("/dev/shm") / name.lstrip("/")).exists()


def test_unknown_executor_and_misplaced_scheduler_are_refused():
    with pytest.raises(ValueError, match="unknown executor 'gpu'"):
        make_executor("gpu")
    with pytest.raises(ValueError, match="--scheduler needs --executor dask"):
        make_executor("process", scheduler="tcp://127.0.0.1:8786")
    with pytest.raises(ValueError, match="workers must be >= 1"):
        ProcessExecutor(workers=0)


def _square(x: int) -> int:
    return x * x


@pytest.mark.parametrize("make", [LocalExecutor, lambda: ProcessExecutor(workers=2),
                                  lambda: DaskExecutor(workers=2, processes=False)])
def test_map_unordered_runs_every_task_once(make):
    with make() as ex:
        got = list(ex.map_unordered(_square, range(12)))
    assert sorted(got) == [k * k for k in range(12)]


# --- no process or shared block outlives the calling process ---------------------------------

_HOLD_A_POOL = """
import json, time
from evite.executors import ProcessExecutor
if __name__ == "__main__":
    ex = ProcessExecutor(workers=2)
    ex._block(1 << 20)
    print(json.dumps({"shm": ex._shm.name}), flush=True)
    time.sleep(600)
"""


def _descendants(pid: int) -> set[int]:
    """Every process below pid, read from /proc."""
    found, todo = set(), [pid]
    while todo:
        p = todo.pop()
        for task in Path(f"/proc/{p}/task").glob("*"):
            try:
                kids = {int(x) for x in (task / "children").read_text().split()}
            except OSError:
                continue
            todo += sorted(kids - found)
            found |= kids
    return found


def _alive(pid: int) -> bool:
    # a zombie has exited; only its parent's wait is missing
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _default_sigint() -> None:
    # a shell's background job starts with Ctrl-C ignored, and a child inherits that: the command gets it back
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


@contextlib.contextmanager
def _caller(cmd, **popen):
    """A command in a session of its own, with Ctrl-C at its default whatever this process does with it; whatever
    of it still runs when the block ends is killed, group and all."""
    import signal
    import subprocess

    proc = subprocess.Popen(cmd, start_new_session=True, preexec_fn=_default_sigint, **popen)
    try:
        yield proc
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def _wait_gone(pids, paths=(), seconds: float = 30.0) -> tuple[set, list]:
    import time

    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        alive = {p for p in pids if _alive(p)}
        left = [p for p in paths if Path(p).exists()]
        if not alive and not left:
            break
        time.sleep(0.2)
    return alive, left


@pytest.mark.slow
@pytest.mark.parametrize("sig", ["SIGKILL", "SIGTERM"])
def test_workers_forkserver_and_tracker_die_with_a_killed_caller_and_the_block_is_unlinked(tmp_path, sig):
    import json
    import signal
    import subprocess
    import sys

    script = tmp_path / "hold.py"
    script.write_text(_HOLD_A_POOL)
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        shm = Path("/dev/shm") / json.loads(proc.stdout.readline())["shm"]
        tree = _descendants(proc.pid)
        # the forkserver, its two workers and the resource tracker
        assert len(tree) == 4 and shm.exists()
        proc.send_signal(getattr(signal, sig))
        proc.wait(timeout=30)
        alive, left = _wait_gone(tree, [shm])
        assert alive == set(), f"still running after the caller's {sig}: {sorted(alive)}"
        assert left == []
    finally:
        proc.kill()
        proc.wait()


@pytest.mark.slow
def test_ctrl_c_during_an_evolution_prints_one_line_and_leaves_no_process(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    cmd = [sys.executable, "-m", "evite", "evolve", "--arena", "easy", "--generations", "1000", "--offspring", "8",
           "--steps", "2000", "--workers", "2", "--no-progress", "--out", str(tmp_path / "run")]
    with _caller(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as proc:
        deadline = time.monotonic() + 60
        while len(_descendants(proc.pid)) < 4 and time.monotonic() < deadline:
            time.sleep(0.2)
        tree = _descendants(proc.pid)
        assert len(tree) >= 4
        time.sleep(1.0)  # the workers are inside their rollouts
        os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 130
        assert err == "evite evolve: interrupted\n"
        alive, _ = _wait_gone(tree)
        assert alive == set()


@pytest.mark.slow
@pytest.mark.parametrize("sig", ["SIGKILL", "SIGTERM"])
def test_dask_workers_die_with_a_killed_reproduction(tmp_path, sig):
    # the LocalCluster's worker processes are Dask's: each watches a pipe whose only writer is the caller
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "evite", "reproduce", "--preset", "quick", "--executor", "dask", "--workers", "2",
           "--no-progress", "--out", str(out), *ONE_PHASE1]
    with _caller(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as proc:
        deadline = time.monotonic() + 120
        log = out / "phase1" / "easy" / "log.csv"
        while not log.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        assert log.exists(), "phase 1 did not begin"  # the workers are inside their rollouts
        tree = _descendants(proc.pid)
        assert len(tree) >= 3  # two workers and multiprocessing's resource tracker
        proc.send_signal(getattr(signal, sig))
        proc.wait(timeout=30)
        alive, _ = _wait_gone(tree, seconds=10)
        assert alive == set(), f"still running after the caller's {sig}: {sorted(alive)}"


@pytest.mark.slow
def test_an_executor_says_whether_its_tasks_run_in_processes_of_their_own():
    # what a caller may hand to the workers from a thread of its own while it works on (evite reproduce's overlap)
    assert not LocalExecutor().apart
    with ProcessExecutor(workers=1) as one, ProcessExecutor(workers=2) as two:
        assert not one.apart and two.apart
    with DaskExecutor(workers=1, processes=False) as threads, DaskExecutor(workers=1, processes=True) as procs:
        assert not threads.apart and procs.apart


@pytest.mark.slow
def test_an_interrupted_reproduction_ends_at_once_with_work_in_the_background(tmp_path):
    # Ctrl-C to the caller alone (not its workers) during the report, with the background thread waiting on the
    # replay pages' runs: Curiosity's panel of maze is held in its worker (frozen at a test point,
    # evite.testpoints), so the pages wait in the background thread while this process writes the report. The call
    # ends interrupted, without waiting for that work (which can never finish here), writes no page of it and
    # leaves no process behind
    import re
    import signal
    import subprocess
    import sys
    import time

    from evite.testpoints import ENV

    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "evite", "reproduce", "--preset", "quick", "--workers", "2", "--no-progress",
           "--generations", "3", "--runs", "1", "--epochs", "10", "--out", str(out), *ONE_PHASE1]
    env = {**os.environ, ENV: "replay:maze:curiosity"}
    with _caller(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env) as proc:
        line = proc.stderr.readline().decode()
        while line == "\n":
            line = proc.stderr.readline().decode()
        held = int(re.fullmatch(r"evite: test stop at replay:\S+ \(pid (\d+)\)\n", line)[1])
        assert held != proc.pid, "the replay pages' panel ran in the caller, not in a worker"
        # the group froze; all of it but the held panel goes on, and the report is written meanwhile
        deadline = time.monotonic() + 180  # a guard against a hang, not a measure of speed
        while _alive(held) and Path(f"/proc/{held}/stat").read_text().rsplit(")", 1)[1].split()[0] != "T":
            time.sleep(0.01)
        tree = _descendants(proc.pid)
        for pid in {proc.pid, *tree} - {held}:
            os.kill(pid, signal.SIGCONT)
        while not (out / "phase1.md").exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert (out / "table1.csv").exists() and (out / "phase1.md").exists(), "the report was not written"
        assert proc.poll() is None
        proc.send_signal(signal.SIGINT)
        # had the call waited for the background's work, it would wait for ever: the panel is frozen
        proc.wait(timeout=60)
        assert proc.returncode == 130 and b"interrupted" in proc.stderr.read()
        assert not (out / "replay-maze.html").exists(), "a page that waited on the held panel was written"
        alive, _ = _wait_gone(tree, seconds=30)
        assert alive == set(), f"still running after the interrupt: {sorted(alive)}"

