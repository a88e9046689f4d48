"""Where a reproduction's pieces live and how each of its runs is seeded: the phase-1 folders, the run files and
their format, the methods an arena runs. The reproduction writes them (``reproduce``) and the replay reads them
(``replay``); neither imports the other for it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evite.params import Config


#: the format a run file (runs/ARENA/METHOD/runNN.npz) names itself by
RESULT_FORMAT = "evite-run-1"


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


def methods_in(config: Config, arena: str) -> tuple:
    """The methods run in an arena: evite_local is EvITE itself where phase 1 ran."""
    same = arena_name(arena) == arena_name(config.phase1.arena)
    return tuple(m for m in config.experiment.methods if not (m == "evite_local" and same))


def phase1_runs(config: Config, root: Path) -> dict:
    """Every phase-1 run the reproduction needs, {(arena, run): (directory, config)}: on the phase-1 arena, and on
    each target arena for evite_local; run is None when every run shares one phase 1
    (``experiment.phase1_runs = "shared"``), otherwise each run has its own, seeded from the run."""
    arenas_needed = [config.phase1.arena]
    if "evite_local" in config.experiment.methods:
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
