"""The ``explore``, ``reproduce``, ``sweep`` and ``screen`` commands: they parse their arguments into a tree and
call the experiment (``explore.run_explore``, ``reproduce.reproduce``, ``reproduce.sweep``, ``screen.run_screen``).

Their flags are fields of the configuration tree (``evite.params``): the same
flag sets the same field in every command.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from evite import arenas, params, progress
from evite.cli_executors import add_executor_flags, check_executor_args, executor_of_args
from evite.evolution.archive import REWRITE
from evite.experiment.layout import phase1_on_target
from evite.experiment.plan import check_config
from evite.experiment.replay import replay, sources_of
from evite.experiment.reproduce import reproduce, sweep
from evite.experiment.results import report_folder
from evite.experiment.screen import one_at_a_time, parse_change, report_screen, run_screen, same_trees
from evite.outputs import prepare_out
from evite.phase2.explore import run_explore
from evite.viewer import write_page

#: the fields ``explore`` takes: phase 1's come from the phase-1 run it reads
EXPLORE_FIELDS = ["seed", *params.section_fields("sim", "phase2", top=False), "clusters.restarts", "clusters.target",
                  "clusters.kmeans_input", "experiment.arenas", "experiment.methods", "experiment.epochs"]
#: the fields ``reproduce`` and ``sweep`` take: the whole tree
REPRODUCE_FIELDS = params.field_names()


def add_parsers(sub) -> None:
    e = sub.add_parser("explore", help="phase 2: one run of EvITE, IM or Curiosity from a phase-1 run directory",
                       description="One run of one method in one arena (--methods and --arenas take one value each), "
                       "from a phase-1 run directory whose config.toml gives the robot, phase 1 and the clusters.")
    e.add_argument("--phase1", help="a phase-1 run directory (evite evolve --out); with --config, the one it names")
    e.add_argument("--out", required=True, help="the run's folder")
    e.add_argument("--force", action="store_true", help="clear --out first if it holds anything")
    progress.add_flag(e)
    params.add_config_flag(e)
    params.add_flags(e, EXPLORE_FIELDS)
    params.add_method_param_flag(e)
    e.set_defaults(func=_cmd_explore)

    r = sub.add_parser("reproduce", help="the paper's experiment: Table 1, Fig. 2, Fig. 3 and significance tests")
    _reproduce_args(r)
    r.add_argument("--references", default=None, metavar="DIR",
                   help="share the reference runs (Braitenberg, random actions) through DIR: a run another "
                        "reproduction left there for the same world, arena, seed and epochs is read, not run again")
    r.set_defaults(func=_cmd_reproduce)

    s = sub.add_parser("sweep", help="a reproduction per value of one field of the tree (e.g. phase2.alpha)")
    _reproduce_args(s)
    s.add_argument("--param", required=True, metavar="FIELD",
                   help="the dotted name of the field swept, e.g. phase2.alpha (evite params lists them)")
    s.add_argument("--values", required=True, help="comma-separated values, e.g. 0,0.25,0.5,0.75,1")
    s.set_defaults(func=_cmd_sweep, sweep_methods=("im", "evite"))

    rp = sub.add_parser("report", help="Table 1, stats, Fig. 2 and Fig. 3 of a reproduction folder, under any "
                        "coverage measure, without rerunning it",
                        description="Rebuilds the report of a finished reproduction from its run files. Under the "
                        "config's measure it rewrites the folder's own report; under another, or with --measure all, "
                        "each measure's report goes to DIR/measure-NAME/ (docs/experiment.md).")
    rp.add_argument("folder", metavar="DIR", help="a reproduction folder (evite reproduce --out)")
    # the field's own flag, with one more value: every measure at once
    rp.add_argument(params.flag("experiment.measure"), dest="field:experiment.measure", default=None,
                    choices=(*params.field_spec("experiment.measure").choices, "all"),
                    help="experiment.measure for this report: what p1 and p2 count, or all (default: the folder's "
                    "config's)")
    rp.add_argument("--out", default=None, help="where the report goes (one measure only; default: as above)")
    rp.set_defaults(func=_cmd_report)

    rl = sub.add_parser("replay", help="a web page that plays recorded epochs step by step (docs/replay.md)",
                        description="Reruns a recorded run up to one epoch, checks that the epoch's p1, p2 and "
                        "collisions equal the run's record, and writes one self-contained HTML page that plays it "
                        "step by step; several methods of a reproduction play side by side.")
    rl.add_argument("run", metavar="RUN", help="a reproduction folder, an explore folder, or a table file (.evtab) "
                    "with --arenas")
    rl.add_argument("--epoch", type=int, default=None, metavar="E",
                    help="the epoch shown, 0 the first (default: the run's last; a table file's 0)")
    rl.add_argument("--method", nargs="+", action="extend", default=None, metavar="M",
                    help="a reproduction's methods, side by side (default: every method of the arena)")
    rl.add_argument("--run", dest="run_index", type=int, default=0, metavar="R", help="a reproduction's run index (default: 0)")
    # the fields' own flags, each for what replay takes of it
    d = params.Config()
    rl.add_argument(params.flag("experiment.arenas"), dest="field:experiment.arenas", default=None, metavar="ARENA",
                    help="the one arena shown: a reproduction's (default: its first), or the one a table file runs in")
    rl.add_argument(params.flag("seed"), dest="field:seed", type=int, default=None, metavar="SEED",
                    help=f"a table file's world seed (default: {d.seed})")
    rl.add_argument(params.flag("sim.steps"), dest="field:sim.steps", type=int, default=None, metavar="STEPS",
                    help=f"a table file's steps per epoch (default: {d.sim.steps})")
    rl.add_argument("--out", required=True, metavar="PAGE", help="the page's file, e.g. replay.html")
    progress.add_flag(rl)
    rl.set_defaults(func=_cmd_replay)

    c = sub.add_parser("screen", help="a screen of readings: one reproduction per set of changes to a base tree",
                       description="Runs the base tree and each reading (one-at-a-time values with --vary, sets of "
                       "changes with --change), resumes what a previous screen into --out left, and writes "
                       "screen.md, screen.csv and screen.png (docs/fidelity.md).")
    _reproduce_args(c, preset_default="screen")
    c.add_argument("--vary", action="append", default=[], metavar="FIELD=V1,V2",
                   help="one reading per value, each alone changed from the base (repeatable)")
    c.add_argument("--change", action="append", default=[], metavar="FIELD=V;FIELD=V",
                   help="one reading changing several fields at once (repeatable)")
    c.add_argument("--report-only", action="store_true",
                   help="rebuild screen.md, screen.csv and screen.png from the readings --out holds; run nothing")
    c.set_defaults(func=_cmd_screen)


def _reproduce_args(p, *, preset_default: str = "quick") -> None:
    p.add_argument("--preset", choices=tuple(params.PRESETS), default=None,
                   help=f"the experiment's scale (default: {preset_default}, unless --config is given)")
    params.add_config_flag(p)
    p.add_argument("--out", required=True, help="the folder of the results")
    params.add_flags(p, REPRODUCE_FIELDS, defaults=params.preset(preset_default))
    params.add_method_param_flag(p)
    params.add_fitness_flags(p)
    p.set_defaults(preset_default=preset_default)
    add_executor_flags(p)
    p.add_argument("--resume", action="store_true", help="continue the reproduction in --out")
    p.add_argument("--force", action="store_true", help="clear --out first if it holds anything")
    progress.add_flag(p)


def reproduce_config(args, **defaults) -> params.Config:
    """The tree of ``reproduce``/``sweep`` arguments: the preset (or --config), then ``defaults``, then the flags."""
    if args.config and args.preset:
        raise ValueError("--preset and --config both give the whole tree: choose one")
    base = params.base_of_args(args, params.preset(args.preset or args.preset_default))
    return base.with_values({**defaults, **params.flag_values(args)})


def _cmd_reproduce(args) -> int:
    config = reproduce_config(args)
    check_config(config)
    check_executor_args(args)
    prepare_out(args.out, resume=args.resume, force=args.force)
    with executor_of_args(args) as ex:
        r = reproduce(config, args.out, executor=ex, resume=args.resume, progress=not args.no_progress,
                      references_root=args.references, replay_pages=True)
    print((Path(args.out) / "table1.md").read_text())
    print(f"wrote {', '.join(str(p) for p in r['paths'].values())}")
    print(f"wall time {r['wall_seconds']:.1f} s")
    return 0


def _cmd_report(args) -> int:
    for dest in report_folder(args.folder, measure=getattr(args, "field:experiment.measure"), out=args.out):
        print(f"wrote {dest / 'table1.md'}")
        print((dest / "table1.md").read_text())
    return 0


def _cmd_sweep(args) -> int:
    name = args.param
    params.field_kind(name)  # an unknown field is refused here, naming the fields
    values = [params.parse_value(name, v) for v in args.values.split(",") if v.strip()]
    if not values:
        raise ValueError("--values is empty")
    base = reproduce_config(args, **{"experiment.methods": args.sweep_methods})
    configs = [base.with_values({name: v}) for v in values]  # every value checked before any work
    for c in configs:
        check_config(c)
    check_executor_args(args)
    prepare_out(args.out, resume=True, force=args.force)  # each value's reproduction resumes what is there
    with executor_of_args(args) as ex:
        print(sweep(name, values, configs, args.out, executor=ex, progress=not args.no_progress), end="")
    return 0


def _cmd_replay(args) -> int:
    given = {k: v for k, v in params.flag_values(args).items() if v is not None}
    params.Config().with_values({k: v for k, v in given.items() if k != "experiment.arenas"})  # their ranges
    sources = sources_of(args.run, arena=given.get("experiment.arenas"), methods=args.method, run=args.run_index,
                         seed=given.get("seed"), steps=given.get("sim.steps"))
    if Path(args.out).is_dir():
        raise ValueError(f"{args.out}: --out is a folder: give the page's file name, e.g. {Path(args.out) / 'replay.html'}")
    epoch = args.epoch
    if epoch is None:
        epoch = sources[0].epochs - 1 if sources[0].epochs is not None else 0
    show = not args.no_progress
    replays = []
    for s in sources:
        with progress.bar(f"replay {s.label}", epoch + 1, unit="epoch", enabled=show) as b:
            replays.append(replay(s, epoch, on_epoch=b.update if show else None))
    path = write_page(replays, args.out, note=f"Replayed from {args.run}.")
    for r in replays:
        print(f"{r.source.label}: epoch {epoch}: p1 {r.p1}, p2 {r.p2}, collisions {r.collisions}; {r.checked}")
    print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB)")
    return 0


def _cmd_screen(args) -> int:
    if args.report_only:
        report_screen(args.out)
        print((Path(args.out) / "screen.md").read_text())
        return 0
    base = reproduce_config(args)
    readings = one_at_a_time(args.vary) + [parse_change(r) for r in args.change]
    # every reading checked before any work (same_trees plans them)
    for dropped, kept in same_trees(base, readings).items():
        print(f"evite screen: reading {dropped} is the same tree as {kept}: it runs once, as {kept}", file=sys.stderr)
    check_executor_args(args)
    prepare_out(args.out, resume=True, force=args.force)  # a screen always resumes what its folder holds
    with executor_of_args(args) as ex:
        run_screen(base, readings, args.out, executor=ex, progress=not args.no_progress)
    print((Path(args.out) / "screen.md").read_text())
    return 0


def explore_config(args) -> tuple[params.Config, Path]:
    """The tree of an ``explore`` run and the phase-1 folder it reads, every field checked before any work."""
    if args.config:
        config = params.read_toml(args.config)
        cfg_file = Path(args.config) / "config.toml" if Path(args.config).is_dir() else Path(args.config)
        fact = args.phase1 or params.read_facts(cfg_file).get("phase1_dir")
        if not fact:
            raise ValueError(f"{cfg_file}: no phase1_dir in its [run] table: give --phase1")
        p1 = Path(fact)
    else:
        if not args.phase1:
            raise ValueError("give --phase1 DIR (a phase-1 run directory), or --config FILE of an explore run")
        p1 = Path(args.phase1)
        base = p1 / "config.toml"
        if not base.is_file():
            raise FileNotFoundError(f"{base}: not a finished phase-1 run directory (evite evolve --out {p1})")
        config = params.read_folder_config(base, todo=REWRITE)
        given = params.flag_values(args)
        if "experiment.arenas" not in given:
            config = config.with_values({"experiment.arenas": (config.phase1.arena,)})
    if args.reading:  # of a reading, explore takes the fields it has flags for: the rest is the phase-1 run's
        config = config.with_values({k: v for k, v in params.reading_values(args.reading).items() if k in EXPLORE_FIELDS})
    config = config.with_values(params.flag_values(args))
    for f in ("archive.npz", "best.npz", "config.toml"):
        if not (p1 / f).is_file():
            raise FileNotFoundError(f"{p1 / f}: not a finished phase-1 run directory (evite evolve --out {p1})")
    e = config.experiment
    if len(e.methods) != 1:
        raise ValueError(f"explore runs one method: give --methods with one, got {', '.join(e.methods)}")
    if phase1_on_target(e.methods[0]):
        raise ValueError(f"explore runs a method from the phase-1 run it is given: {e.methods[0]}'s phase 1 runs on "
                         f"the target arena, so give that run with --phase1 and its twin method")
    if len(e.arenas) != 1:
        raise ValueError(f"explore runs in one arena: give --arenas with one arena, got {', '.join(e.arenas)}")
    arenas.load_closed(e.arenas[0])
    return config, p1


def _cmd_explore(args) -> int:
    config, p1 = explore_config(args)
    summary = run_explore(config, p1, args.out, force=args.force, progress=not args.no_progress)
    print(json.dumps(summary))
    if (Path(args.out) / "tables.evtab").is_file():  # the EvITE controller's tables
        out, arena = Path(args.out), arenas.load(config.experiment.arenas[0])
        print(f"tables: {out / 'tables.evtab'} (learned), {out / 'tables-initial.evtab'} (as the run began: "
              f"evite-controller sim --table {out / 'tables-initial.evtab'} --arena {arena.source} "
              f"--epochs {summary['epochs']} --steps {summary['steps']} --seed {summary['seed']} gives epochs.csv's p1, "
              f"p2, collisions)")
    return 0
