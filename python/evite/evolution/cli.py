"""The ``evite evolve`` command: a phase-1 run from the command line.

The package's CLI adds it with ``add_evolve_parser(subparsers)``; the handler
it sets (``args.func``) returns the exit status. ``python -m evite.evolution``
runs the same command on its own. Its flags are the fields of the
configuration tree that a phase-1 run reads (``evite.params``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from evite import _core, arenas, params, progress
from evite.cli_executors import add_executor_flags, check_executor_args, executor_of_args
from evite.evolution import probe
from evite.evolution.fitnesses import make
from evite.evolution.outcome import EXPLORES_P1, best_network_p1, outcome, phase1_markdown
from evite.evolution.run import run_evolution
from evite.outputs import prepare_out, write_text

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
    config = params.config_from_args(args, params.Config())
    check_executor_args(args)
    arenas.load_closed(config.phase1.arena)  # a bad or open arena is refused before --out is touched
    prepare_out(args.out, resume=args.resume, force=args.force)
    with executor_of_args(args) as executor:
        result = run_evolution(config, args.out, executor=executor, resume=args.resume, progress=not args.no_progress)
    last = result.log[-1]
    unit = getattr(make(config), "MEASURE", ("", ""))[1]
    print(f"{result.out_dir}: {result.generations_done} generations, best {result.best_fitness[0]:.4f} {unit}, "
          f"n_s {last['n_s']}, n_a {last['n_a']}; archive {result.archive_path}")
    if result.finished:
        p1, rnd = best_network_p1(config, result.out_dir)
        row = {"arena": Path(config.phase1.arena).stem, "run": "this", "curiosity_p1": p1, "random_p1": rnd,
               "explores": bool(p1 >= EXPLORES_P1 and p1 > rnd), **outcome(config, result.out_dir)}
        write_text(Path(result.out_dir) / "phase1.md", phase1_markdown(
            [row], config.experiment.measure, note=f"Curiosity p1 here is the best network's over the archive's "
            f"{config.phase1.archive_epochs} epochs (its re-runs for K), random actions' over as many, from the "
            "arena's start; K's actions are its motor vectors' ε-clusters."))
        print(f"{result.out_dir / 'phase1.md'}: the best network's p1 {p1:.0f} (random actions {rnd:.0f}), elite "
              f"since generation {row['elite_since']}, rho(fitness, coverage) {row['fitness_coverage']:.2f}, K's "
              f"actions left/straight/right {row['left']}/{row['straight']}/{row['right']}"
              + (f", pinned wheel: {row['pinned']}" if row["pinned"] else ""))
    return 0


def add_probe_parser(subparsers) -> argparse.ArgumentParser:
    """Adds the ``probe`` subcommand: the phase-1 fitness of reference robots under every reading of it."""
    p = subparsers.add_parser(
        "probe",
        help="phase 1's fitness of its best networks, the Braitenberg avoider and random wheel speeds, reading by "
        "reading",
        description="Scores phase 1's best networks (one per phase-1 run given), the Braitenberg avoider and random "
        "wheel speeds, each rolled out from the phase-1 arena's start, under every reading of the entropy fitness "
        "asked (sensor space, entropy, sensor epsilon, IR noise), and writes probe.md and probe.csv: does the fitness "
        "rank an explorer first? (docs/evolution.md, \"What the fitness ranks first\")")
    p.add_argument("phase1", nargs="+", help="phase-1 run folders (each with best.npz and config.toml), or folders "
                   "holding them (a reproduction's phase1/ARENA)")
    p.add_argument("--out", required=True, help="the folder probe.md and probe.csv are written to")
    p.add_argument("--spaces", default=",".join(probe.SPACES), help="sensor spaces, comma-separated (default: %(default)s)")
    p.add_argument("--entropies", default=",".join(probe.ENTROPIES),
                   help="entropies, comma-separated (default: %(default)s)")
    p.add_argument("--eps-factors", default=",".join(f"{f:g}" for f in probe.EPS_FACTORS),
                   help="sensor epsilons, as factors of the runs' clusters.eps_sensor, comma-separated "
                   "(default: %(default)s)")
    p.add_argument("--ir-noise", default=",".join(f"{f:g}" for f in probe.NOISES),
                   help="IR noise scales, comma-separated (default: %(default)s)")
    p.add_argument("--worlds", type=int, default=probe.WORLDS,
                   help="evaluations per robot, each in a world of its own (default: %(default)s)")
    p.set_defaults(func=run_probe_command)
    return p


def _listed(value: str, flag: str, *, choices=None, number=False) -> list:
    items = [v.strip() for v in value.split(",") if v.strip()]
    if not items:
        raise ValueError(f"{flag}: give at least one value")
    if number:
        try:
            items = [float(v) for v in items]
        except ValueError:
            raise ValueError(f"{flag}: not a number in {value!r}") from None
        if any(not v >= 0 for v in items):
            raise ValueError(f"{flag}: values must be >= 0, got {value!r}")
    elif choices is not None and (bad := [v for v in items if v not in choices]):
        raise ValueError(f"{flag}: unknown {', '.join(bad)}; choose among {', '.join(choices)}")
    return items


def phase1_folders(paths) -> list[Path]:
    """The phase-1 run folders that ``paths`` name: each a run folder (it holds best.npz) or a folder of runs
    (its subfolders that hold one, in name order)."""
    out = []
    for p in map(Path, paths):
        if (p / "best.npz").is_file():
            out.append(p)
        elif p.is_dir() and (runs := sorted(q for q in p.iterdir() if (q / "best.npz").is_file())):
            out += runs
        else:
            raise ValueError(f"{p}: neither a phase-1 run folder (no best.npz) nor a folder of them")
    return out


def run_probe_command(args) -> int:
    """Runs ``probe``: writes probe.md and probe.csv into --out, and prints the verdict line."""
    spaces = _listed(args.spaces, "--spaces", choices=_core.OPTIONS["sensor_space"])
    entropies = _listed(args.entropies, "--entropies", choices=probe.ENTROPIES)
    factors = _listed(args.eps_factors, "--eps-factors", number=True)
    if 0.0 in factors:
        raise ValueError("--eps-factors: a sensor epsilon must be > 0")
    noises = _listed(args.ir_noise, "--ir-noise", number=True)
    if args.worlds < 1:
        raise ValueError(f"--worlds: must be >= 1, got {args.worlds}")
    folders = phase1_folders(args.phase1)
    rows = probe.probe(folders, spaces=spaces, entropies=entropies, eps_factors=factors, noises=noises,
                       worlds=args.worlds)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "probe.csv", probe.probe_csv(rows))
    md = write_text(out / "probe.md", probe.probe_markdown(rows, args.phase1))
    first = sum(r["avoider_rank"] == 1 for r in rows)
    print(f"{md}: the avoider ranks first in {first} of {len(rows)} readings ({len(folders)} phase-1 runs)")
    return 0
