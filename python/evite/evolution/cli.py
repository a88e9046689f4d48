"""The ``evite evolve`` command: a phase-1 run from the command line.

The package's CLI adds it with ``add_evolve_parser(subparsers)``; the handler
it sets (``args.func``) returns the exit status. ``python -m evite.evolution``
runs the same command on its own. Its flags are the fields of the
configuration tree that a phase-1 run reads (``evite.params``).
"""

from __future__ import annotations

import argparse

from evite import params, progress
from evite.evolution.executors import add_executor_flags

#: the fields of the tree that ``evolve`` takes as flags
EVOLVE_FIELDS = params.section_fields("sim", "phase1", "clusters")


def add_evolve_parser(subparsers) -> argparse.ArgumentParser:
    """Adds the ``evolve`` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser(
        "evolve",
        help="phase 1: evolve curious neural controllers",
        description="Evolves neural controllers whose fitness is the entropy of their sensori-motor states, "
        "and writes a run directory: config.toml, log.csv, checkpoint.npz, best.npz, archive.npz, fitness.png.",
    )
    p.add_argument("--out", required=True, help="run directory")
    params.add_config_flag(p)
    params.add_flags(p, EVOLVE_FIELDS, defaults=params.Config())
    add_executor_flags(p, work="rollouts")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    p.add_argument("--force", action="store_true", help="clear --out first if it holds anything")
    progress.add_flag(p)
    p.set_defaults(func=run_evolve_command)
    return p


def run_evolve_command(args) -> int:
    """Runs ``evolve`` (a user error raises: the package's CLI prints it in one line, exit status 2)."""
    from evite import arenas
    from evite.evolution.executors import check_executor_args, executor_of_args
    from evite.evolution.run import run_evolution
    from evite.outputs import prepare_out

    config = params.config_from_args(args, params.Config())
    check_executor_args(args)
    arenas.load_closed(config.phase1.arena)  # a bad or open arena is refused before --out is touched
    prepare_out(args.out, resume=args.resume, force=args.force)
    with executor_of_args(args) as executor:
        result = run_evolution(config, args.out, executor=executor, resume=args.resume, progress=not args.no_progress)
    last = result.log[-1]
    print(f"{result.out_dir}: {result.generations_done} generations, best {result.best_fitness[0]:.4f} nats, "
          f"n_s {last['n_s']}, n_a {last['n_a']}; archive {result.archive_path}")
    return 0
