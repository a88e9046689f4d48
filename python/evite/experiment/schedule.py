"""When and where each stage of a reproduction runs (docs/experiment.md, "Executors"): every phase 1 in turn, each
followed by its k-means, then phase 2's runs, then the report with the replay pages; and the wall time of each
stage, in timing.json.

There is one schedule, whether or not progress bars are shown: the bars only show it. Each stage runs in turn
under its own bars; the work of a stage goes to the executor's workers where it can (phase 1's rollouts, a
k-means' restarts side by side when the workers are processes of their own, phase 2's runs). The one overlap is
the replay pages' runs, which go to the workers while this process writes the report: they read only the run
files, show no bar of their own, and the report's bar says that they run meanwhile. The files are byte for byte
those of one process doing every stage in turn.
"""

from __future__ import annotations

import json
import queue
import resource
import threading
import time
from concurrent.futures import Future
from pathlib import Path

from evite.evolution.run import run_evolution, started_run
from evite.experiment.layout import result_path
from evite.experiment.one_run import run_one
from evite.experiment.phase1_outcomes import write_phase1
from evite.experiment.plan import tasks
from evite.experiment.replay import reproduction_pages
from evite.experiment.results import read_result, write_report
from evite.outputs import write_text
from evite.params import Config
from evite.phase2.discretise import discretisation_path, ensure_discretisation
from evite.progress import bar, stage
from evite.testpoints import reach

#: the stages whose wall time timing.json gives
STAGES = ("phase1", "kmeans", "phase2", "report", "replay_pages")


def run_stages(config: Config, out: Path, p1: dict, finished: set, *, executor, progress: bool, phase1_root: Path, references_root,
               replay_pages: bool, t0: float) -> dict:
    """Every stage of a reproduction whose folder is checked and locked (``reproduce.reproduce``), started at
    ``t0``, with the phase-1 runs the check planned (``p1``: ``layout.phase1_runs`` of ``phase1_root``) and the keys
    of those it found finished (``finished``); returns the report's paths, the wall time and the results under the
    config's measure."""
    # each stage's wall time in this call (a resumed call: only what it did), and phase 2's per method
    stages = dict.fromkeys(STAGES, 0.0)
    per_method = dict.fromkeys(config.experiment.methods, 0.0)
    _phase1_and_kmeans(p1, finished, executor, stages, progress)
    runs_made = _phase2(config, out, p1, executor, references_root, per_method, stages, progress)
    paths, results = _report_and_pages(config, out, executor, phase1_root, replay_pages, stages, progress)
    wall = time.perf_counter() - t0
    steps = sum(r.p1.size for r in results) * config.sim.steps
    write_text(out / "timing.json", json.dumps({
        "wall_seconds": wall, "phase2_robot_steps": steps, "phase2_runs": runs_made,
        "workers": getattr(executor, "workers", 1),
        "stage_seconds": stages, "phase2_worker_seconds": per_method, "peak_rss_mib": peak_rss_mib()}) + "\n")
    return {"paths": paths, "wall_seconds": wall, "results": results}


def _phase1_and_kmeans(p1: dict, finished: set, executor, stages: dict, progress: bool) -> None:
    """Every phase 1 not found finished run (or resumed) in turn, each phase 1 followed by its k-means."""
    for key, (d, c) in p1.items():
        t = time.perf_counter()
        if key not in finished:
            run_evolution(c, d, executor=executor, resume=started_run(c, d), progress=progress)
        stages["phase1"] += time.perf_counter() - t
        t = time.perf_counter()
        discretise_here(d, c, executor, progress)
        stages["kmeans"] += time.perf_counter() - t


def _phase2(config: Config, out: Path, p1: dict, executor, references_root, per_method: dict, stages: dict,
            progress: bool) -> int:
    """Phase 2's runs not made yet; returns how many were made."""
    disc = {key: discretisation_path(d, c) for key, (d, c) in p1.items()}
    all_tasks = tasks(config, out, p1, disc, references_root)
    files = [result_path(out, t["arena"], t["method"], t["run"]) for t in all_tasks]
    todo = [t for t, p in zip(all_tasks, files) if not p.exists()]
    for p in files:
        if p.exists():
            read_result(p, config)  # a run file found is this config's, whole, before any run is made
    t = time.perf_counter()
    received = len(all_tasks) - len(todo)
    with bar("runs", len(all_tasks), initial=received, unit="run", enabled=progress) as b:
        for method, seconds in executor.map_unordered(timed_run, todo):
            per_method[method] += seconds
            b.update(1)
            received += 1
            reach(f"runs:{received}")
    stages["phase2"] = time.perf_counter() - t
    return len(todo)


def _report_and_pages(config: Config, out: Path, executor, phase1_root: Path, replay_pages: bool, stages: dict,
                      progress: bool) -> tuple[dict, list]:
    """The report (and phase1.md), the replay pages' runs on the workers meanwhile: (paths, the results)."""
    # both read only the run files; the pages show no bar of their own, so the report's bar says both
    with _Background(executor) as background:
        pages = background.run(_timed_pages, config, out, executor, phase1_root) if replay_pages else None
        t = time.perf_counter()
        desc = "report: Table 1, stats, Fig. 2 and Fig. 3" + (" (the replay pages' runs meanwhile)" if pages else "")
        with stage(desc, enabled=progress):
            paths, results = write_report(config, out)
            paths["phase1.md"] = write_phase1(config, out, phase1_root, results)
        stages["report"] = time.perf_counter() - t
        if pages is not None:
            with stage("replay pages: run 0 of every method at the last epoch, checked", enabled=progress):
                written, stages["replay_pages"] = pages.result()
            paths.update(written)
    return paths, results


def discretise_here(folder: Path, config: Config, executor, progress: bool) -> None:
    """``ensure_discretisation`` in this process, its k-means restarts side by side on the executor's workers when
    these are processes of their own (threads would share the one-thread limit each restart sets for its process;
    otherwise here, in turn)."""
    ensure_discretisation(folder, config, progress=progress, executor=executor if executor.apart else None)


def timed_run(task: dict) -> tuple[str, float]:
    """``one_run.run_one``, and the seconds it took in its worker: (the task's method, seconds)."""
    t = time.perf_counter()
    run_one(task)
    return task["method"], time.perf_counter() - t


def _timed_pages(config: Config, out: Path, executor, phase1_root: Path) -> tuple[dict, float]:
    """``replay.reproduction_pages``, and its wall time."""
    t = time.perf_counter()
    return reproduction_pages(config, out, executor=executor, phase1_root=phase1_root), time.perf_counter() - t


class _Background:
    """Work this process hands to one thread of its own and goes on meanwhile, one piece at a time and in order:
    ``run`` returns a future of a call. With an executor whose tasks run in this process (``Executor.apart``
    false), it does the work at once.
    Leaving the ``with`` waits for what was handed out; on an error it cancels what has not begun and waits for
    nothing. The thread is a daemon: an interrupted call exits without waiting on work its closed executor will
    never finish."""

    def __init__(self, executor):
        self._apart = executor.apart

    def __enter__(self):
        self._jobs = queue.SimpleQueue()
        self._cancelled = False
        self._thread = threading.Thread(target=self._serve, name="evite-background", daemon=True)
        self._thread.start()
        return self

    def _serve(self):
        while (job := self._jobs.get()) is not None:
            future, fn, args = job
            if self._cancelled:
                future.cancel()
            if not future.set_running_or_notify_cancel():
                continue
            try:
                future.set_result(fn(*args))
            except BaseException as e:  # noqa: BLE001  (the caller gets it from the future)
                future.set_exception(e)

    def run(self, fn, *args):
        future = Future()
        if self._apart:
            self._jobs.put((future, fn, args))
        else:
            future.set_result(fn(*args))
        return future

    def __exit__(self, kind, *exc):
        # on an error or an interrupt, no wait: the executor, closed next by its owner, ends the workers' tasks
        # that the thread waits on
        self._cancelled = kind is not None
        self._jobs.put(None)
        if kind is None:
            self._thread.join()


def peak_rss_mib() -> float:
    """The largest peak resident memory of one process of this job so far, MiB: this process, its live children
    (the pool's workers: their VmHWM under /proc) and its children already ended (getrusage)."""
    kib = [resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss]
    pids = []
    for children in Path("/proc/self/task").glob("*/children"):
        try:
            pids += children.read_text().split()
        except OSError:
            continue
    for pid in pids:
        try:
            status = Path(f"/proc/{pid}/status").read_text()
        except OSError:
            continue  # ended meanwhile
        kib += [int(line.split()[1]) for line in status.splitlines() if line.startswith("VmHWM:")]
    return max(kib) / 1024.0
