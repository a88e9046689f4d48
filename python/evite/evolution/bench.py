"""Benchmark of phase 1: a full run (default: the paper's 200 generations,
λ = 20, 2,000-step evaluations = 8 M simulated steps) into a temporary
directory, timed.

    python -m evite.evolution.bench --json [--generations 200] [--workers N] [--executor process|dask|local]

Prints wall seconds, simulated steps per second, the workers, and where the
time went (rollout, ε-scoring, the rest, final outputs).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

from evite.evolution.config import EvolutionConfig
from evite.evolution.executors import make_executor
from evite.evolution.run import run_evolution


def bench_evolve(*, arena: str = "easy", generations: int = 200, lam: int = 20, steps: int = 2000, seed: int = 0,
                 algo: str = "es", workers: int | None = None, executor: str = "process") -> dict:
    """Runs and times one evolution; returns the figures as a dict."""
    config = EvolutionConfig(arena=arena, generations=generations, lam=lam, steps=steps, seed=seed, algo=algo)
    with tempfile.TemporaryDirectory(prefix="evite-bench-") as out:
        ex = make_executor(executor, workers=workers)
        try:
            t0 = time.perf_counter()
            r = run_evolution(config, out, executor=ex, progress=False)
            wall = time.perf_counter() - t0
        finally:
            ex.close()
    single = one_core_rollout(arena, lam, steps, seed)
    evolution_steps = generations * lam * steps * config.eval_epochs
    loop = wall - r.seconds["outputs"]
    return {
        "benchmark": "evolve",
        "arena": arena,
        "algo": algo,
        "generations": generations,
        "lam": lam,
        "steps_per_evaluation": steps,
        "simulated_steps": evolution_steps,
        "executor": executor,
        "workers": ex.workers,
        "cores": os.cpu_count(),
        "wall_seconds": round(wall, 3),
        "loop_seconds": round(loop, 3),
        "steps_per_s": round(evolution_steps / loop, 1),
        "rollout_seconds": round(r.seconds["rollout"], 3),
        "rollout_steps_per_s": round(evolution_steps / r.seconds["rollout"], 1),
        "score_seconds": round(r.seconds["score"], 3),
        "other_seconds": round(r.seconds["other"], 3),
        "outputs_seconds": round(r.seconds["outputs"], 3),
        "final_n_s": r.n_s,
        "final_n_a": r.n_a,
        "best_fitness": float(r.best_fitness[0]),
        # the reference: the same rollouts on one core, in this process
        "one_core_rollout_steps_per_s": round(single, 1),
        "rollout_ratio_to_cores_x_one_core": round(evolution_steps / r.seconds["rollout"] / (ex.workers * single), 3),
    }


def one_core_rollout(arena: str, lam: int, steps: int, seed: int, repeats: int = 20) -> float:
    """Steps/s of rolling out λ random genomes in this process (one core), as a worker does."""
    import numpy as np

    from evite import _core
    from evite.evolution.config import arena_text

    source, text, _ = arena_text(arena)
    a = _core.parse_arena(text, source)
    rng = np.random.default_rng(seed)
    seconds = 0.0
    for k in range(repeats):
        genomes = rng.normal(0.0, 1.0, (lam, _core.GENOME_SIZE)).astype(np.float32)
        seeds = np.arange(k * lam, (k + 1) * lam, dtype=np.uint64)
        t0 = time.perf_counter()
        _core.rollout_genomes(a, genomes, seeds, epochs=1, steps=steps)
        seconds += time.perf_counter() - t0
    return repeats * lam * steps / seconds


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m evite.evolution.bench", description=__doc__.split("\n\n")[0])
    p.add_argument("--arena", default="easy")
    p.add_argument("--generations", type=int, default=200)
    p.add_argument("--lam", type=int, default=20)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--algo", choices=("es", "cmaes"), default="es")
    p.add_argument("--workers", type=int, default=None)
    p.add_argument("--executor", choices=("process", "dask", "local"), default="process")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    a = p.parse_args(argv)
    try:
        res = bench_evolve(arena=a.arena, generations=a.generations, lam=a.lam, steps=a.steps, seed=a.seed,
                           algo=a.algo, workers=a.workers, executor=a.executor)
    except (ValueError, FileNotFoundError) as e:
        print(f"evite bench evolve: error: {e}", file=os.sys.stderr)
        return 2
    if a.json:
        print(json.dumps(res))
    else:
        for k, v in res.items():
            print(f"{k:>22}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
