"""Phase 2's discretisation (the paper's §3.2; docs/model.md): k-means over the archive's sensor and motor vectors.

k is the number of ε-clusters of those vectors (n_s, n_a); P restarts of
k-means, the lowest distortion kept. Sensor vectors are clustered in a sensor
space (``raw``, ``distance`` or ``log``; ``_core.sensor_transform``) and the
centres are stored in it: the controller transforms each raw reading into
the same space before its lookup.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from evite import _core
from evite.evolution.archive import load_archive
from evite.evolution.fitness import epsilon_count
from evite.executors import LocalExecutor
from evite.outputs import atomic_path
from evite.params import absent_values
from evite.progress import bar
from evite.readback import Array, BadFile, read_npz
from evite.tables import sampling_boxes
from evite.target import parse_target
from evite.testpoints import reach

_SCORE = _core.defaults()["score"]

@dataclass(frozen=True)
class Discretisation:
    """Cluster centres and what produced them.

    Attributes:
        sensor_centres: (n_s, 8) float32, in the sensor space (raw IR units for ``raw``).
        motor_centres: (n_a, 2) float32, steps/s.
        box_lo, box_hi: (n_a, 2) float32: the bounding box of each motor cluster's members.
        n_s, n_a: number of ε-clusters of the sensor and motor vectors (= k of each k-means).
        eps_sensor, eps_motor: the ε used.
        sensor_distortion, motor_distortion: within-cluster sum of squares of the kept restart.
        sensor_restart_distortions, motor_restart_distortions: (P,) every restart's distortion.
        sensor_space: the space of the sensor centres.
        ir_table: the IR table whose curve the ``distance`` space inverts.
    """

    sensor_centres: np.ndarray
    motor_centres: np.ndarray
    box_lo: np.ndarray
    box_hi: np.ndarray
    n_s: int
    n_a: int
    eps_sensor: float
    eps_motor: float
    sensor_distortion: float
    motor_distortion: float
    sensor_restart_distortions: np.ndarray = field(repr=False)
    motor_restart_distortions: np.ndarray = field(repr=False)
    sensor_space: str = _SCORE["sensor_space"]
    ir_table: str = _SCORE["ir_table"]


#: the values of a discretisation file's fields added after files were written without them: their config
#: fields' values before those existed
WRITTEN_BEFORE = {name.split(".")[1]: v for name, v in absent_values(["clusters.sensor_space", "sim.ir_table"]).items()}


def best_kmeans(vectors: np.ndarray, k: int, *, restarts: int, seed: int,
                progress: str | None = None, executor=None,
                point: str | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P independent k-means runs (k-means++ starts), the lowest distortion kept (ties: the earlier restart).

    The runs use one thread each, so that the result is the same bytes for any
    thread count, core count, executor and worker count. ``progress`` names
    a bar on stderr that counts the restarts (none if None). ``executor``
    (an :class:`evite.executors.Executor`): where the restarts run,
    side by side on its workers; in this process if None. Its workers must be
    processes (``Executor.apart``): each restart limits its process's thread
    pools to one thread while it runs, which would reach a restart beside it
    in another thread. ``point``: the test points :mod:`evite.testpoints` names ``POINT:R`` (R restarts done).

    Returns:
        (centres (k, d) float32, labels (n,) int32, distortions (P,) of every restart).
    """
    seeds = np.random.SeedSequence(seed).generate_state(restarts)
    vectors = np.ascontiguousarray(vectors)
    tasks = [(vectors, k, r, int(s)) for r, s in enumerate(seeds)]
    runs = {}
    with bar(progress or "", restarts, unit="restart", enabled=bool(progress)) as b:
        for r, inertia, centres, labels in (executor or LocalExecutor()).map_unordered(kmeans_restart, tasks):
            runs[r] = (inertia, centres, labels)
            b.update(1)
            if point:
                reach(f"{point}:{len(runs)}")
    distortions = np.array([runs[r][0] for r in range(restarts)], dtype=float)
    best = min(range(restarts), key=lambda r: (runs[r][0], r))
    return runs[best][1], runs[best][2], distortions


def kmeans_restart(task) -> tuple[int, float, np.ndarray, np.ndarray]:
    """One restart of :func:`best_kmeans` (a task: vectors, k, its index, its seed), on one thread: (its index,
    distortion, centres (k, d) float32, labels (n,) int32)."""
    from sklearn.cluster import KMeans  # imported here: scikit-learn takes about 2 s

    vectors, k, r, seed = task
    # one thread (OpenMP and BLAS): scikit-learn's Lloyd iterations sum the
    # centres per thread chunk, so their float rounding, and then the labels,
    # would depend on the thread count (docs/reliability.md)
    with threadpool_limits(limits=1):
        km = KMeans(n_clusters=k, n_init=1, init="k-means++", random_state=seed).fit(vectors)
    return r, float(km.inertia_), km.cluster_centers_.astype(np.float32), km.labels_.astype(np.int32)


def _check(name: str, a: np.ndarray, dim: int) -> np.ndarray:
    a = np.asarray(a)
    if a.ndim != 2 or a.shape[1] != dim:
        raise ValueError(f"{name} must have shape (n, {dim}), got {a.shape}")
    if a.shape[0] == 0:
        raise ValueError(f"{name} is empty")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} has non-finite values")
    return np.ascontiguousarray(a, dtype=np.float32)


def discretise(sensors: np.ndarray, motors: np.ndarray, *, eps_sensor: float, eps_motor: float,
               restarts: int, seed: int, max_sensor_clusters: int | None = None,
               max_motor_clusters: int | None = None, sensor_space: str = _SCORE["sensor_space"],
               ir_table: str = _SCORE["ir_table"], target=None, kmeans_input: str | None = None,
               progress: bool = False, executor=None, point: str | None = None) -> Discretisation:
    """Discretises sensor vectors (n, 8) and motor vectors (n, 2) as the paper's §3.2 does.

    Args:
        sensors: raw IR vectors of the archive, (n, 8).
        motors: wheel-speed vectors of the archive, steps/s, (n, 2).
        eps_sensor, eps_motor: ε of each space, its units; each sets k.
        restarts: P, k-means runs per space.
        seed: seeds every restart.
        max_sensor_clusters, max_motor_clusters: refuse a k above these (the controller's capacities).
        sensor_space: the space the sensor vectors are clustered in, and the centres given in.
        ir_table: the IR table whose curve the ``distance`` space inverts.
        target: an :class:`evite.target.Target` whose rule sets k from the ε-cluster
            counts (capped for a firmware), before the two maxima are checked.
        kmeans_input: what the sensor k-means runs on (``clusters.kmeans_input``): ``vectors`` (every sensor
            vector; also None), ``unique`` (the distinct vectors) or ``eps_centres`` (the ε-cluster centres).
        progress: a bar on stderr per space, counting its restarts (``k-means sensors, k=24``).
        executor: where the restarts run (:func:`best_kmeans`); the same result anywhere.
        point: names the restarts' test points, ``POINT:sensors:R`` and ``POINT:motors:R`` (:mod:`evite.testpoints`).

    Raises:
        ValueError: bad shapes, non-finite values, ε <= 0, restarts < 1, or k above a capacity.
    """
    s = _core.sensor_transform(_check("sensors", sensors, _core.NUM_IR), space=sensor_space, ir_table=ir_table)
    a = _check("motors", motors, _core.Controller.MOTOR_DIM)
    if s.shape[0] != a.shape[0]:
        raise ValueError(f"sensors and motors must have as many rows, got {s.shape[0]} and {a.shape[0]}")
    if not (eps_sensor > 0 and eps_motor > 0):
        raise ValueError(f"eps_sensor and eps_motor must be > 0, got {eps_sensor} and {eps_motor}")
    if restarts < 1:
        raise ValueError(f"restarts must be >= 1, got {restarts}")
    sensor_clusters = _core.EpsilonClusters(_core.NUM_IR, float(eps_sensor))
    sensor_clusters.assign(s)
    n_s, n_a = len(sensor_clusters), epsilon_count(a, eps_motor)
    s_input = kmeans_points(s, kmeans_input, sensor_clusters)
    if target is not None:
        n_s, n_a = target.cluster_counts(n_s, n_a)
    for name, k, cap in (("sensor", n_s, max_sensor_clusters), ("motor", n_a, max_motor_clusters)):
        if cap is not None and k > cap:
            raise ValueError(f"{k} {name} ε-clusters exceed the controller's capacity of {cap}: raise the {name} ε "
                             f"(clusters.eps_{name}: --eps-{name} of evite evolve or evite reproduce) or cap k with "
                             f"--target epuck2")
    ss, sm = np.random.SeedSequence(seed).spawn(2)
    sc, _, sd = best_kmeans(s_input, n_s, restarts=restarts, seed=int(ss.generate_state(1)[0]),
                            progress=f"k-means sensors, k={n_s}" if progress else None, executor=executor,
                            point=point and f"{point}:sensors")
    mc, ml, md = best_kmeans(a, n_a, restarts=restarts, seed=int(sm.generate_state(1)[0]),
                             progress=f"k-means motors, k={n_a}" if progress else None, executor=executor,
                             point=point and f"{point}:motors")
    lo, hi = sampling_boxes(a, ml, mc)
    return Discretisation(sc, mc, lo, hi, n_s, n_a, float(eps_sensor), float(eps_motor), float(sd.min()), float(md.min()), sd, md,
                          sensor_space, ir_table)


def kmeans_points(vectors: np.ndarray, kmeans_input: str | None, clusters) -> np.ndarray:
    """The points the sensor k-means runs on (``clusters.kmeans_input``): the vectors themselves, the distinct
    vectors in their first order, or the centres of their ε-clusters ``clusters``."""
    if kmeans_input in (None, "vectors"):
        return vectors
    if kmeans_input == "unique":
        _, first = np.unique(vectors, axis=0, return_index=True)
        return np.ascontiguousarray(vectors[np.sort(first)])
    if kmeans_input == "eps_centres":
        return np.ascontiguousarray(clusters.centres, dtype=np.float32)
    raise ValueError(f"kmeans_input must be vectors, unique or eps_centres, got {kmeans_input!r}")


def save_discretisation(disc: Discretisation, path: str | os.PathLike) -> Path:
    """Writes a discretisation as one ``.npz`` (no pickle), atomically."""
    fields = {f.name: np.asarray(getattr(disc, f.name)) for f in dataclasses.fields(Discretisation)}
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(f, **fields)
    return Path(path)


#: what each key of a discretisation file holds (the fields of Discretisation)
DISCRETISATION_KEYS = {
    "sensor_centres": Array("float32", ("n_s", _core.NUM_IR)),
    "motor_centres": Array("float32", ("n_a", _core.Controller.MOTOR_DIM)),
    "box_lo": Array("float32", ("n_a", _core.Controller.MOTOR_DIM)),
    "box_hi": Array("float32", ("n_a", _core.Controller.MOTOR_DIM)),
    "n_s": Array("int"), "n_a": Array("int"), "eps_sensor": Array("float"), "eps_motor": Array("float"),
    "sensor_distortion": Array("float"), "motor_distortion": Array("float"),
    "sensor_restart_distortions": Array("float", ("P",)), "motor_restart_distortions": Array("float", ("P",)),
    "sensor_space": Array("text"), "ir_table": Array("text"),
}
#: what to do about a bad discretisation where it is not recomputed at once
RECOMPUTE = "remove it and resume (it is a cache: the resume computes it again)"


def load_discretisation(path: str | os.PathLike, *, config=None) -> Discretisation:
    """Reads what :func:`save_discretisation` wrote, every key checked (evite.readback): the centres finite, each
    box's corners ordered, the counts those of the centres; with ``config``, also that it was made under that
    config (ε, restarts, sensor space and IR table).

    Raises:
        evite.readback.BadFile: unreadable, a missing key, a bad dtype, shape or value, or another config.
    """
    kind = "a discretisation file"
    optional = [f.name for f in dataclasses.fields(Discretisation) if f.default is not dataclasses.MISSING]
    sizes = {"P": config.clusters.restarts} if config is not None else {}
    z = read_npz(path, DISCRETISATION_KEYS, kind=kind, todo=RECOMPUTE, optional=optional, sizes=sizes)
    # written before a field existed: the value files had then (raw IR values, Webots' 2022 table)
    kw = {**WRITTEN_BEFORE, **{k: (v if v.ndim else v.item()) for k, v in z.items()}}
    disc = Discretisation(**kw)
    if (disc.n_s, disc.n_a) != (len(disc.sensor_centres), len(disc.motor_centres)):
        raise BadFile(path, f"records n_s {disc.n_s}, n_a {disc.n_a} for {len(disc.sensor_centres)} sensor and "
                            f"{len(disc.motor_centres)} motor centres", RECOMPUTE)
    if not all(np.isfinite(a).all() for a in (disc.sensor_centres, disc.motor_centres, disc.box_lo, disc.box_hi)):
        raise BadFile(path, "holds a centre or box that is not finite", RECOMPUTE)
    if not (disc.box_lo <= disc.box_hi).all():
        raise BadFile(path, "holds a sampling box whose lower corner is above its upper one", RECOMPUTE)
    if config is not None:
        made = {"clusters.eps_sensor": disc.eps_sensor, "clusters.eps_motor": disc.eps_motor,
                "clusters.sensor_space": disc.sensor_space, "sim.ir_table": disc.ir_table}
        for k, v in made.items():
            if v != config.get(k):
                raise BadFile(path, f"made under another config: it records {k} = {v!r}, the config has "
                                    f"{config.get(k)!r}", RECOMPUTE)
    return disc


def discretisation_key(archive_path, config) -> str:
    """What a discretisation depends on, hashed: the archive's bytes and the tree's fields that k-means reads."""
    h = hashlib.sha256()
    with open(archive_path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    c = config.clusters
    fields = (c.sensor_space, c.eps_sensor, c.eps_motor, c.restarts, c.target, config.seed)
    if c.kmeans_input != "vectors":  # the key of the k-means over every vector stays what it was before the field
        fields += (c.kmeans_input,)
    h.update(repr(fields).encode())
    return h.hexdigest()[:16]


def discretisation_path(phase1_dir, config) -> Path:
    """Where the discretisation of a phase-1 run's archive under a config is cached: ``discretisation-KEY.npz``
    in the phase-1 folder (FileNotFoundError: no archive there)."""
    archive_path = Path(phase1_dir) / "archive.npz"
    if not archive_path.is_file():
        raise FileNotFoundError(f"{archive_path}: no such archive")
    return Path(phase1_dir) / f"discretisation-{discretisation_key(archive_path, config)}.npz"


def ensure_discretisation(phase1_dir, config, *, progress: bool = False,
                          executor=None) -> tuple[Path, Discretisation]:
    """The k-means discretisation of a phase-1 run's archive under a config: computed once and cached in the
    phase-1 folder (:func:`discretisation_path`), its name hashing everything it depends on, so a change of
    restarts, ε or seed never reuses a stale file. ``progress``: the restarts' bars on stderr; ``executor``:
    where the restarts run (this process if None)."""
    archive_path = Path(phase1_dir) / "archive.npz"
    path = discretisation_path(phase1_dir, config)
    if path.exists():
        try:
            return path, load_discretisation(path, config=config)
        except BadFile as e:  # a cache: made again, and said so
            print(f"evite: {e.path}: {e.what}; it is a cache: computing it again", file=sys.stderr)
    k = load_archive(archive_path, config=config)
    c = config.clusters
    disc = discretise(k.sensor_vectors, k.motor_vectors, eps_sensor=c.eps_sensor, eps_motor=c.eps_motor,
                      sensor_space=c.sensor_space, ir_table=k.ir_table, restarts=c.restarts,
                      target=parse_target(c.target), seed=config.seed, kmeans_input=c.kmeans_input,
                      max_sensor_clusters=_core.Controller.MAX_SENSOR_CLUSTERS,
                      max_motor_clusters=_core.Controller.MAX_ACTION_CLUSTERS, progress=progress, executor=executor,
                      point=f"kmeans:{phase1_dir}")
    save_discretisation(disc, path)
    return path, disc
