"""Benchmarks: they print numbers and assert nothing."""

from __future__ import annotations

import os
import platform
import time


from evite import _core, arenas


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
