"""The ``evite`` command line."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from evite.evolution.cli import add_evolve_parser
from evite.experiment.cli import add_parsers as add_experiment_parsers


def _cmd_arenas(args) -> int:
    from evite import arenas

    names = args.names or [p.stem for p in arenas.shipped()]
    failed = 0
    if args.check or not args.render:
        for n in names:
            c = arenas.check(n)
            status = "ok" if c.ok else "FAIL"
            print(f"{status:4} {c.name:8} {c.walls:3} walls  free space connected: {c.robot_space_connected}  "
                  f"narrowest passage {c.narrowest_passage:.3f} m  ({c.path})" + (f": {c.reason}" if c.reason else ""))
            failed += 0 if c.ok else 1
    if args.render:
        for n in names:
            out = arenas.render(n, Path(args.render) / f"arena-{Path(n).stem}.png")
            print(f"wrote {out}")
    return 1 if failed else 0


def _cmd_simulate(args) -> int:
    from evite.simulate import run_demo

    r = run_demo(arena=args.arena, epochs=args.epochs, steps=args.steps, seed=args.seed, out=args.out)
    print("epoch     p1     p2  collisions")
    for e in range(args.epochs):
        print(f"{e:5d} {r['p1'][e]:6d} {r['p2'][e]:6d} {r['collisions'][e]:11d}")
    print(f"wrote {Path(args.out) / 'coverage.csv'} and {Path(args.out) / 'path.png'}")
    return 0


def _cmd_bench(args) -> int:
    from evite import bench

    if args.what == "sim":
        r = bench.bench_sim(arena=args.arena, steps=args.steps, robots=args.robots, seed=args.seed, python_loop=args.python_loop)
    elif args.what == "controller":
        r = bench.bench_controller(n_s=args.n_s, n_a=args.n_a, steps=args.steps, seed=args.seed)
    else:
        from evite.evolution.bench import bench_evolve

        r = bench_evolve(arena=args.arena, generations=args.generations, workers=args.workers, seed=args.seed,
                         executor=args.executor, algo=args.algo)
    if args.json:
        print(json.dumps(r))
    else:
        for k, v in r.items():
            print(f"{k:24} {v}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="evite", description="Evolution and information theory for robotic exploration.")
    sub = p.add_subparsers(dest="command", required=True)

    a = sub.add_parser("arenas", help="check and draw arena files")
    a.add_argument("names", nargs="*", help="arena names or .arena files (default: every shipped arena)")
    a.add_argument("--check", action="store_true", help="load each arena and prove its free space connected")
    a.add_argument("--render", metavar="DIR", help="draw each arena as DIR/arena-NAME.png")
    a.set_defaults(func=_cmd_arenas)

    s = sub.add_parser("simulate", help="the demo: a Braitenberg e-puck explores an arena")
    s.add_argument("--arena", default="easy")
    s.add_argument("--epochs", type=int, default=3)
    s.add_argument("--steps", type=int, default=2000)
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--out", default="out/demo")
    s.set_defaults(func=_cmd_simulate)

    b = sub.add_parser("bench", help="benchmarks (print numbers)")
    b.add_argument("what", choices=["sim", "controller", "evolve"])
    b.add_argument("--arena", default="easy")
    b.add_argument("--steps", type=int, default=1_000_000, help="sim: steps per robot; controller: decide+update steps")
    b.add_argument("--n-s", type=int, default=30, help="controller: sensor clusters")
    b.add_argument("--n-a", type=int, default=16, help="controller: action clusters")
    b.add_argument("--generations", type=int, default=200, help="evolve: generations")
    b.add_argument("--workers", type=int, default=None, help="evolve: worker processes")
    b.add_argument("--executor", choices=("process", "dask", "local"), default="process", help="evolve: where rollouts run")
    b.add_argument("--algo", choices=("es", "cmaes"), default="es", help="evolve: the strategy")
    b.add_argument("--robots", type=int, default=1)
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--python-loop", action="store_true", help="measure the per-step Python API")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.set_defaults(func=_cmd_bench)

    add_evolve_parser(sub)
    add_experiment_parsers(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError, RuntimeError) as e:
        print(f"evite {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"evite {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
