"""The kill soak: a reproduction killed at many points of every stage, resumed after each kill, ends with the
bytes of an uninterrupted one, and no process or shared-memory block outlives a kill.

``evite reproduce`` runs as a user runs it (a subprocess, a pool of two workers, its progress on stderr). Each kill
names a point the program reaches (:mod:`evite.testpoints`, through ``EVITE_TEST_STOP_AT``): the first process of
the run that reaches it freezes its whole process group there, whatever the machine's speed. The test then
SIGKILLs that process where it stands when it is a worker, sends the kill's signal to the caller (SIGKILL and
SIGTERM in turn) and lets the rest of the group go on, as a user's kill would leave it. The points lie before,
during and after the writes of checkpoints, archives, caches, run files and the report. The progress bars say
which stage the run was in; each kill must have struck in the stage it aims at. ``make soak`` runs the 20 kills
(EVITE_SOAK_KILLS=20); ``make test`` runs 5, one in each stage of the list (phase 1, the archive re-run, k-means,
phase 2, the report).
"""

import os
import re
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from evite.params import Config, to_toml
from evite.testpoints import ENV

pytestmark = [pytest.mark.slow, pytest.mark.timeout(900)]

#: a reproduction of every stage: two phase 1s (easy, and maze for evite_local) of 12 generations, 20 k-means
#: restarts over each archive, 22 runs of 200 epochs, the report and the pages (whose runs go to the workers during
#: the report)
SOAK = {"experiment.arenas": ("easy", "maze"), "experiment.runs": 2, "experiment.epochs": 200, "sim.steps": 400,
        "seed": 2, "phase1.generations": 12, "phase1.offspring": 16, "phase1.parents": 3, "phase1.eval_epochs": 8,
        "phase1.archive_epochs": 4, "clusters.restarts": 20, "phase2.lam": 40, "phase2.mu": 10,
        "experiment.phase1_runs": "shared", "phase1.lineages": 1}

#: the stage each progress bar names, by the start of its name (the replay pages are the report's last part)
STAGES = {"evolve": "phase 1", "archive": "archive", "k-means": "k-means", "runs": "phase 2", "report": "report",
          "replay pages": "report"}
_BAR = re.compile(r"^(evolve|archive|k-means|runs|report|replay pages)\b")
_COUNT = re.compile(r"\|\s*(\d+)/(\d+) \[")
_STOPPED = re.compile(r"^evite: test stop at (?P<point>\S+) \(pid (?P<pid>\d+)\)$", re.M)


def _stage(bar: str) -> str:
    return next(stage for start, stage in STAGES.items() if bar.startswith(start))


#: (name, the test point it stops at, the stage that is): the 20 points, in the order the run reaches them. Each
#: lies in work that no earlier kill can have finished: the phase-2 runs are handed out in the order of their
#: tasks (for easy then maze: curiosity, im, evite, [evite_local,] braitenberg, random; runs 0 and 1), and a point
#: in a worker's run is followed by one several runs on, or by a count of the runs the caller has received
KILLS = [
    # phase 1 in easy: before its first checkpoint, during (the temporary written, not renamed) and after one,
    # and during the write of the best genomes that closes it
    ("evolve-easy-0-rolled", "phase1:*/phase1/easy:0:rolled", "phase 1"),
    ("evolve-easy-2-checkpoint-during", "phase1:*/phase1/easy:2:checkpoint:during", "phase 1"),
    ("evolve-easy-7-checkpoint-after", "phase1:*/phase1/easy:7:checkpoint:after", "phase 1"),
    ("evolve-easy-best-during", "write:*/phase1/easy/best.npz:during", "phase 1"),
    # the archive's re-runs done, nothing of them written
    ("archive-easy-rolled", "phase1:*/phase1/easy:archive:rolled", "archive"),
    # k-means: after some restarts of each space, and during the cache's write
    ("k-means-easy-sensors-3", "kmeans:*/phase1/easy:sensors:3", "k-means"),
    ("k-means-easy-motors-12", "kmeans:*/phase1/easy:motors:12", "k-means"),
    ("k-means-easy-written", "write:*/phase1/easy/discretisation-*.npz:during", "k-means"),
    # phase 1 in maze, for evite_local: before a checkpoint's write; then its archive half written, and k-means
    ("evolve-maze-4-checkpoint-before", "phase1:*/phase1/maze:4:checkpoint:before", "phase 1"),
    ("archive-maze-during", "write:*/phase1/maze/archive.npz:during", "archive"),
    ("k-means-maze-sensors-5", "kmeans:*/phase1/maze:sensors:5", "k-means"),
    # phase 2: in a worker between a run's tables and its run file, and during and before run files; in the
    # caller, once it has received so many runs (the last: all but the run a kill left half written)
    ("runs-easy-im-0-tables-after", "write:*/runs/easy/im/run00.evtab:after", "phase 2"),
    ("runs-8-received", "runs:8", "phase 2"),
    ("runs-maze-im-1-before", "write:*/runs/maze/im/run01.npz:before", "phase 2"),
    ("runs-maze-evite_local-1-during", "write:*/runs/maze/evite_local/run01.npz:during", "phase 2"),
    ("runs-22-received", "runs:22", "phase 2"),
    # the report: during Table 1's write, before Fig. 3's, during a replay page's (its runs in the workers
    # meanwhile), and before the wall times that close the call
    ("report-table1-during", "write:*/killed/table1.csv:during", "report"),
    ("report-fig3-before", "write:*/killed/fig3.png:before", "report"),
    ("report-page-during", "write:*/killed/replay-maze.html:during", "report"),
    ("report-timing-before", "write:*/killed/timing.json:before", "report"),
]
#: the 5 points of make test: one in each stage
QUICK = ("evolve-easy-2-checkpoint-during", "archive-easy-rolled", "k-means-easy-sensors-3",
         "runs-maze-evite_local-1-during", "report-table1-during")


def _bars(err: str) -> list[tuple[str, int | None]]:
    """Every progress bar state on stderr, in order: (its name, its count when it has one)."""
    states = []
    for part in re.split(r"[\r\n]", err):
        part = part.strip()
        if _BAR.match(part):
            c = _COUNT.search(part)
            states.append((part.split(":", 1)[0], int(c[1]) if c else None))
    return states


def _session(sid: int) -> set[int]:
    """The processes of a session that still run (zombies have ended)."""
    found = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            found.add(int(stat.parent.name))
    return found


def _unmapped_blocks(before: set[str]) -> list[str]:
    """The /dev/shm blocks made since ``before`` that no process maps: left behind."""
    new = {n for n in os.listdir("/dev/shm") if n not in before}
    for maps in Path("/proc").glob("[0-9]*/maps"):
        try:
            text = maps.read_text()
        except OSError:
            continue
        new = {n for n in new if f"/dev/shm/{n}" not in text}
    return sorted(new)


def _state(pid: int) -> str | None:
    """A process's state letter (``T``: stopped), None once it is gone."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return None


def _strike(proc, reacher: int, sig) -> None:
    """The kill of a run frozen at its point: the process that reached it SIGKILLed where it stands when it is a
    worker, the caller sent ``sig``, then the rest of the group let go on (to end by their lifelines)."""
    deadline = time.monotonic() + 60
    while _state(proc.pid) != "T" and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)  # the group's stop reaches the caller a moment after the line
    assert _state(proc.pid) == "T", "the run wrote that it stops at its point, but it did not stop"
    if reacher != proc.pid:
        os.kill(reacher, signal.SIGKILL)
    proc.send_signal(sig)
    os.killpg(proc.pid, signal.SIGCONT)


def _run(options: Path, out: Path, kill=None) -> tuple[int, str, str | None, str | None, int]:
    """One ``evite reproduce --resume``, killed at ``kill`` (a test point, a signal) or left to finish. Returns its
    exit status, its stderr, the point it stopped at, the stage of its last progress bar then, and its session."""
    cmd = [sys.executable, "-m", "evite", "reproduce", "--config", str(options), "--out", str(out), "--resume",
           "--workers", "2"]
    env = {k: v for k, v in os.environ.items() if k != ENV}
    if kill:
        env[ENV] = kill[0]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True, env=env)
    err, point, stage = b"", None, None
    try:
        while True:
            ready, _, _ = select.select([proc.stderr], [], [], 0.05)
            chunk = os.read(proc.stderr.fileno(), 65536) if ready else None
            if chunk == b"":
                break
            err += chunk or b""
            text = err.decode(errors="replace")
            if kill and point is None and (m := _STOPPED.search(text)):
                point = m["point"]
                bars = _bars(text[:m.start()])
                stage = _stage(bars[-1][0]) if bars else None
                _strike(proc, int(m["pid"]), kill[1])
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    return proc.returncode, err.decode(errors="replace"), point, stage, proc.pid


def _results(folder: Path) -> dict:
    files = ["table1.csv", "stats.md", *sorted(str(p.relative_to(folder)) for p in (folder / "runs").rglob("*")
                                               if p.is_file())]
    return {f: (folder / f).read_bytes() for f in files}


def test_a_reproduction_killed_at_every_stage_and_resumed_ends_with_the_bytes_of_an_uninterrupted_one(tmp_path):
    n = int(os.environ.get("EVITE_SOAK_KILLS", "5"))
    kills = KILLS if n == len(KILLS) else [k for k in KILLS if k[0] in QUICK]
    assert len(kills) == n, f"EVITE_SOAK_KILLS is {len(KILLS)} (make soak) or {len(QUICK)} (make test), not {n}"
    options = tmp_path / "options.toml"
    options.write_text(to_toml(Config().with_values(SOAK)))
    t0 = time.monotonic()
    status, err, _, _, _ = _run(options, tmp_path / "whole")
    assert status == 0, err
    whole = time.monotonic() - t0

    out = tmp_path / "killed"
    shm = set(os.listdir("/dev/shm"))
    struck = []
    for k, (name, point, aim) in enumerate(kills):
        sig = signal.SIGKILL if k % 2 == 0 else signal.SIGTERM
        status, err, stopped, stage, session = _run(options, out, (point, sig))
        assert stopped is not None, f"{name}: the run ended (exit {status}) without reaching {point}:\n{err[-2000:]}"
        assert status == -sig, f"{name}: exit {status}, not killed by {sig.name}:\n{err[-2000:]}"
        assert stage == aim, f"{name}: stopped at {stopped} in {stage}, not in {aim}"
        struck.append(stage)
        # every process of the run ends with it (its workers, forkserver and resource tracker), the block with them
        deadline = time.monotonic() + 30
        while _session(session) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not _session(session), f"{name}: processes {sorted(_session(session))} of the killed run still run"
        assert _unmapped_blocks(shm) == [], f"{name}: shared-memory blocks left in /dev/shm"
    status, err, _, _, _ = _run(options, out)
    assert status == 0, err
    print(f"soak: {len(struck)} kills survived, {time.monotonic() - t0 - whole:.0f} s with the resumes "
          f"(an uninterrupted run: {whole:.0f} s); kills per stage: "
          + ", ".join(f"{s} {struck.count(s)}" for s in dict.fromkeys(STAGES.values())))
    assert set(struck) == set(STAGES.values())
    assert _results(out) == _results(tmp_path / "whole")
    assert sorted(str(p) for p in out.rglob(".*.tmp")) == []
    assert _unmapped_blocks(shm) == []
