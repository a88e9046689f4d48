"""The trajectories EvITE's tables are filled from (``phase2.prior``; docs/experiment.md, "The prior").

``curiosity`` is the paper's: phase 1's archive K, the best genomes re-run. ``braitenberg`` and ``random`` put
another robot in K's place, with nothing learned: as many trajectories as K holds (``phase1.parents`` robots of
``phase1.archive_epochs`` epochs, from the phase-1 arena's start pose, in the phase-1 run's world), of the
Braitenberg avoider or of random wheel speeds. Each robot's world is seeded from the phase-1 run's seed on a stream
of its own, so a phase 1 has one prior of each kind, whatever run reads it. The discretisation stays K's: the
prior changes what the tables hold, not the states and actions they are over.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.evolution.archive import REWRITE, load_archive
from evite.evolution.run import world_seeds
from evite.params import PRIORS, cpp_values, read_folder_config

#: the world-seed stream of the priors' robots (phase 1 uses 0 for its evaluations and 1 for K's re-runs)
STREAM_PRIOR = 2


def prior_trajectories(phase1_dir, prior: str) -> tuple[np.ndarray, np.ndarray]:
    """The sensors (M, E, T, 8) and motors (M, E, T, 2) a prior fills EvITE's tables with, for the phase-1 run in
    ``phase1_dir`` (its ``archive.npz`` and ``config.toml``)."""
    if prior not in PRIORS:
        raise ValueError(f"unknown prior '{prior}': choose {', '.join(PRIORS)}")
    phase1_dir = Path(phase1_dir)
    if prior == "curiosity":
        k = load_archive(phase1_dir / "archive.npz")
        return k.sensors, k.motors
    config = read_folder_config(phase1_dir / "config.toml", todo=REWRITE)
    arena = arenas.load(config.phase1.arena)
    sensors, motors = [], []
    for seed in world_seeds(config.seed, STREAM_PRIOR, 0, config.phase1.parents):
        robot = (_core.BraitenbergController() if prior == "braitenberg"
                 else _core.RandomController(seed=_core.controller_seed(int(seed))))
        r = _core.simulate(arena, robot, epochs=config.phase1.archive_epochs, steps=config.sim.steps, seed=int(seed),
                           record=True, **cpp_values(config.sim, "world"))
        sensors.append(r["sensors"])
        motors.append(r["motors"])
    return np.stack(sensors).astype(np.float32), np.stack(motors).astype(np.float32)
