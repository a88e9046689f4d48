"""The ``evite`` command line."""

from __future__ import annotations

import argparse
import errno
import json
import os
import sys
import traceback
from pathlib import Path

import evite
from evite import __version__, arenas, core_bench, params, progress, tables
from evite.cli_executors import add_executor_flags, check_executor_args
from evite.evolution.cli import add_evolve_parser, add_probe_parser
from evite.experiment.cli import add_parsers as add_experiment_parsers
from evite.demo import DEMO, run_demo
from evite.evolution.evolve_bench import bench_evolve
from evite.methods import names, resolve
from evite.outputs import WriteFailed, missing_root, prepare_out, remove_unwritten

#: the fields ``bench`` takes: sim runs in the first of --arenas, evolve is a phase-1 run
BENCH_FIELDS = ["seed", "experiment.arenas", "sim.steps", "phase1.arena", "phase1.generations", "phase1.offspring",
                "phase1.algo"]
#: the fields ``simulate`` takes
SIMULATE_FIELDS = ["seed", *params.section_fields("sim", top=False), "experiment.arenas", "experiment.epochs"]


def _cmd_params(args) -> int:
    config = params.with_reading(params.Config(), args.reading)
    if args.toml:
        print(params.to_toml(config, title=f"reading {args.reading}" if args.reading else "the defaults"), end="")
        return 0
    for name, spec, value in params.walk(config):
        shown = ",".join(value) if isinstance(value, tuple) else value
        extra = "; ".join(x for x in (spec.unit, spec.range_text()) if x)
        src = "  [C++ default]" if spec.source else ""
        print(f"{name:30} {shown!s:24} {params.flag(name):22} {spec.doc}{' (' + extra + ')' if extra else ''}{src}")
    return 0


def _cmd_methods(args) -> int:
    listed = []
    for name in args.names or names():
        m = resolve(name)
        listed.append({"name": m.name, "label": m.label, "target": m.target, "package": m.package,
                       "version": m.version, "params": m.params, "reference": m.traits.reference,
                       "phase1_on_target": m.traits.phase1_on_target})
    if args.json:
        print(json.dumps(listed))
        return 0
    for d in listed:
        given = ", ".join(f"{k}={v!r}" for k, v in d["params"].items()) or "no parameters"
        print(f"{d['name']:14} {d['label']:30} {d['target']}  ({d['package'] or 'no package'} {d['version']}; {given})")
    return 0


def _cmd_cmake_dir(args) -> int:
    found = Path(evite.__file__).parent / "share" / "cmake" / "evite"
    if not (found / "eviteConfig.cmake").is_file():
        raise FileNotFoundError(f"{found}: no eviteConfig.cmake: this evite was not installed by pip")
    print(found)
    return 0


def _cmd_arenas(args) -> int:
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
    config = params.config_from_args(args, params.Config().with_values(DEMO))
    if len(config.experiment.arenas) != 1:
        raise ValueError(f"simulate runs in one arena: give --arenas with one arena, got {', '.join(config.experiment.arenas)}")
    arenas.load_closed(config.experiment.arenas[0])  # a bad or open arena is refused before --out is touched
    prepare_out(args.out, force=args.force)
    r = run_demo(config, args.out, progress=not args.no_progress)
    print("epoch     p1     p2  collisions")
    for e in range(config.experiment.epochs):
        print(f"{e:5d} {r['p1'][e]:6d} {r['p2'][e]:6d} {r['collisions'][e]:11d}")
    print(f"wrote {Path(args.out) / 'coverage.csv'} and {Path(args.out) / 'path.png'}")
    return 0


def _cmd_table_show(args) -> int:
    c = tables.read_controller(args.file, seed=0)  # the C++ reader, every byte checked; no draw is made
    d = tables.describe(c, file_bytes=os.path.getsize(args.file))
    if args.json:
        print(json.dumps(d))
        return 0
    thr = f"{d['babble_threshold']} ({d['babble_test']})"
    q = "no window yet" if d["q_median"] is None else f"median {d['q_median']:.3f}, max {d['q_max']:.3f} nats"
    rows = [
        ("file", f"{args.file} ({d['file_bytes']:,} bytes, format version {d['version']}, CRC checked)"),
        ("sizes", f"n_s {d['n_s']} sensor clusters, n_a {d['n_a']} action clusters, lam {d['lam']}, mu {d['mu']}"),
        ("params", f"babble threshold {thr}, sample tries {d['sample_tries']}, alpha {d['alpha']:g}, "
                   f"curious probability {d['curious_probability']:g}"),
        ("epsilons", f"sensor {d['eps_sensor']:g}, motor {d['eps_motor']:g} (as the discretisation recorded them)"),
        ("options", f"sensor space {d['sensor_space']}, IR table {d['ir_table']}, motor vector {d['motor_vector']}"),
        ("windows", f"{d['pairs_nonempty']:,} of {d['n_s'] * d['n_a']:,} pairs (i, j) hold transitions, "
                    f"{d['pairs_full']:,} full; {d['transitions']:,} transitions"),
        ("mu-windows", f"{d['mu_nonempty']} of {d['n_s']} states hold actions, {d['mu_full']} full"),
        ("babbling", f"{d['babbling_states']} of {d['n_s']} states still babbling"),
        ("Q(i, j)", q),
    ]
    for k, v in rows:
        print(f"{k:11} {v}")
    if args.centres:
        def numbers(a) -> str:
            return " ".join(f"{x:8.1f}" for x in a)

        a = c.tables()
        print(f"\nsensor centres ({d['sensor_space']} units), one per row:")
        for i, centre in enumerate(a["sensor_centres"]):
            print(f"{i:5d} {numbers(centre)}")
        print("\naction clusters (steps/s): centre, box lo, box hi")
        for j in range(d["n_a"]):
            print(f"{j:5d} {numbers(a['motor_centres'][j])}   {numbers(a['box_lo'][j])}   {numbers(a['box_hi'][j])}")
    return 0


def _cmd_bench(args) -> int:
    config = params.config_from_args(args, params.Config().with_values({"experiment.arenas": ("easy",)}))
    if args.what in ("sim", "controller") and args.total_steps < 1:
        raise ValueError(f"--total-steps must be >= 1, got {args.total_steps}")
    if args.what == "sim":
        r = core_bench.bench_sim(arena=config.experiment.arenas[0], steps=args.total_steps, robots=args.robots,
                            seed=config.seed, python_loop=args.python_loop)
    elif args.what == "controller" and args.method:
        config = config.with_values({"experiment.methods": (args.method,), **params.flag_values(args)})
        r = core_bench.bench_method(method=args.method, config=config, phase1=args.phase1, steps=args.total_steps,
                                    seed=config.seed)
    elif args.what == "controller":
        r = core_bench.bench_controller(n_s=args.n_s, n_a=args.n_a, steps=args.total_steps, seed=config.seed)
    else:
        check_executor_args(args)
        r = bench_evolve(config, workers=args.workers, executor=args.executor, scheduler=args.scheduler,
                         progress=not args.no_progress)
    print_bench(r, as_json=args.json)
    return 0


def print_bench(result: dict, *, as_json: bool) -> None:
    """A benchmark's figures: one JSON object, or one aligned line per figure."""
    if as_json:
        print(json.dumps(result))
        return
    width = max(map(len, result), default=0)
    for k, v in result.items():
        print(f"{k:{width}} {v}")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="evite", description="Evolution and information theory for robotic exploration.")
    p.add_argument("--version", action="version", version=f"evite {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    a = sub.add_parser("arenas", help="check and draw arena files")
    a.add_argument("names", nargs="*", help="arena names or .arena files (default: every shipped arena)")
    a.add_argument("--check", action="store_true", help="load each arena and prove its free space connected")
    a.add_argument("--render", metavar="DIR", help="draw each arena as DIR/arena-NAME.png")
    a.set_defaults(func=_cmd_arenas)

    s = sub.add_parser("simulate", help="the demo: a Braitenberg e-puck explores an arena")
    s.add_argument("--out", default="out/demo", help="the demo's folder (default: %(default)s)")
    s.add_argument("--force", action="store_true", help="clear --out first if it holds anything")
    progress.add_flag(s)
    params.add_config_flag(s)
    params.add_flags(s, SIMULATE_FIELDS, defaults=params.Config().with_values(DEMO))
    s.set_defaults(func=_cmd_simulate)

    mt = sub.add_parser("methods", help="phase 2's methods: the registered ones (evite.methods), or those named")
    mt.add_argument("names", nargs="*", help="registered names or package.module:Factory (default: every registered "
                    "method)")
    mt.add_argument("--json", action="store_true", help="print one JSON list")
    mt.set_defaults(func=_cmd_methods)

    cd = sub.add_parser("cmake-dir", help="the folder of the controller library's CMake package (eviteConfig.cmake)",
                        description="Prints the folder that find_package(evite CONFIG) reads: give it as evite_DIR, "
                        "or its package's folder in CMAKE_PREFIX_PATH, and link evite::controller (docs/plugins.md).")
    cd.set_defaults(func=_cmd_cmake_dir)

    q = sub.add_parser("params", help="every field of the configuration tree: default, unit, range, meaning")
    q.add_argument("--toml", action="store_true", help="print the defaults as a config.toml")
    q.add_argument("--reading", choices=params.READING_NAMES, default=None,
                   help="show a named reading's values (default: the defaults, which are the chosen reading)")
    q.set_defaults(func=_cmd_params)

    b = sub.add_parser("bench", help="benchmarks (print numbers)")
    b.add_argument("what", choices=["sim", "controller", "evolve"])
    b.add_argument("--total-steps", type=int, default=1_000_000,
                   help="sim: steps per robot; controller: decide+update steps (default: %(default)s)")
    b.add_argument("--n-s", type=int, default=30, help="controller: sensor clusters (default: %(default)s)")
    b.add_argument("--n-a", type=int, default=16, help="controller: action clusters (default: %(default)s)")
    b.add_argument("--method", default=None, metavar="M",
                   help="controller: a method's controller (a registered name or package.module:Factory) beside the "
                   "C++ EvITE controller, per step and over a whole run, instead of the EvITE controller's tables alone")
    b.add_argument("--phase1", default=None, metavar="DIR",
                   help="controller --method: the phase-1 run folder the controllers start from (default: a tiny "
                   "phase 1 evolved for the benchmark)")
    params.add_method_param_flag(b)
    b.add_argument("--robots", type=int, default=1, help="sim: robots in one world (default: %(default)s)")
    b.add_argument("--python-loop", action="store_true", help="sim: measure the per-step Python API")
    add_executor_flags(b, work="evolve's rollouts")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    progress.add_flag(b)
    params.add_flags(b, BENCH_FIELDS, defaults=params.Config().with_values({"experiment.arenas": ("easy",)}))
    b.set_defaults(func=_cmd_bench)

    t = sub.add_parser("table", help="inspect a table file (the controller's learned discretisation and windows)")
    tsub = t.add_subparsers(dest="table_command", required=True)
    ts = tsub.add_parser("show", help="sizes, parameters, options and how full the windows of a table file are")
    ts.add_argument("file", help="a table file (.evtab), as explore and reproduce write them")
    ts.add_argument("--json", action="store_true", help="print one JSON object")
    ts.add_argument("--centres", action="store_true", help="also print every cluster centre and sampling box")
    ts.set_defaults(func=_cmd_table_show)

    add_evolve_parser(sub)
    add_probe_parser(sub)
    add_experiment_parsers(sub)
    # a flag is its field's whole name: no abbreviation may stand for another field's flag (--arena, --arenas)
    p.allow_abbrev = False
    for command in sub.choices.values():
        command.allow_abbrev = False
    return p


#: exit status of an internal error (a bug: the traceback is printed); user errors exit 2
INTERNAL_ERROR = 3


def main(argv: list[str] | None = None) -> int:
    return run(build_parser().parse_args(argv))


def run(args) -> int:
    """Runs a parsed command and returns its exit status. A run that fails leaves no folder of its ``--out`` that it
    made, unless it wrote something there: a refused run leaves the file system as it was."""
    made = missing_root(args.out) if getattr(args, "out", None) else None
    status = _status(args)
    if status and made is not None:
        remove_unwritten(made)
    return status


def _os_error(e: OSError, *, resume: bool) -> str:
    """An OSError in one line: a result that could not be written says so itself (evite.outputs.WriteFailed), its
    advice naming --resume only for a command that takes it; any other names its file, the reason and the errno's
    name."""
    if isinstance(e, WriteFailed):
        return e.message(resume=resume)
    where = f"{e.filename}: " if e.filename else ""
    name = f" ({errno.errorcode[e.errno]})" if e.errno in errno.errorcode else ""
    return f"{where}{e.strerror or e}{name}"


def _status(args) -> int:
    """The exit status of a command: a user error is one line and 2, an interrupt 130, a bug a traceback and 3."""
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError, RuntimeError) as e:
        print(f"evite {args.command}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a folder that cannot be written, a full disk: the path, the reason and the errno
        print(f"evite {args.command}: error: {_os_error(e, resume=hasattr(args, 'resume'))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"evite {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception:  # noqa: BLE001  (anything else is a bug: show it, with its own exit status)
        traceback.print_exc()
        print(f"evite {args.command}: internal error (exit {INTERNAL_ERROR}): please report it with the traceback above",
              file=sys.stderr)
        return INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
