"""The paper's experiment (SPEC §6): phase 1, then every (arena, method, run), then its tables and figures.

Each finished piece is written atomically where a rerun with ``resume`` finds
it: phase-1 runs resume from their checkpoints, discretisations and run
results are reused, so a killed reproduction ends with the results of an
uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import json
import time
import tomllib
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.evolution.archive import load_archive
from evite.evolution.config import EvolutionConfig
from evite.evolution.run import run_evolution
from evite.experiment import report
from evite.experiment.discretise import Discretisation, discretise, load_discretisation, save_discretisation
from evite.experiment.explore import PhaseTwoParams, method_controller, run_controller, write_table_file
from evite.io import LOCK_NAME, atomic_path, clean_stale_temporaries, folder_lock, write_text

#: methods a reproduction runs; evite_local is the control whose phase 1 ran on the target arena
ALL_METHODS = ("curiosity", "im", "evite", "evite_local")
RESULT_FORMAT = "evite-run-1"


@dataclasses.dataclass(frozen=True)
class ReproduceConfig:
    """Everything that decides a reproduction's results.

    Attributes:
        preset: the preset it started from (``quick``, ``full``) or ``custom``.
        arenas: target arenas, names or ``.arena`` paths.
        runs: independent runs per (arena, method).
        epochs: epochs per run; the robot restarts at the start pose each epoch.
        steps: control steps per epoch.
        snapshot_epoch: the early heat map of Fig. 3 is taken after this many epochs.
        seed: every seed derives from it.
        control: also run phase 1 on each target arena and EvITE from it (method ``evite_local``).
        phase1_arena: where phase 1 runs for every method but the control.
        generations, lam, mu, archive_epochs, eps_sensor, eps_motor: phase 1 (SPEC §4).
        restarts: k-means restarts P of the discretisation.
        lam_table, mu_table, alpha, curious_probability: phase 2 (SPEC §5).
    """

    preset: str = "custom"
    arenas: tuple = ("easy", "graph", "maze")
    runs: int = 15
    epochs: int = 2000
    steps: int = 2000
    snapshot_epoch: int = 500
    seed: int = 0
    control: bool = True
    phase1_arena: str = "easy"
    generations: int = 200
    lam: int = 20
    mu: int = 5
    archive_epochs: int = 10
    eps_sensor: float = 450.0
    eps_motor: float = EvolutionConfig.eps_motor
    restarts: int = 10
    lam_table: int = 500
    mu_table: int = 60
    alpha: float = 0.5
    curious_probability: float = 0.95

    def __post_init__(self):
        for name in ("runs", "epochs", "steps", "generations", "restarts"):
            v = getattr(self, name)
            if not isinstance(v, int) or v < 1:
                raise ValueError(f"config field '{name}' must be an integer >= 1, got {v!r}")
        if not (1 <= self.snapshot_epoch <= self.epochs):
            raise ValueError(f"config field 'snapshot_epoch' must be in [1, epochs={self.epochs}], got {self.snapshot_epoch}")
        if not self.arenas:
            raise ValueError("config field 'arenas' is empty")
        for a in (*self.arenas, self.phase1_arena):
            arenas.arena_path(a)  # FileNotFoundError naming it
        self.phase2_params()  # checks lam_table, mu_table, alpha, curious_probability
        self.phase1_config(self.phase1_arena)

    def phase2_params(self) -> PhaseTwoParams:
        return PhaseTwoParams(lam=self.lam_table, mu=self.mu_table, alpha=self.alpha, curious_probability=self.curious_probability)

    def phase1_config(self, arena: str) -> EvolutionConfig:
        return EvolutionConfig(arena=arena, generations=self.generations, seed=self.seed, mu=self.mu, lam=self.lam,
                               steps=self.steps, eps_sensor=self.eps_sensor, eps_motor=self.eps_motor,
                               archive_epochs=self.archive_epochs)

    def methods(self) -> tuple:
        return ALL_METHODS if self.control else ALL_METHODS[:3]

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["arenas"] = list(self.arenas)
        return d

    def replace(self, **kw) -> "ReproduceConfig":
        return dataclasses.replace(self, **kw)


PRESETS = {
    # the paper's scale: 15 runs x 2,000 epochs x 2,000 steps, 200 generations
    "full": ReproduceConfig(preset="full"),
    # the same shape, small: what `make run` runs
    "quick": ReproduceConfig(preset="quick", runs=5, epochs=60, snapshot_epoch=15, generations=30, archive_epochs=4,
                             restarts=3),
}


def preset(name: str, **overrides) -> ReproduceConfig:
    if name not in PRESETS:
        raise ValueError(f"unknown preset '{name}': choose {', '.join(PRESETS)}")
    return PRESETS[name].replace(**overrides) if overrides else PRESETS[name]


def _toml(d: dict) -> str:
    lines = ["# evite reproduction (SPEC §6)", "[reproduce]"]
    for k, v in d.items():
        if isinstance(v, bool):
            lines.append(f"{k} = {'true' if v else 'false'}")
        elif isinstance(v, (int, float)):
            lines.append(f"{k} = {v!r}")
        elif isinstance(v, str):
            lines.append(f"{k} = {json.dumps(v)}")
        else:
            lines.append(f"{k} = [{', '.join(json.dumps(x) for x in v)}]")
    return "\n".join(lines) + "\n"


def read_config(path: Path) -> ReproduceConfig:
    """A reproduction's config.toml (ValueError naming the file on unknown keys or bad values)."""
    with open(path, "rb") as f:
        d = tomllib.load(f).get("reproduce")
    if not isinstance(d, dict):
        raise ValueError(f"{path}: no [reproduce] table")
    known = {f.name for f in dataclasses.fields(ReproduceConfig)}
    if set(d) - known:
        raise ValueError(f"{path}: unknown key(s) {', '.join(sorted(set(d) - known))}")
    d["arenas"] = tuple(d.get("arenas", ()))
    try:
        return ReproduceConfig(**d)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{path}: {e}") from None


def run_seed(config: ReproduceConfig, arena: str, method: str, run: int) -> int:
    """The world seed of one run: from the config's seed, the arena, the method and the run index."""
    key = [config.seed, *(ord(c) for c in arena), 0, *(ord(c) for c in method), 0, run]
    return int(np.random.SeedSequence(key).generate_state(1, dtype=np.uint64)[0] >> 1)


def _arena_name(a: str) -> str:
    return Path(a).stem if a.endswith(".arena") else a


# ---------------------------------------------------------------- phase 1 and the discretisation


def phase1_dir(out: Path, arena: str) -> Path:
    return Path(out) / "phase1" / _arena_name(arena)


def ensure_phase1(config: ReproduceConfig, out: Path, arena: str, *, executor, progress: bool) -> Path:
    """Runs (or resumes, or reuses) phase 1 on an arena; returns its run directory."""
    d = phase1_dir(out, arena)
    if (d / "archive.npz").is_file() and (d / "best.npz").is_file():
        return d
    resume = (d / "checkpoint.npz").is_file()
    run_evolution(config.phase1_config(arena), d, executor=executor, resume=resume, progress=progress)
    return d


def ensure_discretisation(config: ReproduceConfig, p1: Path) -> Discretisation:
    """k-means over the phase-1 archive (SPEC §5), computed once and kept beside it."""
    path = p1 / "discretisation.npz"
    if path.is_file():
        return load_discretisation(path)
    k = load_archive(p1 / "archive.npz")
    disc = discretise(k.sensor_vectors, k.motor_vectors, eps_sensor=config.eps_sensor, eps_motor=config.eps_motor,
                      restarts=config.restarts, seed=config.seed,
                      max_sensor_clusters=_core.Controller.MAX_SENSOR_CLUSTERS,
                      max_motor_clusters=_core.Controller.MAX_ACTION_CLUSTERS)
    save_discretisation(disc, path)
    return disc


# ---------------------------------------------------------------- one run


def result_path(out: Path, arena: str, method: str, run: int) -> Path:
    return Path(out) / "runs" / _arena_name(arena) / method / f"run{run:02d}.npz"


def run_one(task: dict) -> str:
    """One (arena, method, run), written atomically to its result file (and its learned tables)."""
    out = Path(task["out"])
    config = ReproduceConfig(**{**task["config"], "arenas": tuple(task["config"]["arenas"])})
    arena_name, method, run = task["arena"], task["method"], task["run"]
    arena = arenas.load(arena_name)
    seed = run_seed(config, _arena_name(arena_name), method, run)
    p1 = phase1_dir(Path(task["phase1_root"]), arena_name if method == "evite_local" else config.phase1_arena)
    disc = load_discretisation(p1 / "discretisation.npz")
    controller = method_controller("evite" if method == "evite_local" else method, p1, disc, config.phase2_params(),
                                   run_seed=seed)
    r = run_controller(arena, controller, epochs=config.epochs, steps=config.steps, seed=seed,
                       snapshot_epoch=config.snapshot_epoch)
    path = result_path(out, arena_name, method, run)
    if method != "curiosity" and run == 0:
        # the learned tables of each (arena, method)'s first run, loadable by evite-controller
        # (every run's would take several MB each at the paper's sensor epsilon)
        write_table_file(controller, path.with_suffix(".evtab"))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, format=np.array(RESULT_FORMAT), arena=np.array(_arena_name(arena_name)), method=np.array(method),
                     run=np.array(run), seed=np.array(seed, dtype=np.uint64), p1=r["p1"], p2=r["p2"],
                     collisions=r["collisions"], modes=r["modes"], visits_early=r["cumulative_snapshot"],
                     visits_all=r["cumulative"], n_s=np.array(disc.n_s), n_a=np.array(disc.n_a))
    return str(path)


def load_result(path: Path) -> report.RunResult:
    with np.load(path, allow_pickle=False) as z:
        if str(z["format"]) != RESULT_FORMAT:
            raise ValueError(f"{path}: not a run result ({RESULT_FORMAT})")
        return report.RunResult(arena=str(z["arena"]), method=str(z["method"]), run=int(z["run"]), p1=z["p1"], p2=z["p2"],
                                collisions=z["collisions"], visits_early=z["visits_early"], visits_all=z["visits_all"],
                                n_s=int(z["n_s"]), n_a=int(z["n_a"]), modes=z["modes"])


# ---------------------------------------------------------------- the whole reproduction


def tasks(config: ReproduceConfig, out: Path, phase1_root: Path | None = None) -> list[dict]:
    items = []
    p1 = str(phase1_root if phase1_root is not None else out)
    for a in config.arenas:
        for m in config.methods():
            if m == "evite_local" and _arena_name(a) == _arena_name(config.phase1_arena):
                continue  # phase 1 already ran here: the control is EvITE itself
            for r in range(config.runs):
                items.append({"out": str(out), "phase1_root": p1, "config": config.to_dict(), "arena": a, "method": m, "run": r})
    return items


def reproduce(config: ReproduceConfig, out, *, executor, resume: bool = False, progress: bool = True,
              phase1_root=None) -> dict:
    """Runs the whole reproduction into ``out``; returns the written report's paths and the wall time.

    ``phase1_root`` (default ``out``) is where the phase-1 runs live: a sweep of
    phase-2 parameters shares them.

    Raises:
        ValueError: ``out`` holds another reproduction's config (or any, without ``resume``).
    """
    t0 = time.perf_counter()
    out = Path(out)
    cfg_path = out / "config.toml"
    if cfg_path.is_file():
        old = read_config(cfg_path)
        if not resume:
            raise ValueError(f"{out} already holds a reproduction: add --resume to continue it, or choose another --out")
        if old != config:
            diff = [k for k, v in config.to_dict().items() if old.to_dict().get(k) != v]
            raise ValueError(f"{cfg_path}: the reproduction there has another config (fields {', '.join(diff)}); "
                             "resume it with the same preset and options")
    elif resume and out.exists() and any(p.name != LOCK_NAME for p in out.iterdir()):
        raise ValueError(f"{out}: --resume but no config.toml there")
    # one writer per output folder; a resumed run first drops a killed writer's temporaries
    with folder_lock(out, "evite reproduce"):
        if resume:
            clean_stale_temporaries(out)
        return _reproduce_locked(config, out, executor=executor, progress=progress, phase1_root=phase1_root, t0=t0)


def _reproduce_locked(config: ReproduceConfig, out: Path, *, executor, progress: bool, phase1_root, t0: float) -> dict:
    cfg_path = out / "config.toml"
    write_text(cfg_path, _toml(config.to_dict()))

    # phase 1 on the source arena, and on each target arena for the control
    p1_arenas = [config.phase1_arena]
    if config.control:
        p1_arenas += [a for a in config.arenas if _arena_name(a) != _arena_name(config.phase1_arena)]
    p1_root = Path(phase1_root) if phase1_root is not None else out
    for a in p1_arenas:
        ensure_discretisation(config, ensure_phase1(config, p1_root, a, executor=executor, progress=progress))

    todo = [t for t in tasks(config, out, p1_root) if not result_path(out, t["arena"], t["method"], t["run"]).is_file()]
    from tqdm import tqdm

    all_tasks = tasks(config, out, p1_root)
    with tqdm(total=len(all_tasks), initial=len(all_tasks) - len(todo), desc="runs", unit="run",
              disable=not progress, dynamic_ncols=True) as bar:
        for _ in executor.map_unordered(run_one, todo):
            bar.update(1)

    results = [load_result(result_path(out, t["arena"], t["method"], t["run"])) for t in all_tasks]
    paths = report.write_all(results, out, early_epoch=config.snapshot_epoch,
                             arenas={_arena_name(a): arenas.load(a) for a in config.arenas})
    wall = time.perf_counter() - t0
    steps = sum(r.p1.size for r in results) * config.steps
    write_text(out / "timing.json", json.dumps({"wall_seconds": wall, "phase2_robot_steps": steps,
                                                "workers": getattr(executor, "workers", 1)}) + "\n")
    return {"paths": paths, "wall_seconds": wall, "results": results}
