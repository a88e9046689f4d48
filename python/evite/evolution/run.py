"""A resumable phase-1 evolution run (the paper's §3.1; docs/evolution.md).

One run directory holds:

- ``config.toml``: the whole configuration tree (and facts of the run: arena file, n_s, n_a of K);
- ``log.csv``: one row per generation (LOG_COLUMNS);
- ``checkpoint.npz``: the state after the last finished generation;
- ``best.npz``: the best genomes (phase1.parents of them) of the last generation and their fitness, and the last
  generation's evaluated genomes with their fitness (``population``);
- ``archive.npz``: the archive K, their trajectories re-run (see archive.py);
- ``fitness.png``: fitness, n_s and n_a per generation.

Each generation: the strategy asks for its offspring; genome k of generation g is
rolled out in a world seeded from (run seed, g, k) on whatever executor;
the trajectories are scored in genome order against the run-long ε-clusters;
the strategy is told; the log and checkpoint are written atomically. So a run
killed and resumed ends exactly as an uninterrupted one.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np

from evite import _core
from evite.arenas import arena_text
from evite.evolution.archive import Archive, REWRITE, load_archive
from evite.evolution.cmaes import CMAES
from evite.evolution.es import PlusSelectionES
from evite.evolution import fitnesses
from evite.evolution.fitness import epsilon_count
from evite.evolution.plots import fitness_figure
from evite.executors import Executor, RolloutSpec, make_executor
from evite.outputs import clean_stale_temporaries, folder_lock, write_bytes, write_files, write_text
from evite.testpoints import reach
from evite.params import Config, check_listed, cpp_values, read_facts, read_folder_config, to_toml
from evite.progress import bar as progress_bar
from evite.progress import stage
from evite.readback import Array, BadFile, read_npz

CHECKPOINT_FORMAT = "evite-evolution-checkpoint-1"
LOG_COLUMNS = ("generation", "evaluations", "best", "mean", "std", "elite", "elite_since", "n_s", "n_a", "sigma")
INT_COLUMNS = {"generation", "evaluations", "elite_since", "n_s", "n_a"}

# seed streams: evaluations and the archive re-runs never share a world seed
STREAM_EVALUATION = 0
STREAM_ARCHIVE = 1
#: the seeds of a run's lineages (phase1.lineages) derive from its seed on a stream of their own
STREAM_LINEAGE = 3


def world_seeds(run_seed: int, stream: int, generation: int, n: int) -> np.ndarray:
    """World seeds (n,) uint64 of genomes 0..n-1 of a generation: a function of
    (run seed, stream, generation, index) only."""
    return np.array(
        [np.random.SeedSequence([run_seed, stream, generation, k]).generate_state(1, np.uint64)[0] for k in range(n)],
        dtype=np.uint64,
    )


def rollout_spec(config: Config, source: str, text: str) -> RolloutSpec:
    """The rollouts of a run's evaluations in the arena file `source` of text `text`: every field the tree gives
    a C++ rollout and its worlds."""
    return RolloutSpec(text, source, {**cpp_values(config, "rollout"), **cpp_values(config, "world")})


def make_strategy(config: Config):
    """The config's strategy, fresh."""
    p = config.phase1
    if p.algo == "es":
        return PlusSelectionES(dim=_core.GENOME_SIZE, parents=p.parents, offspring=p.offspring, seed=config.seed,
                              init_scale=p.init_scale, sigma0=p.sigma0, reevaluate_parents=p.reevaluate_parents)
    return CMAES(dim=_core.GENOME_SIZE, offspring=p.offspring, parents=p.parents, seed=config.seed,
                 init_scale=p.init_scale)


@dataclasses.dataclass
class EvolutionResult:
    """What run_evolution returns.

    Attributes:
        out_dir: the run directory.
        generations_done: generations finished (and checkpointed).
        finished: all generations done and every output written.
        log: one dict per generation (LOG_COLUMNS).
        best_genomes: (parents, 112) float32, best first.
        best_fitness: (parents,) nats.
        archive_path: archive.npz, when finished.
        n_s, n_a: clusters of the run so far.
        seconds: wall time of this call's parts: rollout, score (ε-clustering
            and entropy), other (strategy, log, checkpoint), outputs.
        population: the last generation's evaluated genomes (N, 112) float32 and their fitness (N,), as best.npz
            holds them; None before a generation is done.
    """

    out_dir: Path
    generations_done: int
    finished: bool
    log: list[dict]
    best_genomes: np.ndarray
    best_fitness: np.ndarray
    archive_path: Path | None
    n_s: int
    n_a: int
    seconds: dict = dataclasses.field(default_factory=dict)
    population: tuple[np.ndarray, np.ndarray] | None = None


def phase1_key(config: Config) -> dict:
    """The fields that decide a phase-1 run's result, by dotted name, phase 1's fitness among them
    (``phase1.generations`` aside: a run may be resumed with more generations; ``clusters.restarts``, ``target`` and
    ``kmeans_input`` aside: phase 2's k-means uses them)."""
    skip = {"phase1.generations", "clusters.restarts", "clusters.target", "clusters.kmeans_input"}
    return {k: v for k, v in config.identity().items()
            if k.split(".")[0] in ("seed", "sim", "phase1", "clusters", "fitness") and k not in skip}


def _config_key(config: Config) -> str:
    return json.dumps(phase1_key(config), sort_keys=True)


def write_run_config(config: Config, path: Path, facts: dict) -> None:
    """The run's config.toml: the whole tree, and the run's facts."""
    write_text(path, to_toml(config, title="phase-1 evolution run", facts=facts))


def _log_bytes(log: list[dict]) -> bytes:
    """log.csv's bytes: one row per generation."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(LOG_COLUMNS)
    for r in log:
        w.writerow([int(r[c]) if c in INT_COLUMNS else repr(float(r[c])) for c in LOG_COLUMNS])
    return buf.getvalue().encode()


def _write_log(path: Path, log: list[dict]) -> None:
    write_bytes(path, _log_bytes(log))


def read_log(path) -> list[dict]:
    """Rows of a run's log.csv, numbers parsed."""
    with open(path, newline="") as f:
        return [{k: int(v) if k in INT_COLUMNS else float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def _save_checkpoint(path: Path, config, arena_sha, generation, strategy, fitness, log, population) -> None:
    arrays = {
        "format": np.array(CHECKPOINT_FORMAT),
        "config": np.array(_config_key(config)),
        "arena_sha256": np.array(arena_sha),
        "generations_done": np.array(generation),
        "log": np.array([[r[c] for c in LOG_COLUMNS] for r in log], dtype=float).reshape(-1, len(LOG_COLUMNS)),
        "population": population[0], "population_fitness": population[1],
    }
    arrays.update({"fitness_" + k: v for k, v in fitness.state().items()})
    arrays.update({"strategy_" + k: v for k, v in strategy.state_dict().items()})
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    # its test points name the generation it closes (the path alone would name every generation's)
    write_bytes(path, buf.getvalue(), point=f"phase1:{path.parent}:{generation - 1}:checkpoint")


#: what to do about a bad checkpoint: without it, phase 1 starts again
RESTART = "remove it (evite reproduce --resume then starts its phase 1 again), or start over with --force"
#: what to do about a checkpoint of other options
OTHER_CONFIG = "resume with the options it was made with, or remove it and resume (phase 1 starts again)"
#: the keys of a checkpoint that say what made it
_CHECKPOINT_KEYS = {"config": Array("text"), "arena_sha256": Array("text"), "generations_done": Array("int"),
                    "log": Array("float", ("G", len(LOG_COLUMNS))),
                    "population": Array("float32", ("N", _core.GENOME_SIZE)), "population_fitness": Array("float", ("N",))}
#: the fitness's ε-clusters (SensorimotorFitness.state), and the strategy's state (state_dict) of each algo
_FITNESS_KEYS = {"fitness_sensor_centres": Array("float32", (None, _core.NUM_IR)),
                 "fitness_motor_centres": Array("float32", (None, _core.Controller.MOTOR_DIM)),
                 "fitness_eps": Array("float", (2,)), "fitness_sensor_space": Array("text"),
                 "fitness_ir_table": Array("text"), "fitness_entropy": Array("text"), "fitness_clusters": Array("text"),
                 "fitness_own_counts": Array("int", (2,))}
_STRATEGY_KEYS = {
    "es": {"strategy_generation": Array("int"), "strategy_parents": Array("float32", ("P", _core.GENOME_SIZE)),
           "strategy_parent_sigma": Array("float", ("P",)), "strategy_parent_fitness": Array("float", ("P",))},
    "cmaes": {"strategy_fitness_history": Array("float", ("G", "offspring"))},
}


def _load_checkpoint(path: Path, config: Config, arena_sha: str, kind_of_fitness: type):
    """A checkpoint's generations done, strategy, fitness (of class ``kind_of_fitness``, the config's) and log, every
    key checked (evite.readback), and that it was made by this config (phase 1's fields, generations aside) on this
    arena file.

    Raises:
        evite.readback.BadFile: unreadable, another format, a missing key, a bad dtype or shape, or another config.
    """
    kind = "an evite evolution checkpoint"
    z = read_npz(path, _CHECKPOINT_KEYS, kind=kind, todo=RESTART, fmt=CHECKPOINT_FORMAT)
    try:
        saved = json.loads(str(z["config"]))
    except ValueError:
        raise BadFile(path, "its config key is not the JSON of a config", RESTART) from None
    now = json.loads(_config_key(config))
    diff = sorted(k for k in set(saved) | set(now) if saved.get(k) != now.get(k))
    if diff:
        detail = "; ".join(f"{k}: checkpoint {saved.get(k)!r}, now {now.get(k)!r}" for k in diff)
        raise BadFile(path, f"checkpoint is from another config ({detail})", OTHER_CONFIG)
    if str(z["arena_sha256"]) != arena_sha:
        raise BadFile(path, f"checkpoint was made on another version of arena '{config.phase1.arena}'", OTHER_CONFIG)
    done = int(z["generations_done"])
    if done > config.phase1.generations:
        raise ValueError(f"{path}: checkpoint has {done} generations done, more than "
                         f"phase1.generations={config.phase1.generations}")
    if len(z["log"]) != done:
        raise BadFile(path, f"records {done} generations done but its log has {len(z['log'])} rows", RESTART)
    fitness_keys = getattr(kind_of_fitness, "CHECKPOINT_KEYS", _FITNESS_KEYS)
    state = read_npz(path, {**fitness_keys, **_STRATEGY_KEYS[config.phase1.algo]}, kind=kind, todo=RESTART,
                     sizes={"G": done, "offspring": config.phase1.offspring},
                     optional=tuple(k for k in ("fitness_sensor_space", "fitness_ir_table", "fitness_entropy",
                                                "fitness_clusters", "fitness_own_counts") if k in fitness_keys))
    strategy = make_strategy(config)
    try:
        strategy.load_state_dict({k[len("strategy_"):]: v for k, v in state.items() if k.startswith("strategy_")})
        fitness = kind_of_fitness.from_state({k[len("fitness_"):]: v for k, v in state.items()
                                              if k.startswith("fitness_")})
    except ValueError as e:
        raise BadFile(path, f"its state does not load: {e}", RESTART) from None
    log = [{c: (int(v) if c in INT_COLUMNS else float(v)) for c, v in zip(LOG_COLUMNS, row)} for row in z["log"]]
    return done, strategy, fitness, log, (z["population"], z["population_fitness"])


def finished_run(config: Config, out_dir) -> bool:
    """Whether a run directory holds a finished run of a config: its archive, best genomes and config.toml are
    there (the archive is written last), each checked (evite.readback): the config.toml is one, closed by its
    ``[run]`` facts, of this config's phase-1 fields and arena file; the archive and best.npz are whole, of this
    config, and of one run (best.npz holds the genomes the archive re-ran).

    Raises:
        ValueError: a finished run of another config (naming the fields), or a damaged output (BadFile).
    """
    d = Path(out_dir)
    if not all((d / f).exists() for f in ("archive.npz", "best.npz", "config.toml")):
        return False  # unfinished, or an output removed: the run resumes from its checkpoint and writes it again
    have = phase1_key(read_folder_config(d / "config.toml", todo=REWRITE))
    # the facts of the run close its config.toml: a file cut short lacks them
    sha = read_facts(d / "config.toml").get("arena_sha256")
    if sha is None:
        raise BadFile(d / "config.toml", "lists no arena_sha256 in its [run] facts: cut short, or not a phase-1 "
                                         "run's", REWRITE)
    if sha != arena_text(config.phase1.arena)[2]:
        raise BadFile(d / "config.toml", f"phase 1 ran on another version of arena '{config.phase1.arena}'",
                      "restore the arena file it ran on, or start over with --force")
    want = phase1_key(config)
    if have != want:
        diff = [k for k in dict.fromkeys([*want, *have]) if have.get(k) != want.get(k)]
        check_listed(d / "config.toml", diff, todo=REWRITE)
        raise ValueError(f"{d}: holds a phase 1 of another config (fields {', '.join(diff)})")
    archive = load_archive(d / "archive.npz", config=config)
    if archive.sensors.shape[2] != config.sim.steps:
        raise BadFile(d / "archive.npz", f"the archive of another phase 1: its epochs are {archive.sensors.shape[2]} "
                                         f"steps, the config's sim.steps {config.sim.steps}", REWRITE)
    genomes, _ = load_best(d / "best.npz", config=config)
    if genomes.tobytes() != archive.genomes.tobytes():
        raise BadFile(d / "best.npz", f"its genomes are not those {d / 'archive.npz'} re-ran", REWRITE)
    return True


def run_evolution(
    config: Config,
    out_dir,
    *,
    executor: Executor | None = None,
    workers: int | None = None,
    resume: bool = False,
    stop_after: int | None = None,
    progress: bool = True,
) -> EvolutionResult:
    """Runs (or resumes) a phase-1 evolution and writes its run directory.

    Args:
        config: what decides the result.
        out_dir: the run directory (created if needed).
        executor: where rollouts run; a ProcessExecutor of `workers` if None
            (closed at the end; a given executor is left open).
        workers: processes of the default executor; os.cpu_count() if None.
        resume: continue from out_dir/checkpoint.npz (which must exist and
            come from the same config, generations aside).
        stop_after: stop once this many generations are done, without the
            final outputs (to split a run; resume finishes it).
        progress: show the generations' bar and the archive's stage on stderr (evite.progress).

    Raises:
        ValueError: a bad config, an unknown arena, a run directory that
            already holds a checkpoint (without resume), or a checkpoint from
            another config.
        FileNotFoundError: resume without a checkpoint.
    """
    if not isinstance(config, Config):
        raise ValueError(f"config must be an evite.params.Config, got {type(config).__name__}")
    if stop_after is not None and stop_after < 0:
        raise ValueError(f"stop_after must be >= 0, got {stop_after}")
    if config.phase1.lineages > 1:
        return _run_lineages(config, Path(out_dir), executor=executor, workers=workers, resume=resume,
                             stop_after=stop_after, progress=progress)
    p1 = config.phase1
    source, text, sha = arena_text(p1.arena)
    _core.parse_arena(text, source)  # a bad arena file is refused before any work
    out = Path(out_dir)
    ckpt = out / "checkpoint.npz"
    fitness = fitnesses.make(config)
    if resume:
        if not ckpt.is_file():
            raise FileNotFoundError(f"{ckpt}: no checkpoint to resume")
        done, strategy, fitness, log, population = _load_checkpoint(ckpt, config, sha, type(fitness))
    else:
        if ckpt.exists():
            raise ValueError(f"{out} already holds a run (checkpoint.npz): resume it or choose another directory")
        done, strategy, log, population = 0, make_strategy(config), [], None
    spec = rollout_spec(config, source, text)
    if getattr(fitness, "needs_poses", False):
        spec = spec.with_options(poses=True)
    own = executor is None
    end = p1.generations if stop_after is None else min(p1.generations, stop_after)
    seconds = {"rollout": 0.0, "score": 0.0, "other": 0.0, "outputs": 0.0}
    # one writer per run directory; a resumed run first drops a killed writer's temporaries
    with folder_lock(out, "evite evolve"):
        try:
            if resume:
                clean_stale_temporaries(out)
            write_run_config(config, out / "config.toml", {"arena_file": source, "arena_sha256": sha})
            if own:
                executor = make_executor("process", workers=workers)
            bar = progress_bar("evolve", p1.generations, initial=done, unit="gen", enabled=progress)
            with bar:
                for g in range(done, end):
                    # ask, roll out anywhere, score here in genome order, tell
                    t0 = time.perf_counter()
                    genomes = strategy.ask()
                    seeds = world_seeds(config.seed, STREAM_EVALUATION, g, len(genomes))
                    t1 = time.perf_counter()
                    r = executor.rollout(spec, genomes, seeds)
                    reach(f"phase1:{out}:{g}:rolled")
                    t2 = time.perf_counter()
                    f = fitness.score_rollouts(r)
                    t3 = time.perf_counter()
                    before = strategy.best()[0][:1] if g else None
                    strategy.tell(f)
                    population = (np.asarray(genomes, np.float32), np.asarray(f, float))
                    elite = strategy.best()
                    # the generation since which the best genome kept is the same genome
                    same = before is not None and len(before) and before[0].tobytes() == elite[0][0].tobytes()
                    log.append({
                        "generation": g, "evaluations": (log[-1]["evaluations"] if log else 0) + len(genomes), "best": float(f.max()), "mean": float(f.mean()),
                        "std": float(f.std()), "elite": float(elite[1][0]),
                        "elite_since": log[-1]["elite_since"] if same else g, "n_s": fitness.n_s, "n_a": fitness.n_a,
                        "sigma": strategy.sigma,
                    })
                    _write_log(out / "log.csv", log)
                    _save_checkpoint(ckpt, config, sha, g + 1, strategy, fitness, log, population)
                    done = g + 1
                    bar.set_postfix(best=f"{f.max():.3f}", mean=f"{f.mean():.3f}", n_s=fitness.n_s, n_a=fitness.n_a)
                    bar.update(1)
                    seconds["rollout"] += t2 - t1
                    seconds["score"] += t3 - t2
                    seconds["other"] += time.perf_counter() - t3 + t1 - t0
            if not log:
                raise ValueError("no generation to report: stop_after=0 on a fresh run")
            best_x, best_f = best_of(config, strategy, population)
            finished = done == p1.generations
            archive_path = None
            if finished:
                t0 = time.perf_counter()
                archive_path = _write_outputs(config, out, executor, spec, best_x, best_f, source, sha, log,
                                              population, progress=progress, measure=_measure(fitness))
                seconds["outputs"] = time.perf_counter() - t0
        finally:
            if own and executor is not None:
                executor.close()
    return EvolutionResult(out, done, finished, log, best_x, best_f, archive_path, fitness.n_s, fitness.n_a, seconds,
                           population)


def lineage_config(config: Config, k: int) -> Config:
    """The tree of lineage k of a run of ``phase1.lineages`` > 1: one run, seeded from the run's seed and k."""
    seed = int(np.random.SeedSequence([config.seed, STREAM_LINEAGE, k]).generate_state(1, np.uint64)[0] >> 1)
    return config.with_values({"seed": seed, "phase1.lineages": 1})


def started_run(config: Config, out_dir) -> bool:
    """Whether a run directory holds a started run that ``run_evolution(resume=True)`` goes on with: its checkpoint,
    or, of a run of several lineages, a lineage's."""
    d = Path(out_dir)
    if config.phase1.lineages == 1:
        return (d / "checkpoint.npz").is_file()
    return any((d / f"lineage{k}" / "checkpoint.npz").is_file() for k in range(config.phase1.lineages))


def _run_lineages(config: Config, out: Path, *, executor, workers, resume: bool, stop_after,
                  progress: bool) -> EvolutionResult:
    """``phase1.lineages`` independent runs in ``out/lineageK/`` (each resumed from its checkpoint, or found done:
    finished, with the config's generations), then the run's own outputs: its best genomes the lineages' bests,
    the best of each in turn (lineage 0's best, lineage 1's, ..., then each one's second), ``phase1.parents`` of them ordered by fitness (ties: the earlier
    taken); K their re-runs, with the run's own seeds. The log and last generation it records are those of the
    lineage its best genome comes from."""
    p1 = config.phase1
    source, text, sha = arena_text(p1.arena)
    _core.parse_arena(text, source)  # a bad arena file is refused before any work
    if resume and not started_run(config, out):
        raise FileNotFoundError(f"{out / 'checkpoint.npz'}: no checkpoint to resume, nor one of its {p1.lineages} "
                                f"lineages' ({out / 'lineage0' / 'checkpoint.npz'} ...)")
    own = executor is None
    if own:
        executor = make_executor("process", workers=workers)
    try:
        runs = []
        for k in range(p1.lineages):
            sub, c = out / f"lineage{k}", lineage_config(config, k)
            lineage_log = read_log(sub / "log.csv") if finished_run(c, sub) else []
            if len(lineage_log) >= p1.generations:
                best = read_best(sub / "best.npz", config=c)
                runs.append((best.genomes, best.fitness, lineage_log, best.population))
                continue
            r = run_evolution(c, sub, executor=executor, resume=(sub / "checkpoint.npz").is_file(),
                              stop_after=stop_after, progress=progress)
            if not r.finished:
                return EvolutionResult(out, r.generations_done, False, r.log, r.best_genomes, r.best_fitness, None,
                                       r.n_s, r.n_a)
            runs.append((r.best_genomes, r.best_fitness, r.log, r.population))
        taken = [(k, rank) for rank in range(p1.parents) for k in range(p1.lineages)][: p1.parents]
        x = np.stack([runs[k][0][rank] for k, rank in taken]).astype(np.float32)
        f = np.array([runs[k][1][rank] for k, rank in taken], float)
        order = np.argsort(-f, kind="stable")
        best_x, best_f = x[order], f[order]
        lead = taken[order[0]][0]
        log, population = runs[lead][2], runs[lead][3]
        with folder_lock(out, "evite evolve"):
            # the log of the lineage the best genome comes from is the run's, written with its other outputs
            archive_path = _write_outputs(config, out, executor, rollout_spec(config, source, text), best_x, best_f,
                                          source, sha, log, population, progress=progress,
                                          measure=_measure(fitnesses.make(config)), with_log=True)
    finally:
        if own:
            executor.close()
    return EvolutionResult(out, p1.generations, True, log, best_x, best_f, archive_path, log[-1]["n_s"],
                           log[-1]["n_a"])


def best_of(config: Config, strategy, population) -> tuple[np.ndarray, np.ndarray]:
    """The best genomes phase 1 gives (``phase1.best_of``) and their fitness, best first: the strategy's parents,
    or the ``phase1.parents`` best of the last generation's evaluated genomes by their scores there (ties: the
    earlier asked)."""
    if config.phase1.best_of == "parents":
        return strategy.best()
    genomes, fitness = population
    keep = np.argsort(-np.asarray(fitness), kind="stable")[: config.phase1.parents]
    return np.asarray(genomes, np.float32)[keep], np.asarray(fitness, float)[keep]


def _measure(fitness) -> tuple[str, str]:
    """What a fitness measures and its unit, for fitness.png's axis."""
    return getattr(fitness, "MEASURE", ("fitness", ""))


def _write_outputs(config, out: Path, executor, spec, best_x, best_f, source, sha, log, population, *,
                   progress: bool, measure: tuple[str, str], with_log: bool = False) -> Path:
    """A finished run's outputs: K rolled out, then best.npz, config.toml with the run's facts, fitness.png and K's
    archive.npz, the archive last; ``with_log``: log.csv first (a run of lineages, whose log is not written as it
    goes)."""
    # the archive K: the best genomes re-run for archive_epochs epochs each
    seeds = world_seeds(config.seed, STREAM_ARCHIVE, config.phase1.generations, len(best_x))
    # from the arena's start pose, as phase 2 starts
    k_spec = spec.with_options(epochs=config.phase1.archive_epochs, start_jitter_m=0.0, start_jitter_rad=0.0,
                               poses=False)
    with stage(f"archive: the {len(best_x)} best re-run for {k_spec.epochs} epochs each", enabled=progress):
        r = executor.rollout(k_spec, best_x, seeds)
        reach(f"phase1:{out}:archive:rolled")
    eps_s, eps_a = config.clusters.eps_sensor, config.clusters.eps_motor
    n_s = epsilon_count(_core.sensor_transform(r.sensors.reshape(-1, r.sensors.shape[-1]), space=config.clusters.sensor_space,
                                               ir_table=config.sim.ir_table), eps_s)
    n_a = epsilon_count(r.motors.reshape(-1, r.motors.shape[-1]), eps_a)
    archive = Archive(sensors=r.sensors, motors=r.motors, collisions=r.collisions, genomes=best_x, fitness=best_f,
                      seeds=seeds, eps_sensor=eps_s, eps_motor=eps_a, n_s=n_s, n_a=n_a, arena=config.phase1.arena,
                      sensor_space=config.clusters.sensor_space, ir_table=config.sim.ir_table)
    best = io.BytesIO()
    np.savez(best, genomes=best_x, fitness=best_f, layout=np.array(GENOME_LAYOUT), population=population[0],
             population_fitness=population[1])
    facts = {"arena_file": source, "arena_sha256": sha, "archive_n_s": n_s, "archive_n_a": n_a,
             "run_n_s": log[-1]["n_s"], "run_n_a": log[-1]["n_a"]}
    # the archive last: a finished phase 1 is one whose archive is there, so a run killed before it has every
    # other output written again when it resumes
    write_files(out, {
        **({"log.csv": _log_bytes(log)} if with_log else {}),
        "best.npz": best.getvalue(),
        "config.toml": to_toml(config, title="phase-1 evolution run", facts=facts),
        "fitness.png": fitness_figure(log, measure=measure, title=f"phase 1 on {config.phase1.arena}: "
                                                                  f"{config.phase1.algo}, seed {config.seed}"),
        "archive.npz": archive.to_bytes(),
    })
    return out / "archive.npz"


GENOME_LAYOUT = (
    "112 float32 weights: hidden unit h (0..9) takes inputs ps0..ps7 (raw/4095) with weights [9h, 9h+8) "
    "and bias [9h+8]; output o (0 left, 1 right) takes the hidden units with weights [90+11o, 90+11o+10) "
    "and bias [90+11o+10]; outputs are tanh x 1000 steps/s"
)


class BestGenomes(NamedTuple):
    """What a run's best.npz holds: the best genomes (parents, 112) float32 and their fitness (parents,), and the
    last generation's evaluated genomes (N, 112) with their fitness (N,) in the order they were asked (None for a
    file written before it held them)."""

    genomes: np.ndarray
    fitness: np.ndarray
    population: tuple[np.ndarray, np.ndarray] | None


def read_best(path, *, config: Config | None = None) -> BestGenomes:
    """A run's best.npz, every key checked (evite.readback); with ``config``, also that it holds that config's
    phase1.parents genomes.

    Raises:
        FileNotFoundError: no such file.
        evite.readback.BadFile: not a best-genomes file, or one of another config.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file")
    sizes = {"M": config.phase1.parents} if config is not None else {}
    z = read_npz(path, BEST_KEYS, kind="a best-genomes file", todo=REWRITE, sizes=sizes,
                 optional=("layout", "population", "population_fitness"))
    population = (z["population"], z["population_fitness"]) if "population" in z and "population_fitness" in z \
        else None
    return BestGenomes(z["genomes"], z["fitness"], population)


def load_best(path, *, config: Config | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The best genomes (parents, 112) float32 and fitness (parents,) of a run's best.npz (:func:`read_best`)."""
    best = read_best(path, config=config)
    return best.genomes, best.fitness


def load_population(path) -> tuple[np.ndarray, np.ndarray] | None:
    """The last generation's evaluated genomes (N, 112) and their fitness (N,) that a run's best.npz holds, in the
    order they were asked; None for a file written before it held them (:func:`read_best`)."""
    return read_best(path).population


#: what each key of best.npz holds
BEST_KEYS = {"genomes": Array("float32", ("M", _core.GENOME_SIZE)), "fitness": Array("float", ("M",)),
             "layout": Array("text"), "population": Array("float32", ("N", _core.GENOME_SIZE)),
             "population_fitness": Array("float", ("N",))}
