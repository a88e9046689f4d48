"""The ``evite evolve`` command: a phase-1 run from the command line.

The package's CLI adds it with ``add_evolve_parser(subparsers)``; the handler
it sets (``args.func``) returns the exit status. ``python -m evite.evolution``
runs the same command on its own.
"""

from __future__ import annotations

import argparse
import sys

from evite.evolution.config import ALGOS, EvolutionConfig


def add_evolve_parser(subparsers) -> argparse.ArgumentParser:
    """Adds the ``evolve`` subcommand to an argparse subparsers object."""
    d = EvolutionConfig()
    p = subparsers.add_parser(
        "evolve",
        help="phase 1: evolve curious neural controllers (SPEC §4)",
        description="Evolves neural controllers whose fitness is the entropy of their sensori-motor states, "
        "and writes a run directory: config.toml, log.csv, checkpoint.npz, best.npz, archive.npz, fitness.png.",
    )
    p.add_argument("--arena", default=d.arena, help="arena name (easy, graph, maze) or .arena file (default: %(default)s)")
    p.add_argument("--generations", type=int, default=d.generations, help="generations (default: %(default)s)")
    p.add_argument("--out", required=True, help="run directory")
    p.add_argument("--algo", choices=ALGOS, default=d.algo, help="(mu+lambda)-ES or CMA-ES (default: %(default)s)")
    p.add_argument("--seed", type=int, default=d.seed, help="run seed (default: %(default)s)")
    p.add_argument("--mu", type=int, default=d.mu, help="parents kept / best genomes saved (default: %(default)s)")
    p.add_argument("--lam", type=int, default=d.lam, help="genomes per generation (default: %(default)s)")
    p.add_argument("--eval-epochs", type=int, default=d.eval_epochs, help="epochs per evaluation (default: %(default)s)")
    p.add_argument("--steps", type=int, default=d.steps, help="steps per epoch (default: %(default)s)")
    p.add_argument("--eps-sensor", type=float, default=d.eps_sensor, help="sensor epsilon, raw IR (default: %(default)s)")
    p.add_argument("--eps-motor", type=float, default=d.eps_motor, help="motor epsilon, steps/s (default: %(default)s)")
    p.add_argument("--archive-epochs", type=int, default=d.archive_epochs,
                   help="epochs per best genome in the archive K (default: %(default)s)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--executor", choices=("process", "dask", "local"), default="process",
                   help="where rollouts run (default: %(default)s)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://HOST:8786 (with --executor dask)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run_evolve_command)
    return p


def config_from_args(args) -> EvolutionConfig:
    """The EvolutionConfig of parsed ``evolve`` arguments (ValueError if bad)."""
    return EvolutionConfig(
        arena=args.arena, generations=args.generations, algo=args.algo, seed=args.seed, mu=args.mu, lam=args.lam,
        eval_epochs=args.eval_epochs, steps=args.steps, eps_sensor=args.eps_sensor, eps_motor=args.eps_motor,
        archive_epochs=args.archive_epochs,
    )


def run_evolve_command(args) -> int:
    """Runs ``evolve``; a user error is one line on stderr and exit status 2."""
    from evite.evolution.config import resolve_arena
    from evite.evolution.executors import make_executor
    from evite.evolution.run import run_evolution

    try:
        config = config_from_args(args)
        resolve_arena(config.arena)
        if args.workers is not None and args.workers < 1:
            raise ValueError(f"--workers must be >= 1, got {args.workers}")
        executor = make_executor(args.executor, workers=args.workers, scheduler=args.scheduler)
        try:
            result = run_evolution(config, args.out, executor=executor, resume=args.resume,
                                   progress=not args.no_progress)
        finally:
            executor.close()
    except (ValueError, FileNotFoundError) as e:
        print(f"evite evolve: error: {e}", file=sys.stderr)
        return 2
    last = result.log[-1]
    print(f"{result.out_dir}: {result.generations_done} generations, best {result.best_fitness[0]:.4f} nats, "
          f"n_s {last['n_s']}, n_a {last['n_a']}; archive {result.archive_path}")
    return 0


def main(argv=None) -> int:
    """``python -m evite.evolution evolve ...`` (the package CLI's ``evolve``, standalone)."""
    parser = argparse.ArgumentParser(prog="evite")
    sub = parser.add_subparsers(dest="command", required=True)
    add_evolve_parser(sub)
    args = parser.parse_args(argv)
    return args.func(args)
