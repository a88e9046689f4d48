"""The kill soak: a reproduction killed at many moments of every stage, resumed after each kill, ends with the
bytes of an uninterrupted one, and no process or shared-memory block outlives a kill.

``evite reproduce`` runs as a user runs it (a subprocess, a pool of two workers, its progress on stderr); the
progress bars say which stage it is in (``evolve``, ``archive: ...``, ``k-means ...``, ``runs``, ``report: ...``,
``replay pages: ...``), and each kill waits for its stage, and for a count within it, before it strikes. Kills
alternate SIGKILL and SIGTERM. ``make soak`` runs the 20 kills (EVITE_SOAK_KILLS=20); ``make test`` runs 5, one
in each stage of the issue's list (phase 1, the archive re-run, k-means, phase 2, the report).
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

pytestmark = pytest.mark.slow

#: a reproduction whose every stage lasts a second or more on two busy cores: two phase 1s (easy, and maze for
#: evite_local) of 12 generations, 20 k-means restarts over each archive, 22 runs of 200 epochs, the report and
#: the pages (whose runs go to the workers during the report)
SOAK = {"experiment.arenas": ("easy", "maze"), "experiment.runs": 2, "experiment.epochs": 200, "sim.steps": 400,
        "seed": 2, "phase1.generations": 12, "phase1.offspring": 16, "phase1.parents": 3, "phase1.eval_epochs": 8,
        "phase1.archive_epochs": 4, "clusters.restarts": 20, "phase2.lam": 40, "phase2.mu": 10,
        "experiment.phase1_runs": "shared"}

#: the stage each progress bar names, by the start of its name (the replay pages are the report's last part)
STAGES = {"evolve": "phase 1", "archive": "archive", "k-means": "k-means", "runs": "phase 2", "report": "report",
          "replay pages": "report"}
_BAR = re.compile(r"^(evolve|archive|k-means|runs|report|replay pages)\b")
_COUNT = re.compile(r"\|\s*(\d+)/(\d+) \[")


def _stage(bar: str) -> str:
    return next(stage for start, stage in STAGES.items() if bar.startswith(start))


#: (name, the bar that must show, the count it must have reached, seconds to wait then): the 20 moments, in order
KILLS = [
    ("evolve-easy-0", "evolve", 0, 0.05),
    ("evolve-easy-2", "evolve", 2, 0.1),
    ("evolve-easy-7", "evolve", 7, 0.1),
    ("archive-easy", "archive", None, 0.3),
    ("k-means-easy-sensors-3", "k-means sensors", 3, 0.05),
    ("k-means-easy-sensors-12", "k-means sensors", 12, 0.05),
    ("k-means-easy-motors", "k-means motors", None, 0.1),
    ("evolve-maze-3", "evolve", 3, 0.1),
    ("evolve-maze-9", "evolve", 9, 0.1),
    ("archive-maze", "archive", None, 0.2),
    ("k-means-maze-sensors-5", "k-means sensors", 5, 0.05),
    # the last runs are the references' (Braitenberg, random), which take a tenth of a second each
    ("runs-2", "runs", 2, 0.05),
    ("runs-5", "runs", 5, 0.05),
    ("runs-8", "runs", 8, 0.05),
    ("runs-11", "runs", 11, 0.05),
    ("runs-14", "runs", 14, 0.05),
    # the replay pages' runs go to the workers while the report is written: these kills strike both
    ("report-early", "report", None, 0.2),
    ("report-late", "report", None, 0.8),
    ("report-pages-early", "report", None, 0.5),
    ("report-pages-late", "report", None, 1.6),
]
#: the 5 moments of make test: one in each stage
QUICK = ("evolve-easy-2", "archive-easy", "k-means-easy-sensors-3", "runs-11", "report-early")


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


def _run(options: Path, out: Path, kill=None) -> tuple[int, str, str | None, int]:
    """One ``evite reproduce --resume``, killed at ``kill`` (bar, count, delay, signal) or left to finish. Returns
    its exit status, its stderr, the stage of its last progress bar (where a kill struck) and its session."""
    cmd = [sys.executable, "-m", "evite", "reproduce", "--config", str(options), "--out", str(out), "--resume",
           "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    err, strike = b"", None
    try:
        while True:
            ready, _, _ = select.select([proc.stderr], [], [], 0.02)
            chunk = os.read(proc.stderr.fileno(), 65536) if ready else None
            if chunk == b"":
                break
            err += chunk or b""
            if kill and strike is None:
                bar, count, delay, _ = kill
                last = _bars(err.decode(errors="replace"))[-1:]
                if last and last[0][0].startswith(bar) and (count is None or (last[0][1] or 0) >= count):
                    strike = time.monotonic() + delay
            if strike is not None and time.monotonic() >= strike and proc.poll() is None:
                proc.send_signal(kill[3])
                strike = float("inf")
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    text = err.decode(errors="replace")
    bars = _bars(text)
    return proc.returncode, text, _stage(bars[-1][0]) if bars else None, proc.pid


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
    status, err, _, _ = _run(options, tmp_path / "whole")
    assert status == 0, err
    whole = time.monotonic() - t0

    out = tmp_path / "killed"
    shm = set(os.listdir("/dev/shm"))
    struck = []
    for k, (name, bar, count, delay) in enumerate(kills):
        sig = signal.SIGKILL if k % 2 == 0 else signal.SIGTERM
        status, err, stage, session = _run(options, out, (bar, count, delay, sig))
        assert status == -sig, f"{name}: exit {status}, not killed by {sig.name}:\n{err[-2000:]}"
        assert stage == _stage(bar), f"{name}: the kill struck in {stage}, not in {_stage(bar)}"
        struck.append(stage)
        # every process of the run ends with it (its workers, forkserver and resource tracker), the block with them
        deadline = time.monotonic() + 30
        while _session(session) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not _session(session), f"{name}: processes {sorted(_session(session))} of the killed run still run"
        assert _unmapped_blocks(shm) == [], f"{name}: shared-memory blocks left in /dev/shm"
    status, err, _, _ = _run(options, out)
    assert status == 0, err
    print(f"soak: {len(struck)} kills survived, {time.monotonic() - t0 - whole:.0f} s with the resumes "
          f"(an uninterrupted run: {whole:.0f} s); kills per stage: "
          + ", ".join(f"{s} {struck.count(s)}" for s in dict.fromkeys(STAGES.values())))
    assert set(struck) == set(STAGES.values())
    assert _results(out) == _results(tmp_path / "whole")
    assert sorted(str(p) for p in out.rglob(".*.tmp")) == []
    assert _unmapped_blocks(shm) == []
