"""The ``evite evolve`` command: a phase-1 run from the command line.

The package's CLI adds it with ``add_evolve_parser(subparsers)``; the handler
it sets (``args.func``) returns the exit status. ``python -m evite.evolution``
runs the same command on its own. Its flags are the fields of the
configuration tree that a phase-1 run reads (``evite.params``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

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
    params.add_fitness_flags(p)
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
    from evite.evolution.fitnesses import make

    last = result.log[-1]
    unit = getattr(make(config), "MEASURE", ("", ""))[1]
    print(f"{result.out_dir}: {result.generations_done} generations, best {result.best_fitness[0]:.4f} {unit}, "
          f"n_s {last['n_s']}, n_a {last['n_a']}; archive {result.archive_path}")
    if result.finished:
        from evite.evolution.outcome import EXPLORES_P1, best_network_p1, outcome, phase1_markdown

        p1, rnd = best_network_p1(config, result.out_dir)
        row = {"arena": Path(config.phase1.arena).stem, "run": "this", "curiosity_p1": p1, "random_p1": rnd,
               "explores": bool(p1 >= EXPLORES_P1 and p1 > rnd), **outcome(config, result.out_dir)}
        from evite.outputs import write_text

        write_text(Path(result.out_dir) / "phase1.md", phase1_markdown(
            [row], config.experiment.measure, note=f"Curiosity p1 here is the best network's over the archive's "
            f"{config.phase1.archive_epochs} epochs (its re-runs for K), random actions' over as many, from the "
            "arena's start; K's actions are its motor vectors' ε-clusters."))
        print(f"{result.out_dir / 'phase1.md'}: the best network's p1 {p1:.0f} (random actions {rnd:.0f}), elite "
              f"since generation {row['elite_since']}, rho(fitness, coverage) {row['fitness_coverage']:.2f}, K's "
              f"actions left/straight/right {row['left']}/{row['straight']}/{row['right']}"
              + (f", pinned wheel: {row['pinned']}" if row["pinned"] else ""))
    return 0
