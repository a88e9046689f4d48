"""Phase 2 (SPEC §5): the EvITE controller, initialised from an archive (EvITE) or empty (IM),
exploring an arena; and the binary's counterpart, a table file run in the simulator."""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from evite import _core
from evite.io import write_bytes

_CONTROLLER = _core.defaults()["controller"]


@dataclass(frozen=True)
class PhaseTwoParams:
    """The controller's parameters (SPEC §5).

    Attributes:
        lam: λ, the window of next states kept per (state, action) pair.
        mu: μ, the visits of a state whose actions the exploratory mode counts.
        alpha: weight of the leaving term in the curious score (the paper gives none).
        curious_probability: probability of the curious mode once out of babbling.
        babble_threshold: the threshold of the babbling test; 0 means λ.
        sample_tries: motor draws inside the cluster's box before taking its centre.
        babble_test: when a state babbles: ``all_below`` (every |Z(i, j)| below the
            threshold), ``some_untried`` (some |Z(i, j)| = 0) or ``sum_below`` (Σ_j |Z(i, j)|
            below the threshold).
        motor_vector: ``redraw`` (a new decision and motor vector every step) or ``hold``
            (both kept while the state stays).
    """

    lam: int = 500
    mu: int = 60
    alpha: float = 0.5
    curious_probability: float = 0.95
    babble_threshold: int = 0
    sample_tries: int = 16
    babble_test: str = _CONTROLLER["babble_test"]
    motor_vector: str = _CONTROLLER["motor_vector"]

    def __post_init__(self):
        if not (1 <= self.lam <= _core.Controller.MAX_LAMBDA):
            raise ValueError(f"lam must be in [1, {_core.Controller.MAX_LAMBDA}], got {self.lam}")
        if not (1 <= self.mu <= _core.Controller.MAX_MU):
            raise ValueError(f"mu must be in [1, {_core.Controller.MAX_MU}], got {self.mu}")
        if not (0.0 <= self.alpha <= 1.0):
            raise ValueError(f"alpha must be in [0, 1], got {self.alpha}")
        if not (0.0 <= self.curious_probability <= 1.0):
            raise ValueError(f"curious_probability must be in [0, 1], got {self.curious_probability}")
        for name in ("babble_test", "motor_vector"):
            accepted = _core.OPTIONS[name]
            if getattr(self, name) not in accepted:
                raise ValueError(f"{name} must be one of {', '.join(accepted)}, got {getattr(self, name)!r}")
        most = self.lam * _core.Controller.MAX_ACTION_CLUSTERS if self.babble_test == "sum_below" else self.lam
        if not (0 <= self.babble_threshold <= most):
            raise ValueError(f"babble_threshold must be in [0, {most}] for babble_test {self.babble_test!r}, "
                             f"got {self.babble_threshold}")

    def to_dict(self) -> dict:
        return asdict(self)


def make_controller(disc, params: PhaseTwoParams, *, run_seed: int) -> _core.Controller:
    """An EvITE controller over a discretisation, with empty tables (the IM start).

    Its generator is seeded with ``_core.controller_seed(run_seed)``, as the
    standalone binary does, the world taking ``run_seed`` itself.
    """
    # a discretisation without a sensor space (made by hand) is in raw units
    space = {k: getattr(disc, k, _CONTROLLER[k]) for k in ("sensor_space", "ir_table")}
    return _core.Controller(
        disc.sensor_centres, disc.motor_centres, disc.box_lo, disc.box_hi,
        lam=params.lam, mu=params.mu, babble_threshold=params.babble_threshold, sample_tries=params.sample_tries,
        alpha=params.alpha, curious_probability=params.curious_probability, babble_test=params.babble_test,
        motor_vector=params.motor_vector,
        epsilon_sensor=disc.eps_sensor, epsilon_motor=disc.eps_motor, seed=_core.controller_seed(run_seed), **space,
    )


def fill_from_archive(controller: _core.Controller, sensors: np.ndarray, motors: np.ndarray) -> None:
    """EvITE's initialisation: every trajectory of K (M, E, T, 8) / (M, E, T, 2) fills the tables.

    Trajectories are taken genome by genome, epoch by epoch; no transition links two of them.
    """
    if sensors.ndim != 4 or sensors.shape[-1] != 8 or motors.shape != sensors.shape[:-1] + (2,):
        raise ValueError(f"archive trajectories must be (M, E, T, 8) and (M, E, T, 2), got {sensors.shape} and {motors.shape}")
    for g in range(sensors.shape[0]):
        for e in range(sensors.shape[1]):
            controller.learn_trajectory(sensors[g, e], motors[g, e])


def method_controller(method: str, phase1: str | os.PathLike, disc, params: PhaseTwoParams, *, run_seed: int):
    """The controller of a method at the start of a run, from a phase-1 run directory.

    ``curiosity``: the best network of phase 1's last generation; ``im``: the
    EvITE controller over ``disc`` with empty tables; ``evite``: the same,
    filled from phase 1's archive K.
    """
    from evite.evolution.archive import load_archive
    from evite.evolution.run import load_best

    phase1 = Path(phase1)
    if method == "curiosity":
        return _core.NeuralController(load_best(phase1 / "best.npz")[0][0])
    if method not in ("im", "evite"):
        raise ValueError(f"unknown method '{method}': choose curiosity, im or evite")
    controller = make_controller(disc, params, run_seed=run_seed)
    if method == "evite":
        k = load_archive(phase1 / "archive.npz")
        fill_from_archive(controller, k.sensors, k.motors)
    return controller


def run_controller(arena: _core.Arena, controller, *, epochs: int, steps: int, seed: int, snapshot_epoch: int = 0) -> dict:
    """E epochs × T steps of one robot in C++ (EvITE / IM controller or a network); see ``_core.simulate``."""
    return _core.simulate(arena, controller, epochs=epochs, steps=steps, seed=seed, snapshot_epoch=snapshot_epoch)


def write_table_file(controller: _core.Controller, path: str | os.PathLike) -> Path:
    """The controller's discretisation and tables as a table file (docs/table-format.md), written atomically."""
    return write_bytes(path, controller.to_table_bytes())


def load_table_file(path: str | os.PathLike, *, run_seed: int) -> _core.Controller:
    """A controller from a table file, seeded as the standalone binary seeds it.

    Raises:
        FileNotFoundError: no such file.
        ValueError: the file is refused, naming it and the reason.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such table file")
    try:
        return _core.Controller.from_table_bytes(path.read_bytes(), seed=_core.controller_seed(run_seed))
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None


def run_table_file(table: str | os.PathLike, arena: _core.Arena, *, epochs: int, steps: int, seed: int) -> dict:
    """What ``evite-controller sim --table FILE --arena A --epochs E --steps T --seed S`` computes."""
    return run_controller(arena, load_table_file(table, run_seed=seed), epochs=epochs, steps=steps, seed=seed)
