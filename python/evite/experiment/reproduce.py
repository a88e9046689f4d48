"""The paper's experiment (its §4; docs/experiment.md): phase 1, then every (arena, method, run), then its tables and figures.

Each finished piece is written atomically where a rerun with ``resume`` finds
it: phase-1 runs resume from their checkpoints, discretisations and run
results are reused, so a killed reproduction ends with the results of an
uninterrupted one.
"""

from __future__ import annotations

import functools
import hashlib
import json
import resource
import time
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.evolution.run import finished_run, run_evolution, started_run
from evite.experiment import report
from evite.experiment.layout import (CONFIG_REMEDY, RESULT_FORMAT, RUN_KEYS, RUN_OPTIONAL, arena_name, config_sha256,
                                     is_reference, methods_in, phase1_on_target, phase1_runs, read_run_file,
                                     result_path, run_seed)
from evite.phase2.discretise import discretisation_path, ensure_discretisation, load_discretisation
from evite.experiment.over_time import epoch_rows, epochs_csv, epochs_markdown
from evite.experiment.phase1_outcomes import write_phase1
from evite.phase2.explore import method_controller, run_controller, world_options, write_table_file
from evite.outputs import LOCK_NAME, atomic_path, clean_stale_temporaries, folder_lock, write_text
from evite.params import Config, check_listed, read_folder_config, to_toml
from evite.progress import bar, stage
from evite.readback import Array, read_npz
from evite.testpoints import reach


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


def check_config(config: Config) -> None:
    """Refuses a tree whose arenas are not found, not valid or not closed, before any work (naming the file)."""
    for a in (*config.experiment.arenas, config.phase1.arena):
        arenas.load_closed(a)


def write_config(config: Config, path: Path) -> None:
    write_text(path, to_toml(config, title="reproduction"))


# ---------------------------------------------------------------- phase 1 and the discretisation


def finished_phase1(config: Config, d: Path) -> bool:
    """Whether directory d holds a finished phase 1 of a config, its every output checked
    (``evolution.run.finished_run``).

    Raises:
        ValueError: d holds a finished phase 1 of another config, or a damaged output (evite.readback.BadFile).
    """
    return finished_run(config, d)


def ensure_phase1(config: Config, d: Path, *, executor, progress: bool) -> Path:
    """Runs (or resumes, or reuses) the phase 1 of a config in directory d; returns d (ValueError: d holds a
    finished phase 1 of another config)."""
    if finished_phase1(config, d):
        return d
    run_evolution(config, d, executor=executor, resume=started_run(config, d), progress=progress)
    return d


# ---------------------------------------------------------------- one run


#: the format of a shared reference run (references/ARENA/METHOD/runNN-KEY.npz)
REFERENCE_FORMAT = "evite-reference-1"


@functools.cache
def _simulator_build() -> str:
    """The SHA-256 of the compiled module that simulates (evite._core): a rebuilt simulator shares no run."""
    from evite import _core

    return hashlib.sha256(Path(_core.__file__).read_bytes()).hexdigest()


def reference_key(config: Config, entry: str, method: str, run: int) -> str:
    """What a reference run is a function of, hashed: the arena file's bytes, the method, its world seed, the
    epochs, steps and snapshot epoch, every world option, and the simulator's build."""
    what = {"format": REFERENCE_FORMAT, "build": _simulator_build(),
            "arena": hashlib.sha256(arenas.arena_path(entry).read_bytes()).hexdigest(),
            "method": method, "seed": run_seed(config, arena_name(entry), method, run),
            "epochs": config.experiment.epochs, "steps": config.sim.steps, "snapshot": config.experiment.snapshot(),
            "world": world_options(config.sim)}
    return hashlib.sha256(json.dumps(what, sort_keys=True, default=str).encode()).hexdigest()


def reference_path(root: Path, config: Config, entry: str, method: str, run: int) -> Path:
    """Where a reference run is shared under ``root``."""
    key = reference_key(config, entry, method, run)
    return Path(root) / arena_name(entry) / method / f"run{run:02d}-{key[:16]}.npz"


#: what a run gives that its run file keeps (besides the counts of COUNT_ARRAYS and the motion of MOTION_ARRAYS),
#: each as the run file holds it (the visit maps under the run file's names)
_RUN_ARRAYS = {"collisions": RUN_KEYS["collisions"], "modes": RUN_KEYS["modes"],
               "cumulative_snapshot": RUN_KEYS["visits_early"], "cumulative": RUN_KEYS["visits_all"]}


def _simulate(task: dict, config: Config, arena, method: str, seed: int, p1: Path, disc) -> dict:
    """The run of a task: made here, or for a reference with ``task["references"]``, read from the shared folder
    where an earlier run of the same reference left it (and left there for the next)."""
    shared = task.get("references") if is_reference(method) else None
    path = reference_path(Path(shared), config, task["arena"], method, task["run"]) if shared else None
    keys = {**{k: Array("int", ("E",)) for k in COUNT_ARRAYS}, **{k: RUN_KEYS[k] for k in MOTION_ARRAYS}, **_RUN_ARRAYS}
    if path is not None and path.exists():
        z = read_npz(path, keys, kind="a shared reference run", fmt=REFERENCE_FORMAT,
                     todo="delete it: the next reproduction that needs it runs it again",
                     sizes={"E": config.experiment.epochs})
        return {k: z[k] for k in keys}
    controller = method_controller(config, method, arena=arena, phase1=p1, run=task["run"], run_seed=seed, disc=disc)
    r = run_controller(arena, controller, epochs=config.experiment.epochs, steps=config.sim.steps, seed=seed,
                       snapshot_epoch=config.experiment.snapshot(), world=world_options(config.sim), method=method)
    r["controller"] = controller
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as f:
                np.savez(f, format=np.array(REFERENCE_FORMAT), **{k: r[k] for k in keys})
    return r


def run_one(task: dict) -> str:
    """One (arena, method, run), written atomically to its result file (and its learned tables)."""
    out = Path(task["out"])
    config = Config().with_values(task["config"])
    entry, method, run = task["arena"], task["method"], task["run"]
    arena = arenas.load(entry)
    seed = run_seed(config, arena_name(entry), method, run)
    p1 = Path(task["phase1"])
    disc = load_discretisation(Path(task["discretisation"]))
    r = _simulate(task, config, arena, method, seed, p1, disc)
    controller = r.get("controller")
    path = result_path(out, entry, method, run)
    if isinstance(controller, _core.Controller) and run == 0:
        # the learned tables of each (arena, method)'s first run, loadable by evite-controller
        # (every run's would take several MB each at the paper's sensor epsilon)
        write_table_file(controller, path.with_suffix(".evtab"))
    counts = {k: r[k] for k in COUNT_ARRAYS}
    # what the robot did, for the mechanism table (evite.experiment.mechanism): how it moved, and for the EvITE
    # controller which (state, action) it chose, with the centres that name them
    motion = {k: r[k] for k in MOTION_ARRAYS}
    if "decisions" in r and r["decisions"].shape != (disc.n_s, disc.n_a):
        raise ValueError(f"method '{method}': its controller's decision_space() is {r['decisions'].shape}, not the "
                         f"discretisation's ({disc.n_s}, {disc.n_a}): the states and actions it names must be the "
                         f"run's sensor and action clusters (docs/plugins.md)")
    if "decisions" in r:
        motion.update(decisions=r["decisions"], sensor_centres=disc.sensor_centres, motor_centres=disc.motor_centres,
                      sensor_space=np.array(disc.sensor_space), ir_table=np.array(disc.ir_table))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, format=np.array(RESULT_FORMAT), arena=np.array(arena_name(entry)), method=np.array(method),
                     run=np.array(run), seed=np.array(seed, dtype=np.uint64),
                     config_sha256=np.array(config_sha256(config)), **counts,
                     collisions=r["collisions"], modes=r["modes"], visits_early=r["cumulative_snapshot"],
                     visits_all=r["cumulative"], n_s=np.array(disc.n_s), n_a=np.array(disc.n_a), **motion)
    return str(path)


def discretisation_task(task: dict) -> tuple[str, float]:
    """:func:`ensure_discretisation` of a phase-1 folder under a config (a task: ``phase1``, ``config`` as a
    dict, ``progress``: the restarts' bars); returns (its file, the seconds it took where it ran)."""
    return discretise_here(Path(task["phase1"]), Config().with_values(task["config"]), None,
                           task.get("progress", False))


def discretise_here(folder: Path, config: Config, executor, progress: bool) -> tuple[str, float]:
    """:func:`ensure_discretisation` in this process, its k-means restarts side by side on the executor's workers
    when these are processes of their own (threads would share the one-thread limit each restart sets for its
    process; None: here, in turn); returns (its file, the seconds it took)."""
    t = time.perf_counter()
    apart = executor is not None and executor.apart
    path, _ = ensure_discretisation(folder, config, progress=progress, executor=executor if apart else None)
    return str(path), time.perf_counter() - t


class _Background:
    """Work this process hands to one thread of its own and goes on meanwhile, one piece at a time and in order:
    ``run`` returns a future of a call, ``task`` of a task the executor's workers do. With ``apart`` false (an
    executor whose tasks run in this process, or work that must show its progress bars), both do the work at once.
    Leaving the ``with`` waits for what was handed out; on an error it cancels what has not begun and waits for
    nothing. The thread is a daemon: an interrupted call exits without waiting on work its closed executor will
    never finish."""

    def __init__(self, executor, *, apart: bool | None = None):
        self._executor = executor
        self._apart = executor.apart if apart is None else apart

    def __enter__(self):
        import queue
        import threading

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
        from concurrent.futures import Future

        future = Future()
        if self._apart:
            self._jobs.put((future, fn, args))
        else:
            future.set_result(fn(*args))
        return future

    def task(self, fn, item):
        return self.run(lambda: next(iter(self._executor.map_unordered(fn, [item]))))

    def __exit__(self, kind, *exc):
        # on an error or an interrupt, no wait: the executor, closed next by its owner, ends the workers' tasks
        # that the thread waits on
        self._cancelled = kind is not None
        self._jobs.put(None)
        if kind is None:
            self._thread.join()


def _timed_pages(config: Config, out: Path, executor, phase1_root: Path) -> tuple[dict, float]:
    """:func:`evite.experiment.replay.reproduction_pages`, and its wall time."""
    from evite.experiment.replay import reproduction_pages

    t = time.perf_counter()
    return reproduction_pages(config, out, executor=executor, phase1_root=phase1_root), time.perf_counter() - t


def timed_run(task: dict) -> tuple[str, float]:
    """:func:`run_one`, and the seconds it took in its worker: (the task's method, seconds)."""
    t = time.perf_counter()
    run_one(task)
    return task["method"], time.perf_counter() - t


#: the coverage measures (experiment.measure): the arrays of a result file that hold each one's p1 and p2
#: (docs/model.md, "Coverage")
MEASURES = {"footprint": ("p1", "p2"), "centre": ("p1_centre", "p2_centre"), "run": ("p1_run", "p2_run"),
            "run_epochs": ("p1_run", "p2_run_epochs"), "run_centre": ("p1_run_centre", "p2_run_centre")}
#: every per-epoch coverage count a result file holds
COUNT_ARRAYS = tuple(dict.fromkeys(k for pair in MEASURES.values() for k in pair))
#: the per-epoch movement figures a result file holds
MOTION_ARRAYS = ("path_m", "net_m", "free_steps")


def read_result(path: Path, config: Config | None = None):
    """Every array of a run file, each checked, and with ``config`` that the config made it
    (``layout.read_run_file``); a measure's counts may be missing (a file written before the measure)."""
    counts = {k: Array("int", ("E",)) for k in COUNT_ARRAYS}
    return read_run_file(path, {**counts, **RUN_KEYS}, config=config,
                         optional=(*(k for k in COUNT_ARRAYS if k != "p1_run"), *RUN_OPTIONAL))


def load_result(path: Path, measure: str, *, config: Config | None = None) -> report.RunResult:
    """A run's result, its p1 and p2 by the given coverage measure (experiment.measure); with ``config``, checked
    to be a run of that config (evite.readback.BadFile otherwise)."""
    return _result_under(read_result(path, config), path, measure)


def _result_under(z, path: Path, measure: str) -> report.RunResult:
    """A run file's arrays (read_result) as its result under a measure."""
    from evite.experiment.mechanism import Motion

    k1, k2 = MEASURES[measure]
    if k1 not in z.files or k2 not in z.files:
        raise ValueError(f"{path}: written before the {measure} measure was recorded: rerun it")
    return report.RunResult(arena=str(z["arena"]), method=str(z["method"]), run=int(z["run"]), p1=z[k1], p2=z[k2],
                            collisions=z["collisions"], visits_early=z["visits_early"], visits_all=z["visits_all"],
                            n_s=int(z["n_s"]), n_a=int(z["n_a"]), modes=z["modes"], measure=measure,
                            p1_run=z["p1_run"], motion=Motion.from_result_file(z))


# ---------------------------------------------------------------- the whole reproduction


def tasks(config: Config, out: Path, p1: dict, disc: dict, references=None) -> list[dict]:
    """One task per (arena, method, run), with the phase-1 folder and discretisation file it reads:
    ``p1`` is :func:`phase1_runs`'s map, ``disc`` the discretisation file of each of its keys; ``references``,
    the folder the reference runs are shared in (or None)."""
    items = []
    shared = config.experiment.phase1_runs == "shared"
    tree = config.to_dict()
    for a in config.experiment.arenas:
        for m in methods_in(config, a):
            for r in range(config.experiment.runs):
                source = arena_name(a) if phase1_on_target(m) else arena_name(config.phase1.arena)
                key = (source, None if shared else r)
                items.append({"out": str(out), "phase1": str(p1[key][0]), "config": tree, "arena": a,
                              "method": m, "run": r, "discretisation": str(disc[key]),
                              "references": str(references) if references is not None else None})
    return items


def reproduce(config: Config, out, *, executor, resume: bool = False, progress: bool = True,
              phase1_root=None, references_root=None, replay_pages: bool = False) -> dict:
    """Runs the whole reproduction into ``out``; returns the written report's paths and the wall time.

    ``phase1_root`` (default ``out``) is where the phase-1 runs live: a sweep of
    phase-2 parameters shares them. ``references_root`` (default: none) is where
    the reference runs (:func:`is_reference`) are shared: a screen or a sweep runs
    each once for all its readings (:func:`reference_key`). With ``replay_pages``, the report is followed by
    ``replay-ARENA.html`` per arena: the first run of every method at the last
    epoch, each replay checked against its run file (docs/replay.md).

    Raises:
        ValueError: ``out`` holds another reproduction's config (or any, without ``resume``).
    """
    t0 = time.perf_counter()
    out = Path(out)
    check_config(config)
    cfg_path = out / "config.toml"
    if cfg_path.exists():
        if not resume:
            raise ValueError(f"{out} already holds a reproduction: add --resume to continue it, or choose another --out")
        old = read_folder_config(cfg_path, todo=CONFIG_REMEDY)
        if old != config:
            check_listed(cfg_path, old.diff(config), todo=CONFIG_REMEDY)
            raise ValueError(f"{cfg_path}: the reproduction there has another config (fields {', '.join(old.diff(config))}); "
                             f"resume it with the same options, or with --config {cfg_path}")
    elif resume and out.exists() and any(p.name != LOCK_NAME for p in out.iterdir()):
        # a reproduction's folders without their config.toml resume: every file in them is checked against the config
        if not ((out / "runs").is_dir() or (out / "phase1").is_dir()):
            raise ValueError(f"{out}: --resume but no config.toml there, nor a reproduction's runs/ or phase1/")
    for d, c in phase1_runs(config, Path(phase1_root) if phase1_root is not None else out).values():
        finished_phase1(c, d)  # a phase 1 of another config is refused before anything is written
    # one writer per output folder; a resumed run first drops a killed writer's temporaries
    with folder_lock(out, "evite reproduce"):
        if resume:
            clean_stale_temporaries(out)
        return _reproduce_locked(config, out, executor=executor, progress=progress, phase1_root=phase1_root, t0=t0,
                                 references_root=references_root, replay_pages=replay_pages)


def _reproduce_locked(config: Config, out: Path, *, executor, progress: bool, phase1_root, t0: float,
                      references_root, replay_pages: bool) -> dict:
    write_config(config, out / "config.toml")

    # every phase 1 the methods read, and its discretisation, each made (or found) once
    p1_root = Path(phase1_root) if phase1_root is not None else out
    p1 = phase1_runs(config, p1_root)
    # each stage's wall time in this call (a resumed call: only what it did), and phase 2's per method
    stages = dict.fromkeys(("phase1", "kmeans", "phase2", "report", "replay_pages"), 0.0)
    # each phase 1's k-means runs in a worker while the next phase 1 runs (its rollouts take the other workers)
    # (with progress bars, these stages run in turn instead, each under its own bar: two stages at once would
    # share the one stderr, and a bar would no longer say which stage the call is in)
    overlap = executor.apart and not progress
    made = {}
    per_method = dict.fromkeys(config.experiment.methods, 0.0)
    with _Background(executor, apart=overlap) as background:
        for key, (d, c) in p1.items():
            t = time.perf_counter()
            folder = ensure_phase1(c, d, executor=executor, progress=progress)
            stages["phase1"] += time.perf_counter() - t
            if overlap:
                made[key] = background.task(discretisation_task, {"phase1": str(folder), "config": c.to_dict(),
                                                                  "progress": progress})
            else:
                # in turn, here: its restarts go to the workers side by side
                made[key] = background.run(discretise_here, folder, c, executor, progress)
        # the k-means done by now (read once: one that ends meanwhile counts as running); one that failed stops
        # the call before phase 2
        done = {key for key, future in made.items() if future.done()}
        for key in done:
            made[key].result()
        disc = {key: discretisation_path(d, c) for key, (d, c) in p1.items()}
        all_tasks = tasks(config, out, p1, disc, references_root)
        todo = [t for t in all_tasks if not result_path(out, t["arena"], t["method"], t["run"]).exists()]
        for p in result_paths(config, out):
            if p.exists():
                read_result(p, config)  # a run file found is this config's, whole, before any run is made
        # phase 2 begins with the runs whose discretisation is written; the runs of a phase 1 whose k-means still
        # runs go to the workers from the background thread once it ends (behind the others in the queue)
        waiting = {str(disc[key]) for key in made if key not in done}
        now = [t for t in todo if t["discretisation"] not in waiting]
        later = [t for t in todo if t["discretisation"] in waiting]

        def after_kmeans():
            for future in made.values():
                future.result()
            return list(executor.map_unordered(timed_run, later))

        rest = background.run(after_kmeans) if later else None

        def results():
            yield from executor.map_unordered(timed_run, now)
            if rest is not None:
                yield from rest.result()

        t = time.perf_counter()
        received = len(all_tasks) - len(todo)
        with bar("runs", len(all_tasks), initial=received, unit="run", enabled=progress) as b:
            for method, seconds in results():
                per_method[method] += seconds
                b.update(1)
                received += 1
                reach(f"runs:{received}")
        stages["phase2"] = time.perf_counter() - t
        runs_made = len(todo)
        for future in made.values():
            stages["kmeans"] += future.result()[1]

    # the replay pages' runs go to the workers while this process writes the report: both read only the run
    # files; the pages show no bar of their own, so the report's bar says both, with progress bars too
    with _Background(executor, apart=executor.apart) as background:
        pages = background.run(_timed_pages, config, out, executor, p1_root) if replay_pages else None
        t = time.perf_counter()
        desc = "report: Table 1, stats, Fig. 2 and Fig. 3" + (" (the replay pages' runs meanwhile)" if pages else "")
        with stage(desc, enabled=progress):
            paths, results = write_report(config, out)
            paths["phase1.md"] = write_phase1(config, out, p1_root, results)
        stages["report"] = time.perf_counter() - t
        if pages is not None:
            with stage("replay pages: run 0 of every method at the last epoch, checked", enabled=progress):
                written, stages["replay_pages"] = pages.result()
            paths.update(written)
    wall = time.perf_counter() - t0
    steps = sum(r.p1.size for r in results) * config.sim.steps
    write_text(out / "timing.json", json.dumps({
        "wall_seconds": wall, "phase2_robot_steps": steps, "phase2_runs": runs_made,
        "workers": getattr(executor, "workers", 1),
        "stage_seconds": stages, "phase2_worker_seconds": per_method, "peak_rss_mib": peak_rss_mib()}) + "\n")
    return {"paths": paths, "wall_seconds": wall, "results": results}


# ---------------------------------------------------------------- the report, under any measure


def result_paths(config: Config, out: Path) -> list[Path]:
    """The result file of every (arena, method, run) of a reproduction, in the report's order."""
    return [result_path(out, a, m, r) for a in config.experiment.arenas for m in methods_in(config, a)
            for r in range(config.experiment.runs)]


def load_measures(config: Config, out: Path) -> dict[str, list[report.RunResult]]:
    """Every run file of a reproduction under every coverage measure: {measure: its results, in the report's order}.

    Raises:
        FileNotFoundError: a run file is missing (the reproduction is not finished).
    """
    files = result_paths(config, out)
    missing = [p for p in files if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"{out}: {len(missing)} of {len(files)} run files are missing (first: {missing[0]}); "
                                f"finish the reproduction with evite reproduce --config {out / 'config.toml'} "
                                f"--out {out} --resume")
    read = [(read_result(p, config), p) for p in files]  # each file read and checked once
    return {m: [_result_under(z, p, m) for z, p in read] for m in report.MEASURE_ORDER}


def write_report(config: Config, out: Path, *, measure: str | None = None, dest: Path | None = None,
                 by_measure: dict | None = None):
    """Table 1, stats.md (with the mechanism table), Fig. 2 and Fig. 3 of a reproduction's run files, under a
    coverage measure (default: the config's), into ``dest`` (default: ``out``); and measures.md beside them:
    p1 and p2 under every measure. ``by_measure`` is :func:`load_measures` of ``out`` when the caller has read it.
    Returns (paths, the results under the measure).

    Raises:
        FileNotFoundError: a run file is missing (the reproduction is not finished).
    """
    out = Path(out)
    dest = Path(dest) if dest is not None else out
    measure = measure or config.experiment.measure
    by_measure = by_measure or load_measures(config, out)
    results = by_measure[measure]
    paths = report.write_all(results, dest, early_epoch=config.experiment.snapshot(), steps=config.sim.steps,
                             arenas={arena_name(a): arenas.load(a) for a in config.experiment.arenas})
    paths["measures.md"] = write_text(dest / "measures.md", report.measures_markdown(by_measure))
    return paths, results


def report_folder(folder, *, measure: str | None = None, out=None) -> list[Path]:
    """What ``evite report`` does: the report of a finished reproduction folder under one measure (``None``: the
    config's) or ``"all"``, with its phase1.md when the folder holds its phase-1 runs; returns the folders written. The config's measure rewrites the folder's own report,
    another goes to ``FOLDER/measure-NAME/`` unless ``out`` is given.

    Raises:
        FileNotFoundError: no config.toml, or run files missing.
        ValueError: ``out`` with ``"all"``.
    """
    folder = Path(folder)
    config = read_folder_config(folder / "config.toml", todo=CONFIG_REMEDY)
    if measure == "all":
        if out is not None:
            raise ValueError("--out takes one measure: with --measure all each goes to DIR/measure-NAME/")
        wanted = list(report.MEASURE_ORDER)
    else:
        wanted = [measure or config.experiment.measure]
    written = []
    with folder_lock(folder, "evite report"):
        by_measure = load_measures(config, folder)  # read once, whatever the measures written
        for m in wanted:
            dest = Path(out) if out is not None else (folder if m == config.experiment.measure
                                                       else folder / f"measure-{m}")
            _, results = write_report(config, folder, measure=m, dest=dest, by_measure=by_measure)
            if _holds_its_phase1(config, folder):
                write_phase1(config, dest, folder, results)
            written.append(dest)
    return written


def _holds_its_phase1(config: Config, folder: Path) -> bool:
    """Whether every phase-1 run a reproduction reads is finished inside its folder (not so for a sweep's value,
    whose phase 1 the sweep shares)."""
    return all((d / "best.npz").is_file() for d, _ in phase1_runs(config, folder).values())


def sweep(name: str, values: list, configs: list[Config], out, *, executor, progress: bool = True) -> str:
    """A reproduction per value of the field `name` (configs[k] is the tree with values[k]) into ``out/LABEL=VALUE``,
    each resuming what a previous sweep into ``out`` left and sharing the phase-1 runs and the reference runs of
    ``out`` (out/phase1, out/references); writes sweep.csv and sweep.md, and sweep-epochs.csv and .md (p1 since the
    run began after given epochs, EvITE against IM: evite.experiment.over_time); returns sweep.md."""
    out = Path(out)
    label = name.rsplit(".", 1)[-1]
    rows, over_time = [], []
    for v, config in zip(values, configs):
        r = reproduce(config, out / f"{label}={v}", executor=executor, resume=True, progress=progress, phase1_root=out,
                      references_root=out / "references")
        rows += report.sweep_rows(name, v, r["results"])
        over_time += epoch_rows(name, v, r["results"])
    write_text(out / "sweep.csv", report.sweep_csv(name, rows))
    write_text(out / "sweep-epochs.csv", epochs_csv(name, over_time))
    write_text(out / "sweep-epochs.md", epochs_markdown(name, over_time))
    md = report.sweep_markdown(name, rows)
    write_text(out / "sweep.md", md)
    return md
