"""The curiosity fitness (the paper's §3.1, Eq. 2 and ref [3]).

A sensori-motor state is the pair (sensor ε-cluster, motor ε-cluster). Sensor
vectors are clustered in a sensor space (``raw`` IR values, ``distance``:
linear in the distance the IR table's curve gives, or ``log``; see
``_core.sensor_transform``). By default the clusters live for the whole evolution run and grow as trajectories are
scored, always in genome order, so a run's fitness values depend only on its seed; with ``clusters="genome"`` each
genome's trajectories are clustered afresh, by themselves.
The ε-assignment runs in C++ (``evite._core``).
"""

from __future__ import annotations

import numpy as np

from evite import _core
from evite.params import Phase1Params, absent_values

_SCORE = _core.defaults()["score"]
#: whose ε-clusters a genome's entropy counts (phase1.clusters)
CLUSTERS = ("run", "genome")
_PHASE1 = Phase1Params()


def entropy(sensor_labels, motor_labels) -> float:
    """Entropy, in nats, of the (sensor label, motor label) pairs of a stream.

    Args:
        sensor_labels: (n,) integer cluster labels.
        motor_labels: (n,) integer cluster labels.
    """
    return float(_core.sensorimotor_entropy(np.asarray(sensor_labels, np.int32), np.asarray(motor_labels, np.int32)))


def epsilon_count(vectors: np.ndarray, epsilon: float) -> int:
    """Number of ε-clusters of the vectors taken in row order (fresh clusters): the n_s or n_a of an archive."""
    v = np.ascontiguousarray(vectors, dtype=np.float32)
    clusters = _core.EpsilonClusters(v.shape[1], float(epsilon))
    clusters.assign(v)
    return len(clusters)


#: the scoring options of a fitness state saved before they were saved with it: what it was scored with then,
#: the values of their fields before those existed
SAVED_BEFORE = {name.split(".")[1]: v for name, v in
                absent_values(["clusters.sensor_space", "sim.ir_table", "phase1.entropy"]).items()}


def _check_batch(sensors: np.ndarray, motors: np.ndarray) -> None:
    """Refuses trajectories that are not sensors (N, E, T, 8) and motors (N, E, T, 2), in the core's words."""
    s, m = np.shape(sensors), np.shape(motors)
    shape = lambda t: "(" + ", ".join(str(x) for x in t) + ")"  # noqa: E731
    if len(s) != 4 or s[3] != _core.NUM_IR:
        raise ValueError(f"sensors must have shape (N, E, T, {_core.NUM_IR}), got {shape(s)}")
    if tuple(m) != (*s[:3], _core.Controller.MOTOR_DIM):
        raise ValueError(f"motors must have shape {shape((*s[:3], _core.Controller.MOTOR_DIM))}, got {shape(m)}")


class SensorimotorFitness:
    """Run-long ε-clusters of sensor and motor vectors, and the entropy fitness.

    Args:
        eps_sensor: sensor ε, in the units of the sensor space.
        eps_motor: motor ε, steps/s.
        sensor_space: the space the sensor vectors are clustered in (``_core.OPTIONS["sensor_space"]``).
        ir_table: the IR table whose curve the ``distance`` space inverts (the rollouts' table).
        entropy: what an epoch's entropy is taken over: ``pairs`` of (sensor, motor) clusters,
            ``sensor`` clusters alone (the paper's §3.1 text), or ``sum`` of both entropies.
        clusters: ``run``, the clusters grow over every genome scored; ``genome``, each genome's are its own,
            made from its trajectories alone (then n_s and n_a are the largest counts of the last generation).
    """

    def __init__(self, *, eps_sensor: float, eps_motor: float, sensor_space: str = _SCORE["sensor_space"],
                 ir_table: str = _SCORE["ir_table"], entropy: str = _SCORE["entropy"],
                 clusters: str = _PHASE1.clusters):
        if clusters not in CLUSTERS:
            raise ValueError(f"clusters must be one of {', '.join(CLUSTERS)}, got {clusters!r}")
        self.sensor_clusters = _core.EpsilonClusters(_core.NUM_IR, float(eps_sensor))
        self.motor_clusters = _core.EpsilonClusters(_core.Controller.MOTOR_DIM, float(eps_motor))
        self.clusters = clusters
        self._own_counts = (0, 0)  # the largest per-genome counts of the last generation (clusters="genome")
        self.options = {"sensor_space": sensor_space, "ir_table": ir_table, "entropy": entropy}
        # refuse a bad name now rather than at the first score
        _core.sensor_transform(np.zeros((0, _core.NUM_IR), np.float32), space=sensor_space, ir_table=ir_table)
        _core.phase1_entropy(np.zeros(0, np.int32), np.zeros(0, np.int32), entropy=entropy)

    @property
    def n_s(self) -> int:
        """Sensor clusters so far (clusters="genome": the most one genome of the last generation made)."""
        return self._own_counts[0] if self.clusters == "genome" else self.sensor_clusters.size

    @property
    def n_a(self) -> int:
        """Motor clusters so far (clusters="genome": the most one genome of the last generation made)."""
        return self._own_counts[1] if self.clusters == "genome" else self.motor_clusters.size

    def score(self, sensors: np.ndarray, motors: np.ndarray) -> np.ndarray:
        """Fitness (N,) in nats of trajectories sensors (N, E, T, 8) and motors (N, E, T, 2).

        Every vector is ε-assigned in genome, epoch, step order (which may add
        clusters); a genome's fitness is the mean over its E epochs of the
        entropy of that epoch's sensori-motor states (as ``entropy`` says).
        With clusters="genome", each genome's vectors are assigned to clusters of its own, made afresh.
        """
        if self.clusters == "run":
            return _core.score_trajectories(sensors, motors, self.sensor_clusters, self.motor_clusters,
                                            **self.options)["fitness"]
        _check_batch(sensors, motors)  # the whole batch's shapes, before it is cut genome by genome
        out, counts = np.empty(len(sensors)), []
        for k in range(len(sensors)):
            sc = _core.EpsilonClusters(_core.NUM_IR, self.sensor_clusters.epsilon)
            mc = _core.EpsilonClusters(_core.Controller.MOTOR_DIM, self.motor_clusters.epsilon)
            out[k] = _core.score_trajectories(sensors[k:k + 1], motors[k:k + 1], sc, mc, **self.options)["fitness"][0]
            counts.append((sc.size, mc.size))
        self._own_counts = tuple(int(x) for x in np.max(counts, axis=0)) if counts else (0, 0)
        return out

    #: what its fitness measures, and the unit (the log's and the plot's)
    MEASURE = ("sensori-motor entropy", "nats")

    def score_rollouts(self, rollouts) -> np.ndarray:
        """:meth:`score` of an :class:`evite.executors.Rollouts` (a phase-1 fitness:
        evite.evolution.fitnesses)."""
        return self.score(rollouts.sensors, rollouts.motors)

    def state(self) -> dict[str, np.ndarray]:
        """The clusters as arrays (for a checkpoint)."""
        return {
            "sensor_centres": self.sensor_clusters.centres,
            "motor_centres": self.motor_clusters.centres,
            "eps": np.array([self.sensor_clusters.epsilon, self.motor_clusters.epsilon]),
            "clusters": np.array(self.clusters), "own_counts": np.array(self._own_counts, dtype=np.int64),
            **{k: np.array(v) for k, v in self.options.items()},
        }

    @classmethod
    def from_state(cls, state: dict[str, np.ndarray]) -> "SensorimotorFitness":
        """Restores the clusters saved by state()."""
        eps = np.asarray(state["eps"], dtype=float)
        # a state saved before the options existed was scored as they were then
        options = {k: str(state[k]) if k in state else v for k, v in SAVED_BEFORE.items()}
        f = cls(eps_sensor=eps[0], eps_motor=eps[1], clusters=str(state.get("clusters", "run")), **options)
        if "own_counts" in state:
            f._own_counts = tuple(int(x) for x in np.asarray(state["own_counts"]))
        f.sensor_clusters = _core.EpsilonClusters.from_centres(np.asarray(state["sensor_centres"], np.float32), eps[0])
        f.motor_clusters = _core.EpsilonClusters.from_centres(np.asarray(state["motor_centres"], np.float32), eps[1])
        return f
