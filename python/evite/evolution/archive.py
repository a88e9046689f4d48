"""The archive K (the paper's §3.1): trajectories of the best genomes (the ES's parents) of a run's last
generation, each re-run for several epochs, ready for phase 2. Stored as one
``.npz`` read without pickle."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import numpy as np

from evite import _core
from evite.outputs import write_bytes
from evite.readback import Array, BadFile, read_npz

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
        write_bytes(path, self.to_bytes())

    def to_bytes(self) -> bytes:
        """The archive's file, an uncompressed .npz."""
        buf = io.BytesIO()
        np.savez(
            buf,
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
        return buf.getvalue()


#: what each key of an archive holds: M genomes, E epochs of T steps
ARCHIVE_KEYS = {
    "sensors": Array("float32", ("M", "E", "T", _core.NUM_IR)),
    "motors": Array("float32", ("M", "E", "T", _core.Controller.MOTOR_DIM)),
    "collisions": Array("int", ("M", "E")),
    "genomes": Array("float32", ("M", _core.GENOME_SIZE)),
    "fitness": Array("float", ("M",)),
    "seeds": Array("uint64", ("M",)),
    "eps": Array("float", (2,)),
    "n_clusters": Array("int", (2,)),
    "arena": Array("text"),
    "sensor_space": Array("text"),
    "ir_table": Array("text"),
}
#: what to do about a bad archive or best.npz: phase 1 writes both again from its checkpoint
REWRITE = "remove it and resume (--resume re-runs the archive from checkpoint.npz), or start over with --force"


def load_archive(path, *, config=None) -> Archive:
    """Reads an archive K written by the evolution run, every key checked (evite.readback); with ``config``, also
    that the archive is of that config's phase 1: its sizes (phase1.parents, phase1.archive_epochs), ε, arena,
    sensor space and IR table (its steps per epoch are phase 1's, which phase 2 may change).

    Raises:
        FileNotFoundError: no such file.
        evite.readback.BadFile: not an archive, a newer format, a missing key, a bad dtype or shape, or the
            archive of another config (each named).
    """
    path = Path(path)
    if not path.is_file() and not path.is_dir():
        raise FileNotFoundError(f"{path}: no such archive")
    sizes = {} if config is None else {"M": config.phase1.parents, "E": config.phase1.archive_epochs}
    # archives written before the sensor spaces clustered raw values
    z = read_npz(path, ARCHIVE_KEYS, kind="an evite archive", todo=REWRITE, fmt=ARCHIVE_FORMAT, sizes=sizes,
                 optional=("sensor_space", "ir_table"))
    eps, n = z["eps"], z["n_clusters"]
    archive = Archive(
        sensors=z["sensors"], motors=z["motors"], collisions=z["collisions"], genomes=z["genomes"],
        fitness=z["fitness"], seeds=z["seeds"], eps_sensor=float(eps[0]), eps_motor=float(eps[1]), n_s=int(n[0]),
        n_a=int(n[1]), arena=str(z["arena"]), sensor_space=str(z.get("sensor_space", "raw")),
        ir_table=str(z.get("ir_table", "webots2022")),
    )
    if config is not None:
        recorded = {"phase1.arena": archive.arena, "clusters.eps_sensor": archive.eps_sensor,
                    "clusters.eps_motor": archive.eps_motor, "clusters.sensor_space": archive.sensor_space,
                    "sim.ir_table": archive.ir_table}
        for k, v in recorded.items():
            if v != config.get(k):
                raise BadFile(path, f"the archive of another phase 1: it records {k} = {v!r}, the config has "
                                    f"{config.get(k)!r}", REWRITE)
    return archive
