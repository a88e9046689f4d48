"""The workloads docs/performance.md times and profiles (tools/profile.py runs them under perf).

    python tools/step_workloads.py table FOLDER --arena A --method M --epochs E --seed S
        one robot driven by the learned tables of run 0 of (A, M) in a reproduction FOLDER
        (runs/A/M/run00.evtab), in the folder's world, for E epochs; prints the last epoch's p1
    python tools/step_workloads.py crowd --arena field --robots 64 --steps 40000
        _core.bench_sim of that many Braitenberg robots together (no one-robot reference beside it)
    python tools/step_workloads.py task FOLDER --arena A --method M
        run 0 of (A, M) as a reproduction's worker runs it, from the folder's phase 1 and discretisation; prints the
        seconds of its imports, its set-up (the controller, EvITE's tables filled from K), its run and writing its
        arrays, and its steps per second
    python tools/step_workloads.py assign PHASE1_DIR --readings 40000 --repeats 5
        phase 1's ε-assignment on one thread: the first readings of a phase-1 run's archive K, in the run's sensor
        space, against the sensor centres of its checkpoint (a copy of them each repeat); prints the best repeat's
        nanoseconds per reading and a hash of the labels (two builds that agree print the same hash)
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path

t_start = time.perf_counter()
import numpy as np  # noqa: E402

from evite import _core, arenas  # noqa: E402
from evite.phase2.discretise import ensure_discretisation  # noqa: E402
from evite.phase2.explore import (load_table_file, method_controller, run_controller, world_options,  # noqa: E402
                                      write_table_file)
from evite.experiment.layout import phase1_on_target, phase1_runs, run_seed  # noqa: E402
from evite.params import read_toml  # noqa: E402

IMPORT_SECONDS = time.perf_counter() - t_start


def table(args) -> None:
    config = read_toml(Path(args.folder) / "config.toml")
    c = load_table_file(Path(args.folder) / "runs" / args.arena / args.method / "run00.evtab", run_seed=args.seed)
    r = run_controller(arenas.load(args.arena), c, epochs=args.epochs, steps=config.sim.steps, seed=args.seed,
                       world=world_options(config.sim))
    print(r["p1"][-1])


def crowd(args) -> None:
    print(_core.bench_sim(arenas.load(args.arena), args.steps, args.robots, 0))


def task(args) -> None:
    folder = Path(args.folder)
    config = read_toml(folder / "config.toml")
    t = time.perf_counter()
    source = args.arena if phase1_on_target(args.method) else config.phase1.arena
    (p1, c1), = [v for k, v in phase1_runs(config, folder).items() if k[0] == source and k[1] in (None, 0)]
    _, disc = ensure_discretisation(p1, c1)
    seed = run_seed(config, args.arena, args.method, 0)
    controller = method_controller(config, args.method, arena=arenas.load(args.arena), phase1=p1, run=0,
                                   run_seed=seed, disc=disc)
    setup = time.perf_counter() - t
    t = time.perf_counter()
    r = run_controller(arenas.load(args.arena), controller, epochs=config.experiment.epochs, steps=config.sim.steps,
                       seed=seed, snapshot_epoch=config.experiment.snapshot(), world=world_options(config.sim))
    run = time.perf_counter() - t
    t = time.perf_counter()
    np.savez(io.BytesIO(), **{k: v for k, v in r.items() if isinstance(v, np.ndarray)})
    if isinstance(controller, _core.Controller):
        write_table_file(controller, Path(args.out) / "task.evtab")
    write = time.perf_counter() - t
    steps = config.experiment.epochs * config.sim.steps
    print(f"{args.method} {args.arena}: imports {IMPORT_SECONDS:.2f} s (once per worker), set-up {setup:.3f} s, "
          f"run {run:.2f} s ({steps / run:,.0f} steps/s), writing {write:.3f} s")


def assign(args) -> None:
    import hashlib

    d = Path(args.phase1)
    state, k = np.load(d / "checkpoint.npz"), np.load(d / "archive.npz")
    centres = np.ascontiguousarray(state["fitness_sensor_centres"], np.float32)
    eps = float(state["fitness_eps"][0])
    readings = np.ascontiguousarray(k["sensors"].reshape(-1, _core.NUM_IR)[:args.readings], np.float32)
    x = np.ascontiguousarray(_core.sensor_transform(readings, space=str(state["fitness_sensor_space"]),
                                                    ir_table=str(state["fitness_ir_table"])), np.float32)
    best = float("inf")
    for _ in range(args.repeats):
        clusters = _core.EpsilonClusters.from_centres(centres, eps)
        t = time.perf_counter()
        labels = clusters.assign_batch(x, threads=1)
        best = min(best, time.perf_counter() - t)
    digest = hashlib.sha256(np.ascontiguousarray(labels, np.int32).tobytes()).hexdigest()[:16]
    print(f"assign {len(x)} readings against {len(centres)} centres (ε {eps:g}): {best / len(x) * 1e9:.0f} ns a reading, "
          f"labels {digest}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    sub = p.add_subparsers(dest="what", required=True)
    t = sub.add_parser("table")
    t.add_argument("folder")
    t.add_argument("--arena", required=True)
    t.add_argument("--method", required=True)
    t.add_argument("--epochs", type=int, required=True)
    t.add_argument("--seed", type=int, required=True)
    t.set_defaults(func=table)
    c = sub.add_parser("crowd")
    c.add_argument("--arena", default="field")
    c.add_argument("--robots", type=int, default=64)
    c.add_argument("--steps", type=int, default=40000)
    c.set_defaults(func=crowd)
    k = sub.add_parser("task")
    k.add_argument("folder")
    k.add_argument("--arena", required=True)
    k.add_argument("--method", required=True)
    k.add_argument("--out", default="/tmp", help="where the task's table file goes (default: /tmp)")
    k.set_defaults(func=task)
    a = sub.add_parser("assign")
    a.add_argument("phase1", help="a phase-1 run directory (archive.npz, checkpoint.npz)")
    a.add_argument("--readings", type=int, default=40000)
    a.add_argument("--repeats", type=int, default=5)
    a.set_defaults(func=assign)
    args = p.parse_args(argv)
    args.func(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
