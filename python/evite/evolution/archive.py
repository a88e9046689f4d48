"""The archive K (the paper's §3.1): trajectories of the best genomes (the ES's parents) of a run's last
generation, each re-run for several epochs, ready for phase 2. Stored as one
``.npz`` read without pickle."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from evite import _core
from evite.outputs import atomic_path

ARCHIVE_FORMAT = "evite-archive-1"


@dataclasses.dataclass
class Archive:
    """Trajectories of M genomes over E epochs of T steps.

    Attributes:
        sensors: (M, E, T, 8) raw IR values, float32.
        motors: (M, E, T, 2) commanded wheel speeds, steps/s, float32.
        collisions: (M, E) steps in contact with a wall.
        genomes: (M, 112) float32, the networks that made them.
        fitness: (M,) their fitness in the run, nats.
        seeds: (M,) uint64, the world seed of each genome's re-run.
        eps_sensor: sensor ε of the run, in the units of its sensor space.
        eps_motor: motor ε of the run, steps/s.
        n_s: sensor ε-clusters of K alone (fresh clusters, vectors in order).
        n_a: motor ε-clusters of K alone.
        arena: the arena name or path of the run.
        sensor_space: the space the run clustered sensor vectors in (n_s is counted there).
        ir_table: the IR lookup table of the run's worlds.
    """

    sensors: np.ndarray
    motors: np.ndarray
    collisions: np.ndarray
    genomes: np.ndarray
    fitness: np.ndarray
    seeds: np.ndarray
    eps_sensor: float
    eps_motor: float
    n_s: int
    n_a: int
    arena: str
    sensor_space: str
    ir_table: str

    @property
    def sensor_vectors(self) -> np.ndarray:
        """All sensor vectors of K, (M·E·T, 8), genome-major then epoch then step."""
        return self.sensors.reshape(-1, self.sensors.shape[-1])

    @property
    def motor_vectors(self) -> np.ndarray:
        """All motor vectors of K, (M·E·T, 2), same order as sensor_vectors."""
        return self.motors.reshape(-1, self.motors.shape[-1])

    def save(self, path: Path) -> None:
        """Writes the archive atomically (tmp file, then rename)."""
        with atomic_path(path) as tmp, open(tmp, "wb") as f:
            np.savez(
                f,
                format=np.array(ARCHIVE_FORMAT),
                sensors=self.sensors.astype(np.float32),
                motors=self.motors.astype(np.float32),
                collisions=self.collisions.astype(np.int64),
                genomes=self.genomes.astype(np.float32),
                fitness=self.fitness.astype(np.float64),
                seeds=self.seeds.astype(np.uint64),
                eps=np.array([self.eps_sensor, self.eps_motor]),
                n_clusters=np.array([self.n_s, self.n_a]),
                arena=np.array(self.arena),
                sensor_space=np.array(self.sensor_space),
                ir_table=np.array(self.ir_table),
            )


def load_archive(path) -> Archive:
    """Reads an archive K written by the evolution run.

    Raises:
        FileNotFoundError: no such file.
        ValueError: not an archive, a missing key or inconsistent shapes (named).
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such archive")
    try:
        z = np.load(path, allow_pickle=False)
    except (ValueError, OSError) as e:
        raise ValueError(f"{path}: not an .npz archive: {e}") from None
    with z:
        need = ("format", "sensors", "motors", "collisions", "genomes", "fitness", "seeds", "eps", "n_clusters", "arena")
        missing = [k for k in need if k not in z.files]
        if missing:
            raise ValueError(f"{path}: not an evite archive, missing key(s) {', '.join(missing)}")
        if str(z["format"]) != ARCHIVE_FORMAT:
            raise ValueError(f"{path}: archive format '{z['format']}', expected '{ARCHIVE_FORMAT}'")
        s, m = z["sensors"], z["motors"]
        if s.ndim != 4 or s.shape[3] != _core.NUM_IR:
            raise ValueError(f"{path}: key 'sensors' must have shape (M, E, T, {_core.NUM_IR}), got {s.shape}")
        if m.shape != s.shape[:3] + (_core.Controller.MOTOR_DIM,):
            raise ValueError(f"{path}: key 'motors' must have shape {s.shape[:3] + (_core.Controller.MOTOR_DIM,)}, "
                             f"got {m.shape}")
        g = z["genomes"]
        if g.shape[0] != s.shape[0] or z["fitness"].shape != (s.shape[0],) or z["seeds"].shape != (s.shape[0],):
            raise ValueError(f"{path}: keys 'genomes', 'fitness', 'seeds' must have {s.shape[0]} rows")
        eps, n = z["eps"], z["n_clusters"]
        return Archive(
            sensors=s, motors=m, collisions=z["collisions"], genomes=g, fitness=z["fitness"], seeds=z["seeds"],
            eps_sensor=float(eps[0]), eps_motor=float(eps[1]), n_s=int(n[0]), n_a=int(n[1]), arena=str(z["arena"]),
            # archives written before the sensor spaces clustered raw values
            sensor_space=str(z["sensor_space"]) if "sensor_space" in z.files else "raw",
            ir_table=str(z["ir_table"]) if "ir_table" in z.files else "webots2022",
        )
