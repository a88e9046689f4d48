"""The EvITE controller as the experiment's methods start it (the paper's §3.2–3.3): over a discretisation, its
tables empty (IM) or filled from phase 1's archive K (EvITE)."""

from __future__ import annotations

import numpy as np

from evite import _core
from evite.params import DISCRETISATION_FIELDS, Phase2Params, cpp_values

_CONTROLLER = _core.defaults()["controller"]


def make_controller(disc, params: Phase2Params, *, run_seed: int) -> _core.Controller:
    """An EvITE controller over a discretisation, with empty tables (the IM start).

    Its generator is seeded with ``_core.controller_seed(run_seed)``, as the
    standalone binary does, the world taking ``run_seed`` itself.
    """
    # every parameter of phase 2, and what the discretisation gives (one made by hand without a sensor space: raw)
    given = {k: getattr(disc, k, _CONTROLLER[k]) for k in DISCRETISATION_FIELDS}
    return _core.Controller(disc.sensor_centres, disc.motor_centres, disc.box_lo, disc.box_hi,
                            seed=_core.controller_seed(run_seed), **cpp_values(params, "controller"), **given)


def fill_from_archive(controller: _core.Controller, sensors: np.ndarray, motors: np.ndarray) -> None:
    """EvITE's initialisation: every trajectory of K (M, E, T, 8) / (M, E, T, 2) fills the tables.

    Trajectories are taken genome by genome, epoch by epoch; no transition links two of them.
    """
    motor_shape = sensors.shape[:-1] + (_core.Controller.MOTOR_DIM,)
    if sensors.ndim != 4 or sensors.shape[-1] != _core.NUM_IR or motors.shape != motor_shape:
        raise ValueError(f"archive trajectories must be (M, E, T, {_core.NUM_IR}) and (M, E, T, "
                         f"{_core.Controller.MOTOR_DIM}), got {sensors.shape} and {motors.shape}")
    for g in range(sensors.shape[0]):
        for e in range(sensors.shape[1]):
            controller.learn_trajectory(sensors[g, e], motors[g, e])
