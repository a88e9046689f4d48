"""Benchmarks: they print numbers and assert nothing."""

from __future__ import annotations

import os
import platform
import tempfile
import time
from pathlib import Path

from evite import _core, arenas
from evite.evolution.archive import load_archive
from evite.evolution.run import run_evolution
from evite.executors import LocalExecutor
from evite.methods import resolve
from evite.methods.start import is_python
from evite.params import read_folder_config
from evite.phase2.discretise import ensure_discretisation
from evite.phase2.explore import method_controller, run_controller, world_options


def machine() -> dict:
    return {"machine": platform.machine(), "processor": platform.processor() or platform.machine(), "cores": os.cpu_count()}


def bench_sim(*, arena: str, steps: int, robots: int, seed: int, python_loop: bool = False) -> dict:
    """Robot-steps per second of the simulator on one core.

    The C++ loop (IR and motors with noise, coverage, Braitenberg controller)
    or, with ``python_loop``, the per-step Python API doing the same work with
    the controller's decision taken in C++ through its ``act`` binding.
    With one robot, also measures in the same process, one after the other:
    raw Box2D doing one body's physics and 8 ray casts a step, and the cost
    floor of the same work in plain float code (``_core.bench_floor``: the
    rays against every wall, the disk pushed out of the walls, the differential
    drive; no Box2D, no noise, no coverage). With several robots, also one
    robot alone in the same arena for as many robot-steps, and the per-robot
    cost of the many against it.
    """
    if steps < 1 or robots < 1:
        raise ValueError("steps and robots must be >= 1")
    a = arenas.load(arena)
    out = {"arena": a.name, "robots": robots, "steps": steps, "mode": "python-loop" if python_loop else "cpp"}
    if python_loop:
        if robots != 1:
            raise ValueError("--python-loop measures one robot")
        world = _core.World(a, seed=seed)
        world.add_robot()
        cov = _core.Coverage(a)
        ctrl = _core.BraitenbergController()
        s = a.start
        cov.begin_epoch(s.x, s.y)
        t0 = time.perf_counter()
        for _ in range(steps):
            ir = world.sense(0)
            left, right = ctrl.act(ir)
            world.set_wheels(0, left, right)
            world.step()
            p = world.pose(0)
            cov.update(p.x, p.y)
        seconds = time.perf_counter() - t0
        out.update(seconds=seconds, steps_per_s=steps / seconds)
    else:
        r = _core.bench_sim(a, steps, robots, seed)
        out.update(seconds=r["seconds"], steps_per_s=r["steps_per_s"])
        if robots == 1:
            raw = _core.bench_raw_box2d(a, steps)
            floor = _core.bench_floor(a, steps)
            out.update(raw_box2d_steps_per_s=raw["steps_per_s"], ratio_to_raw_box2d=r["steps_per_s"] / raw["steps_per_s"],
                       floor_steps_per_s=floor["steps_per_s"], ratio_to_floor=r["steps_per_s"] / floor["steps_per_s"])
        else:
            one = _core.bench_sim(a, steps * robots, 1, seed)
            out.update(one_robot_steps_per_s=one["steps_per_s"],
                       per_robot_cost_vs_one=one["steps_per_s"] / r["steps_per_s"])
    out.update(machine())
    return out


def bench_controller(*, n_s: int, n_a: int, steps: int, seed: int) -> dict:
    """Nanoseconds per decide+update step of the EvITE controller (C++, tables full), one core."""
    if steps < 1:
        raise ValueError("steps must be >= 1")
    ns = _core.bench_controller(n_s=n_s, n_a=n_a, steps=steps, seed=seed)
    return {"benchmark": "controller", "n_s": n_s, "n_a": n_a, "steps": steps, "ns_per_step": ns, **machine()}


#: the phase 1 that :func:`bench_method` evolves when it is given none: a few genomes, enough for an archive to
#: discretise (the controllers' costs do not depend on how good phase 1 was)
TINY_PHASE1 = {"phase1.generations": 2, "phase1.offspring": 4, "phase1.parents": 2, "phase1.archive_epochs": 2}


def bench_method(*, method: str, config, phase1=None, steps: int, seed: int) -> dict:
    """A method's controller beside the C++ EvITE controller: nanoseconds per control step as the batch runner
    calls it (act, then last_decision, the GIL released: a Python controller takes it at each call), on the
    phase-1 archive's readings; then robot-steps per second of a whole simulated run with each, the world included.

    ``phase1``: a phase-1 run folder whose tree and archive the controllers start from (its discretisation is cached
    there); None evolves a tiny one (:data:`TINY_PHASE1`) under ``config`` in a temporary folder.
    """
    if steps < 1:
        raise ValueError("steps must be >= 1")
    with tempfile.TemporaryDirectory(prefix="evite-bench-") as tmp:
        if phase1 is None:
            phase1 = Path(tmp) / "phase1"
            run_evolution(config.with_values(TINY_PHASE1), phase1, executor=LocalExecutor(), progress=False)
            base = config.with_values(TINY_PHASE1)
        else:
            phase1 = Path(phase1)
            base = read_folder_config(phase1 / "config.toml", todo=f"give another --phase1 than {phase1}")
        values = {k: v for k, v in config.to_dict().items() if k.startswith("method.")}
        tree = base.with_values({"experiment.methods": (method, "evite"), **values})
        _, disc = ensure_discretisation(phase1, tree)
        readings = load_archive(phase1 / "archive.npz").sensors.reshape(-1, 8)
        arena = arenas.load(tree.experiment.arenas[0])

        def made(name):
            return method_controller(tree, name, arena=arena, phase1=phase1, run=0, run_seed=seed, disc=disc)

        out = {"benchmark": "controller", "method": method, "label": resolve(method).label,
               "python": is_python(made(method)), "n_s": disc.n_s, "n_a": disc.n_a, "steps": steps}
        for key, name in (("", method), ("evite_", "evite")):
            out[f"{key}ns_per_step"] = _core.bench_steps(made(name), readings, steps)
        epochs = max(1, steps // tree.sim.steps)
        for key, name in (("", method), ("evite_", "evite")):
            controller = made(name)
            t0 = time.perf_counter()
            run_controller(arena, controller, epochs=epochs, steps=tree.sim.steps, seed=seed,
                           world=world_options(tree.sim), method=name)
            out[f"{key}run_steps_per_s"] = epochs * tree.sim.steps / (time.perf_counter() - t0)
    out["step_ratio_to_evite"] = out["ns_per_step"] / out["evite_ns_per_step"]
    out["run_ratio_to_evite"] = out["evite_run_steps_per_s"] / out["run_steps_per_s"]
    out.update(machine())
    return out
