"""One (arena, method, run) of a reproduction, as a worker does it: the method's controller run in the arena, or
for a reference (Braitenberg, random actions) the run shared by every reading that agrees on its world, and then
its run file (``layout``) written atomically, with the learned tables of each (arena, method)'s first run."""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.experiment.layout import (COUNT_ARRAYS, MOTION_ARRAYS, RESULT_FORMAT, RUN_KEYS, arena_name, config_sha256,
                                     is_reference, result_path, run_seed)
from evite.outputs import atomic_path
from evite.params import Config
from evite.phase2.discretise import load_discretisation
from evite.phase2.explore import method_controller, run_controller, world_options, write_table_file
from evite.readback import Array, read_npz


#: the format of a shared reference run (references/ARENA/METHOD/runNN-KEY.npz)
REFERENCE_FORMAT = "evite-reference-1"


@functools.cache
def _simulator_build() -> str:
    """The SHA-256 of the compiled module that simulates (evite._core): a rebuilt simulator shares no run."""
    return hashlib.sha256(Path(_core.__file__).read_bytes()).hexdigest()


def reference_key(config: Config, entry: str, method: str, run: int) -> str:
    """What a reference run is a function of, hashed: the arena file's bytes, the method, its world seed, the
    epochs, steps and snapshot epoch, every world option, and the simulator's build."""
    what = {"format": REFERENCE_FORMAT, "build": _simulator_build(),
            "arena": hashlib.sha256(arenas.arena_path(entry).read_bytes()).hexdigest(),
            "method": method, "seed": run_seed(config, arena_name(entry), method, run),
            "epochs": config.experiment.epochs, "steps": config.sim.steps, "snapshot": config.experiment.snapshot(),
            "world": world_options(config.sim)}
    return hashlib.sha256(json.dumps(what, sort_keys=True, default=str).encode()).hexdigest()


def reference_path(root: Path, config: Config, entry: str, method: str, run: int) -> Path:
    """Where a reference run is shared under ``root``."""
    key = reference_key(config, entry, method, run)
    return Path(root) / arena_name(entry) / method / f"run{run:02d}-{key[:16]}.npz"


#: what a run gives that its run file keeps (besides the counts of COUNT_ARRAYS and the motion of MOTION_ARRAYS),
#: each as the run file holds it (the visit maps under the run file's names)
_RUN_ARRAYS = {"collisions": RUN_KEYS["collisions"], "modes": RUN_KEYS["modes"],
               "cumulative_snapshot": RUN_KEYS["visits_early"], "cumulative": RUN_KEYS["visits_all"]}


def _simulate(task: dict, config: Config, arena, method: str, seed: int, p1: Path, disc) -> dict:
    """The run of a task: made here, or for a reference with ``task["references"]``, read from the shared folder
    where an earlier run of the same reference left it (and left there for the next)."""
    shared = task.get("references") if is_reference(method) else None
    path = reference_path(Path(shared), config, task["arena"], method, task["run"]) if shared else None
    keys = {**{k: Array("int", ("E",)) for k in COUNT_ARRAYS}, **{k: RUN_KEYS[k] for k in MOTION_ARRAYS}, **_RUN_ARRAYS}
    if path is not None and path.exists():
        z = read_npz(path, keys, kind="a shared reference run", fmt=REFERENCE_FORMAT,
                     todo="delete it: the next reproduction that needs it runs it again",
                     sizes={"E": config.experiment.epochs})
        return {k: z[k] for k in keys}
    controller = method_controller(config, method, arena=arena, phase1=p1, run=task["run"], run_seed=seed, disc=disc)
    r = run_controller(arena, controller, epochs=config.experiment.epochs, steps=config.sim.steps, seed=seed,
                       snapshot_epoch=config.experiment.snapshot(), world=world_options(config.sim), method=method)
    r["controller"] = controller
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as f:
                np.savez(f, format=np.array(REFERENCE_FORMAT), **{k: r[k] for k in keys})
    return r


def run_one(task: dict) -> str:
    """One (arena, method, run), written atomically to its result file (and its learned tables)."""
    out = Path(task["out"])
    config = Config().with_values(task["config"])
    entry, method, run = task["arena"], task["method"], task["run"]
    arena = arenas.load(entry)
    seed = run_seed(config, arena_name(entry), method, run)
    p1 = Path(task["phase1"])
    disc = load_discretisation(Path(task["discretisation"]))
    r = _simulate(task, config, arena, method, seed, p1, disc)
    controller = r.get("controller")
    path = result_path(out, entry, method, run)
    if isinstance(controller, _core.Controller) and run == 0:
        # the learned tables of each (arena, method)'s first run, loadable by evite-controller
        # (every run's would take several MB each at the paper's sensor epsilon)
        write_table_file(controller, path.with_suffix(".evtab"))
    counts = {k: r[k] for k in COUNT_ARRAYS}
    # what the robot did, for the mechanism table (evite.experiment.mechanism): how it moved, and for the EvITE
    # controller which (state, action) it chose, with the centres that name them
    motion = {k: r[k] for k in MOTION_ARRAYS}
    if "decisions" in r and r["decisions"].shape != (disc.n_s, disc.n_a):
        raise ValueError(f"method '{method}': its controller's decision_space() is {r['decisions'].shape}, not the "
                         f"discretisation's ({disc.n_s}, {disc.n_a}): the states and actions it names must be the "
                         f"run's sensor and action clusters (docs/plugins.md)")
    if "decisions" in r:
        motion.update(decisions=r["decisions"], sensor_centres=disc.sensor_centres, motor_centres=disc.motor_centres,
                      sensor_space=np.array(disc.sensor_space), ir_table=np.array(disc.ir_table))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, format=np.array(RESULT_FORMAT), arena=np.array(arena_name(entry)), method=np.array(method),
                     run=np.array(run), seed=np.array(seed, dtype=np.uint64),
                     config_sha256=np.array(config_sha256(config)), **counts,
                     collisions=r["collisions"], modes=r["modes"], visits_early=r["cumulative_snapshot"],
                     visits_all=r["cumulative"], n_s=np.array(disc.n_s), n_a=np.array(disc.n_a), **motion)
    return str(path)
