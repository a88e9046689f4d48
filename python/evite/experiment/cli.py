"""The ``explore``, ``reproduce`` and ``sweep`` commands."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from evite.io import write_text


def add_parsers(sub) -> None:
    e = sub.add_parser("explore", help="phase 2: one run of EvITE, IM or Curiosity from a phase-1 run directory")
    e.add_argument("--method", choices=("evite", "im", "curiosity"), required=True)
    e.add_argument("--arena", default="easy")
    e.add_argument("--phase1", required=True, help="a phase-1 run directory (evite evolve --out)")
    e.add_argument("--epochs", type=int, default=100)
    e.add_argument("--steps", type=int, default=2000)
    e.add_argument("--seed", type=int, default=0)
    e.add_argument("--alpha", type=float, default=0.5)
    e.add_argument("--lam", type=int, default=500, help="window lambda of the tables")
    e.add_argument("--mu", type=int, default=60, help="window mu of the exploratory mode")
    e.add_argument("--restarts", type=int, default=10, help="k-means restarts P")
    e.add_argument("--out", required=True)
    e.set_defaults(func=_cmd_explore)

    r = sub.add_parser("reproduce", help="the paper's experiment: Table 1, Fig. 2, Fig. 3 and significance tests")
    _reproduce_args(r)
    r.set_defaults(func=_cmd_reproduce)

    s = sub.add_parser("sweep", help="a reproduction per value of one phase-2 parameter (e.g. alpha)")
    _reproduce_args(s)
    s.add_argument("--param", required=True, choices=("alpha", "lam_table", "mu_table", "curious_probability"))
    s.add_argument("--values", required=True, help="comma-separated values, e.g. 0,0.25,0.5,0.75,1")
    s.add_argument("--methods", default="im,evite", help="methods to run (default: %(default)s)")
    s.set_defaults(func=_cmd_sweep)


def _reproduce_args(p) -> None:
    p.add_argument("--preset", choices=("quick", "full"), default="quick")
    p.add_argument("--out", required=True)
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--executor", choices=("process", "dask", "local"), default="process")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (with --executor dask)")
    p.add_argument("--resume", action="store_true", help="continue the reproduction in --out")
    p.add_argument("--seed", type=int, default=None, help="override the preset's seed")
    p.add_argument("--runs", type=int, default=None, help="override the preset's runs per (arena, method)")
    p.add_argument("--epochs", type=int, default=None, help="override the preset's epochs per run")
    p.add_argument("--no-progress", action="store_true")


def _config(args, **extra):
    from evite.experiment.reproduce import preset

    over = {k: getattr(args, k) for k in ("seed", "runs", "epochs") if getattr(args, k) is not None}
    if "epochs" in over:
        over["snapshot_epoch"] = min(preset(args.preset).snapshot_epoch, over["epochs"])
    over.update(extra)
    return preset(args.preset, **over)


def _executor(args):
    from evite.evolution.executors import make_executor

    return make_executor(args.executor, workers=args.workers, scheduler=args.scheduler)


def _cmd_reproduce(args) -> int:
    from evite.experiment.reproduce import reproduce

    config = _config(args)
    with _executor(args) as ex:
        r = reproduce(config, args.out, executor=ex, resume=args.resume, progress=not args.no_progress)
    print((Path(args.out) / "table1.md").read_text())
    print(f"wrote {', '.join(str(p) for p in r['paths'].values())}")
    print(f"wall time {r['wall_seconds']:.1f} s")
    return 0


def _cmd_sweep(args) -> int:
    from evite.experiment import report
    from evite.experiment.reproduce import reproduce

    field = {f.name: f for f in dataclasses.fields(_config(args))}[args.param]
    cast = int if field.type in ("int", int) else float
    try:
        values = [cast(v) for v in args.values.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"--values must be comma-separated {cast.__name__}s, got {args.values!r}") from None
    if not values:
        raise ValueError("--values is empty")
    methods = tuple(m.strip() for m in args.methods.split(","))
    out = Path(args.out)
    rows = []
    with _executor(args) as ex:
        for v in values:
            config = _config(args, **{args.param: v}, control=False)
            sub = out / f"{args.param}={v}"
            # each value's reproduction resumes what a previous sweep into DIR left
            r = reproduce(config, sub, executor=ex, resume=True, progress=not args.no_progress, phase1_root=out)
            for row in report.table1_rows([x for x in r["results"] if x.method in methods]):
                rows.append({args.param: v, **row})
    cols = [args.param] + report.TABLE1_COLUMNS
    csv = ",".join(cols) + "\n" + "".join(",".join(str(r[c]) for c in cols) + "\n" for r in rows)
    write_text(out / "sweep.csv", csv)
    md = [f"# Sweep of {args.param}", "", f"| {args.param} | arena | method | p1 median | p1 mean | p2 mean | collisions/epoch |",
          "| ---: | --- | --- | ---: | ---: | ---: | ---: |"]
    md += [f"| {r[args.param]} | {r['arena']} | {report.METHOD_LABELS[r['method']]} | {r['p1_median']:.0f} | {r['p1_mean']:.1f} | "
           f"{r['p2_mean']:.1f} | {r['collisions_mean']:.1f} |" for r in rows]
    write_text(out / "sweep.md", "\n".join(md) + "\n")
    print("\n".join(md))
    return 0


def _cmd_explore(args) -> int:
    from evite import _core, arenas
    from evite.evolution.archive import load_archive
    from evite.experiment.discretise import discretise, load_discretisation, save_discretisation
    from evite.experiment.explore import PhaseTwoParams, method_controller, run_controller, write_table_file

    p1 = Path(args.phase1)
    for f in ("archive.npz", "best.npz", "config.toml"):
        if not (p1 / f).is_file():
            raise FileNotFoundError(f"{p1 / f}: not a finished phase-1 run directory (evite evolve --out {p1})")
    if args.epochs < 1 or args.steps < 1:
        raise ValueError("--epochs and --steps must be >= 1")
    out = Path(args.out)
    arena = arenas.load(args.arena)
    k = load_archive(p1 / "archive.npz")
    disc_path = out / "discretisation.npz"
    if disc_path.is_file():
        disc = load_discretisation(disc_path)
    else:
        disc = discretise(k.sensor_vectors, k.motor_vectors, eps_sensor=k.eps_sensor, eps_motor=k.eps_motor,
                          sensor_space=k.sensor_space, ir_table=k.ir_table,
                          restarts=args.restarts, seed=args.seed, max_sensor_clusters=_core.Controller.MAX_SENSOR_CLUSTERS,
                          max_motor_clusters=_core.Controller.MAX_ACTION_CLUSTERS)
        save_discretisation(disc, disc_path)
    controller = method_controller(args.method, p1, disc, PhaseTwoParams(lam=args.lam, mu=args.mu, alpha=args.alpha),
                                   run_seed=args.seed)
    if args.method != "curiosity":
        write_table_file(controller, out / "tables-initial.evtab")
    r = run_controller(arena, controller, epochs=args.epochs, steps=args.steps, seed=args.seed)
    lines = ["epoch,p1,p2,collisions,babbling,curious,exploratory"]
    lines += [f"{e},{r['p1'][e]},{r['p2'][e]},{r['collisions'][e]},{','.join(str(x) for x in r['modes'][e])}" for e in range(args.epochs)]
    write_text(out / "epochs.csv", "\n".join(lines) + "\n")
    if args.method != "curiosity":
        write_table_file(controller, out / "tables.evtab")
    summary = {"method": args.method, "arena": arena.name, "seed": args.seed, "epochs": args.epochs, "steps": args.steps,
               "p1_mean": float(np.mean(r["p1"])), "p1_median": float(np.median(r["p1"])), "p2_mean": float(np.mean(r["p2"])),
               "collisions_mean": float(np.mean(r["collisions"])), "n_s": disc.n_s, "n_a": disc.n_a,
               "eps_sensor": disc.eps_sensor, "eps_motor": disc.eps_motor}
    write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    print(json.dumps(summary))
    if args.method != "curiosity":
        print(f"tables: {out / 'tables.evtab'} (learned), {out / 'tables-initial.evtab'} (as the run began: "
              f"evite-controller sim --table {out / 'tables-initial.evtab'} --arena {arena.source} "
              f"--epochs {args.epochs} --steps {args.steps} --seed {args.seed} gives epochs.csv's p1, p2, collisions)")
    return 0
