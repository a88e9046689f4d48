"""Benchmark of phase 1: a full run (default: the paper's 200 generations of
20 offspring, 2,000-step evaluations = 8 M simulated steps) into a temporary
directory, timed: ``evite bench evolve --json [--generations 200] [--workers N]
[--executor process|dask|local]`` (the flags of the configuration tree that
the benchmark reads: --arena, --generations, --offspring, --steps, --algo).

Prints wall seconds, simulated steps per second, the workers, where the time
went (rollout, ε-scoring, the rest, final outputs; per generation, the
rollout, a copy of its trajectories and their scoring), and the rollout
throughput against the same rollouts on one core, split into what the cores
give side by side (parallel_ceiling) and what the pool keeps of it
(pool_efficiency).
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time

import numpy as np

from evite import _core
from evite.arenas import arena_text
from evite.evolution.run import run_evolution
from evite.executors import LocalExecutor, make_executor
from evite.params import Config


def bench_evolve(config: Config, *, workers: int | None = None, executor: str = "process", scheduler: str | None = None,
                 sample_every: int = 10, progress: bool = False) -> dict:
    """Runs and times one evolution; returns the figures as a dict.

    The throughput reference is the same work on one core: every
    ``sample_every``-th generation is rolled out a second time in this
    process, right after the executor's rollout of it, and the two times are
    set against each other. These reference rollouts are left out of every
    other figure. The ceiling is what the cores give when each rolls out on
    its own, with no pool traffic at all. It times one lineage: a run of
    ``phase1.lineages`` L is L such evolutions, one after another.
    """
    config = config.with_values({"phase1.lineages": 1})
    arena, generations, offspring = config.phase1.arena, config.phase1.generations, config.phase1.offspring
    steps, seed, algo = config.sim.steps, config.seed, config.phase1.algo
    with tempfile.TemporaryDirectory(prefix="evite-bench-") as out:
        t0 = time.perf_counter()
        ex = make_executor(executor, workers=workers, scheduler=scheduler)
        start_seconds = time.perf_counter() - t0
        rec = _Recording(ex, offspring=offspring, every=sample_every)
        try:
            r = run_evolution(config, out, executor=rec, progress=progress)
            wall = time.perf_counter() - t0 - rec.reference_seconds - rec.copy_seconds
            ceiling, random_one_core = parallel_ceiling(ex, arena, offspring, steps, seed)
        finally:
            ex.close()
    per_generation = offspring * steps * config.phase1.eval_epochs
    evolution_steps = generations * per_generation
    sampled_steps = rec.sampled * per_generation
    rollout = r.seconds["rollout"] - rec.reference_seconds
    loop = wall - start_seconds - r.seconds["outputs"]
    ratio = rec.reference_seconds / (ex.workers * rec.sampled_seconds)
    return {
        "benchmark": "evolve",
        "arena": arena,
        "algo": algo,
        "generations": generations,
        "offspring": offspring,
        "steps_per_evaluation": steps,
        "simulated_steps": evolution_steps,
        "executor": executor,
        "workers": ex.workers,
        "cores": os.cpu_count(),
        "wall_seconds": round(wall, 3),
        "executor_start_seconds": round(start_seconds, 3),
        "loop_seconds": round(loop, 3),
        "steps_per_s": round(evolution_steps / loop, 1),
        "rollout_seconds": round(rollout, 3),
        "rollout_steps_per_s": round(evolution_steps / rollout, 1),
        "score_seconds": round(r.seconds["score"], 3),
        # per generation: the rollout, one more copy of its trajectories (what the executor's copy out of
        # shared memory costs), and their ε-labelling and entropy in the calling process
        "rollout_ms_per_generation": round(1e3 * rollout / generations, 3),
        "copy_ms_per_generation": round(1e3 * rec.copy_seconds / max(rec.sampled, 1), 3),
        "score_ms_per_generation": round(1e3 * r.seconds["score"] / generations, 3),
        "other_seconds": round(r.seconds["other"], 3),
        "outputs_seconds": round(r.seconds["outputs"], 3),
        "final_n_s": r.n_s,
        "final_n_a": r.n_a,
        "best_fitness": float(r.best_fitness[0]),
        # the reference: the sampled generations' very rollouts, again on one core in this process
        "sampled_generations": rec.sampled,
        "sampled_rollout_steps_per_s": round(sampled_steps / rec.sampled_seconds, 1),
        "one_core_same_work_steps_per_s": round(sampled_steps / rec.reference_seconds, 1),
        "rollout_ratio_to_cores_x_one_core": round(ratio, 3),
        # where the rest goes: cores working side by side without the pool, and the pool itself
        "parallel_ceiling": round(ceiling, 3),
        "random_genomes_one_core_steps_per_s": round(random_one_core, 1),
        "pool_efficiency": round(ratio / ceiling, 3),
    }


class _Recording:
    """An executor's stand-in: every ``every``-th generation's rollout call (its
    offspring) is timed, then run again in this process and timed; everything
    else goes straight through."""

    def __init__(self, inner, *, offspring: int, every: int):
        if every < 1:
            raise ValueError(f"sample_every must be >= 1, got {every}")
        self.inner, self.offspring, self.every = inner, offspring, every
        self.kind, self.workers = inner.kind, inner.workers
        self.generation_calls = 0
        self.sampled = 0
        self.sampled_seconds = 0.0  # the executor's time on the sampled generations
        self.reference_seconds = 0.0  # this process's time on the same rollouts
        self.copy_seconds = 0.0  # one more copy of the sampled generations' trajectories

    def rollout(self, spec, genomes, seeds):
        t = time.perf_counter()
        r = self.inner.rollout(spec, genomes, seeds)
        dt = time.perf_counter() - t
        if len(genomes) == self.offspring:  # a generation (the archive re-runs the parents)
            if self.generation_calls % self.every == 0:
                t = time.perf_counter()
                LocalExecutor().rollout(spec, genomes, seeds)
                self.reference_seconds += time.perf_counter() - t
                t = time.perf_counter()
                r.sensors.copy(), r.motors.copy()
                self.copy_seconds += time.perf_counter() - t
                self.sampled_seconds += dt
                self.sampled += 1
            self.generation_calls += 1
        return r

    def map_unordered(self, fn, items):
        return self.inner.map_unordered(fn, items)


def _timed_rollouts(arena: str, offspring: int, steps: int, seed: int, repeats: int) -> float:
    """Seconds to roll out `repeats` × `offspring` random genomes in the calling process."""
    source, text, _ = arena_text(arena)
    a = _core.parse_arena(text, source)
    rng = np.random.default_rng(seed)
    seconds = 0.0
    for k in range(repeats):
        genomes = rng.normal(0.0, 1.0, (offspring, _core.GENOME_SIZE)).astype(np.float32)
        seeds = np.arange(k * offspring, (k + 1) * offspring, dtype=np.uint64)
        t0 = time.perf_counter()
        _core.rollout_genomes(a, genomes, seeds, epochs=1, steps=steps)
        seconds += time.perf_counter() - t0
    return seconds


def parallel_ceiling(executor, arena: str, offspring: int, steps: int, seed: int, repeats: int = 10,
                     rounds: int = 3) -> tuple[float, float]:
    """The share of one core's speed that each core keeps when all work side by
    side: the same random rollouts timed inside a worker, one task alone, then
    one task per worker at once (no traffic between the processes); the median
    over a few alternating rounds, as the machine's speed drifts. Also returns
    the median steps/s of the lone task (random genomes on one core)."""
    task = (arena, offspring, steps, seed, repeats)
    shares, alone_rates = [], []
    for _ in range(rounds):
        alone = next(iter(executor.map_unordered(_timed_rollouts_task, [task])))
        together = list(executor.map_unordered(_timed_rollouts_task, [task] * executor.workers))
        shares.append(alone / (sum(together) / len(together)))
        alone_rates.append(repeats * offspring * steps / alone)
    return statistics.median(shares), statistics.median(alone_rates)


def _timed_rollouts_task(args) -> float:
    return _timed_rollouts(*args)
