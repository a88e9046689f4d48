"""Where a reproduction's pieces live and how each of its runs is seeded: the phase-1 folders, the run files and
their format, the methods an arena runs. The reproduction writes them (``one_run``) and reads them back
(``results``), and the replay reads them (``replay``); none imports another for it."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from evite.methods import resolve
from evite.params import Config
from evite.readback import RERUN, Array, Arrays, BadFile, read_npz


#: the format a run file (runs/ARENA/METHOD/runNN.npz) names itself by
RESULT_FORMAT = "evite-run-1"


#: what to do about a reproduction's bad config.toml: every other file is checked against the options given
CONFIG_REMEDY = ("remove it and resume with the run's own options (every file is checked against them), or start over "
               "with --force")
#: what a run file names itself by: its (arena, method, run) and the tree that made it
RUN_IDENTITY = {"arena": Array("text"), "method": Array("text"), "run": Array("int"), "seed": Array("uint64"),
                "config_sha256": Array("text")}


#: the coverage measures (experiment.measure): the arrays of a run file that hold each one's p1 and p2
#: (docs/model.md, "Coverage")
MEASURES = {"footprint": ("p1", "p2"), "centre": ("p1_centre", "p2_centre"), "run": ("p1_run", "p2_run"),
            "run_epochs": ("p1_run", "p2_run_epochs"), "run_centre": ("p1_run_centre", "p2_run_centre")}
#: every per-epoch coverage count a run file holds
COUNT_ARRAYS = tuple(dict.fromkeys(k for pair in MEASURES.values() for k in pair))
#: the per-epoch movement figures a run file holds
MOTION_ARRAYS = ("path_m", "net_m", "free_steps")
#: what the rest of a run file holds, beside its per-epoch coverage counts (COUNT_ARRAYS): E epochs on a
#: visit grid of X x Y squares; what the robot did (for the mechanism table), the EvITE controller's choices among
#: its S states and A actions with their centres
RUN_KEYS = {
    "collisions": Array("int", ("E",)), "modes": Array("int", ("E", 3)), "visits_early": Array("int", ("X", "Y")),
    "visits_all": Array("int", ("X", "Y")), "n_s": Array("int"), "n_a": Array("int"), "path_m": Array("float", ("E",)),
    "net_m": Array("float", ("E",)), "free_steps": Array("int", ("E",)), "decisions": Array("int", ("S", "A")),
    "sensor_centres": Array("float32", ("S", 8)), "motor_centres": Array("float32", ("A", 2)),
    "sensor_space": Array("text"), "ir_table": Array("text"),
}
#: the keys of RUN_KEYS that a run file may lack: the EvITE controller's alone, and those of files written before
#: the mechanism table
RUN_OPTIONAL = ("path_m", "net_m", "free_steps", "decisions", "sensor_centres", "motor_centres", "sensor_space",
                "ir_table")


def config_sha256(config: Config) -> str:
    """The SHA-256 of a tree's fields and values (its identity: ``Config.identity``): what a run file records of the
    config that made it."""
    return hashlib.sha256(json.dumps(config.identity(), sort_keys=True).encode()).hexdigest()


def read_run_file(path: Path, keys: dict[str, Array], *, config: Config | None = None, optional=()) -> Arrays:
    """The ``keys`` of a run file (runs/ARENA/METHOD/runNN.npz), every key checked (evite.readback), and that it is
    the run its path names; with ``config``, also that the config made it: its seed, the epochs of every per-epoch
    array and the config's hash (files written before the hash was recorded are checked without it).

    Raises:
        FileNotFoundError: no such file.
        evite.readback.BadFile: unreadable, another format, a missing key, a bad dtype or shape, another run's
            file, or a run of another config.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such run file")
    sizes = {"E": config.experiment.epochs} if config is not None else {}
    z = read_npz(path, {**RUN_IDENTITY, **keys}, kind="a run file", todo=RERUN, fmt=RESULT_FORMAT, sizes=sizes,
                 optional=("config_sha256", *optional))
    where = (path.parent.parent.name, path.parent.name, path.stem)
    have = (str(z["arena"]), str(z["method"]), f"run{int(z['run']):02d}")
    if have != where:
        raise BadFile(path, f"the run file of {'/'.join(have)}, not of {'/'.join(where)}", RERUN)
    if config is not None:
        other = "a run of another config than the folder's config.toml (or the options given): {}"
        todo = f"restore the config.toml it was run with, or {RERUN}"
        if int(z["seed"]) != run_seed(config, have[0], have[1], int(z["run"])):
            raise BadFile(path, other.format(f"its world seed {int(z['seed'])} is not this config's"), todo)
        if "config_sha256" in z and str(z["config_sha256"]) != config_sha256(config):
            raise BadFile(path, other.format("the tree it records differs"), todo)
    return z


def arena_name(a: str) -> str:
    """An arena's name: the name itself, or an .arena file's stem."""
    return Path(a).stem if a.endswith(".arena") else a


def run_seed(config: Config, arena: str, method: str, run: int) -> int:
    """The world seed of one run: from the config's seed, the arena, the method and the run index."""
    key = [config.seed, *(ord(c) for c in arena), 0, *(ord(c) for c in method), 0, run]
    return int(np.random.SeedSequence(key).generate_state(1, dtype=np.uint64)[0] >> 1)


def phase1_dir(out: Path, arena: str) -> Path:
    """The phase-1 folder of an arena in a reproduction."""
    return Path(out) / "phase1" / arena_name(arena)


def result_path(out: Path, arena: str, method: str, run: int) -> Path:
    """The run file of one (arena, method, run) of a reproduction."""
    return Path(out) / "runs" / arena_name(arena) / method / f"run{run:02d}.npz"


def result_paths(config: Config, out: Path) -> list[Path]:
    """The result file of every (arena, method, run) of a reproduction, in the report's order."""
    return [result_path(out, a, m, r) for a in config.experiment.arenas for m in methods_in(config, a)
            for r in range(config.experiment.runs)]


def is_reference(method: str) -> bool:
    """Whether a method learns nothing and reads nothing of phase 1, the discretisation or phase 2's parameters
    (evite.methods.Traits.reference: Braitenberg, random actions): its runs depend only on what
    ``one_run.reference_key`` hashes, so readings that agree on it share them."""
    return resolve(method).traits.reference


def phase1_on_target(method: str) -> bool:
    """Whether a method's phase 1 runs on the target arena (evite.methods.Traits.phase1_on_target: evite_local)."""
    return resolve(method).traits.phase1_on_target


def methods_in(config: Config, arena: str) -> tuple:
    """The methods run in an arena: one whose phase 1 runs on the target arena is not run where phase 1 ran (there
    evite_local is EvITE itself)."""
    same = arena_name(arena) == arena_name(config.phase1.arena)
    return tuple(m for m in config.experiment.methods if not (same and phase1_on_target(m)))


def phase1_runs(config: Config, root: Path) -> dict:
    """Every phase-1 run the reproduction needs, {(arena, run): (directory, config)}: on the phase-1 arena, and on
    each target arena for a method whose phase 1 runs there (evite_local); run is None when every run shares one phase 1
    (``experiment.phase1_runs = "shared"``), otherwise each run has its own, seeded from the run."""
    arenas_needed = [config.phase1.arena]
    if any(phase1_on_target(m) for m in config.experiment.methods):
        arenas_needed += [a for a in config.experiment.arenas if arena_name(a) != arena_name(config.phase1.arena)]
    out = {}
    for a in arenas_needed:
        c = config.with_values({"phase1.arena": a})
        if config.experiment.phase1_runs == "shared":
            out[(arena_name(a), None)] = (phase1_dir(root, a), c)
            continue
        for r in range(config.experiment.runs):
            seed = run_seed(config, arena_name(a), "phase1", r)
            out[(arena_name(a), r)] = (phase1_dir(root, a) / f"run{r:02d}", c.with_values({"seed": seed}))
    return out
