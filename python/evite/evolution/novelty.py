"""Novelty search (Lehman & Stanley, the paper's refs [8, 9]) as phase 1's fitness: a genome scores how far its
behaviour lies from the behaviours seen so far, not how much its sensori-motor stream varies.

- Behaviour descriptor: where the robot is at the end of each evaluation epoch (``end``), or at ``samples``
  evenly spaced steps of each epoch, the last among them (``sampled``): (x, y) in metres, concatenated over the
  epochs.
- Novelty: the mean Euclidean distance from a genome's descriptor to its ``k`` nearest neighbours among the other
  genomes of its generation and the archive (all of them when there are fewer than k).
- Archive: ``threshold`` adds, after each generation and in genome order, every genome whose novelty exceeds
  ``rho_min``, and adapts the threshold: raised by 20 % after a generation that added more than ``raise_above``,
  lowered by 5 % once ``lower_after`` evaluations have added none (Lehman & Stanley's threshold archive).
  ``random`` adds each genome with probability ``add_probability`` instead, drawn from the run's seed and the
  generation (a generator state of no one's).

The archive of novelty search is not phase 1's archive K (evolution.archive): K is the best genomes re-run, for
phase 2's tables, whatever the fitness.
"""

from __future__ import annotations

import json

import numpy as np

from evite.readback import Array

#: the behaviour descriptors
DESCRIPTORS = ("end", "sampled")
#: how the archive grows
ARCHIVES = ("threshold", "random")
#: the threshold's factors: after a generation that added too many, and after evaluations that added none
RAISE, LOWER = 1.2, 0.95
#: the seed stream of the random archive's draws (evolution.run's streams are 0 and 1)
STREAM_ARCHIVE_DRAWS = 2


def descriptors(poses: np.ndarray, *, descriptor: str = "end", samples: int = 8) -> np.ndarray:
    """The behaviour descriptors (N, D) float64 of poses (N, E, T, 3): the (x, y) after the last step of each epoch
    (D = 2E), or after steps T/s - 1, 2T/s - 1, ..., T - 1 of each epoch for s ``samples`` (D = 2sE)."""
    poses = np.asarray(poses)
    if poses.ndim != 4 or poses.shape[-1] != 3:
        raise ValueError(f"poses must be (N, E, T, 3), got {poses.shape}")
    n, _, steps, _ = poses.shape
    if descriptor == "end":
        picked = poses[:, :, -1:, :2]
    elif descriptor == "sampled":
        if not 1 <= samples <= steps:
            raise ValueError(f"samples must be in [1, {steps}] (the steps of an epoch), got {samples}")
        picked = poses[:, :, (np.arange(1, samples + 1) * steps) // samples - 1, :2]
    else:
        raise ValueError(f"descriptor must be one of {', '.join(DESCRIPTORS)}, got {descriptor!r}")
    return picked.reshape(n, -1).astype(np.float64)


def novelty_of(population: np.ndarray, archive: np.ndarray, k: int) -> np.ndarray:
    """The novelty (N,) of each descriptor of ``population`` (N, D): the mean distance to its k nearest among the
    population's others and ``archive`` (A, D); 0 for a genome with no neighbour."""
    population = np.asarray(population, np.float64)
    others = np.concatenate([population, np.asarray(archive, np.float64).reshape(-1, population.shape[1])])
    d = np.sqrt(((population[:, None, :] - others[None, :, :]) ** 2).sum(axis=-1))
    d[np.arange(len(population)), np.arange(len(population))] = np.inf  # not its own neighbour
    d.sort(axis=1)
    m = min(k, others.shape[0] - 1)
    return d[:, :m].mean(axis=1) if m > 0 else np.zeros(len(population))


class NoveltyFitness:
    """Novelty search's fitness, its archive and threshold carried across generations (a phase-1 fitness:
    evite.evolution.fitnesses). Its parameters' defaults are :func:`novelty`'s, the fitness's declaration.

    Args:
        descriptor, samples: the behaviour descriptor (:func:`descriptors`).
        k: the neighbours novelty averages over.
        archive: ``threshold`` or ``random``.
        rho_min: the threshold's first value, metres (``threshold``).
        raise_above, lower_after: the threshold's adaptation (``threshold``).
        add_probability: each genome's chance to join the archive (``random``).
        seed: the run's seed (``random``'s draws).
    """

    #: it reads the rollouts' poses
    needs_poses = True
    #: what its fitness measures, and the unit (the log's and the plot's)
    MEASURE = ("novelty: mean distance to the k nearest behaviours", "m")
    #: what a checkpoint holds of it (prefixed fitness_), as evite.readback checks it
    CHECKPOINT_KEYS = {"fitness_archive": Array("float", (None, None)), "fitness_rho": Array("float"),
                       "fitness_quiet": Array("int"), "fitness_generation": Array("int"),
                       "fitness_options": Array("text")}

    def __init__(self, *, descriptor: str, samples: int, k: int, archive: str, rho_min: float, raise_above: int,
                 lower_after: int, add_probability: float, seed: int):
        if descriptor not in DESCRIPTORS:
            raise ValueError(f"novelty's descriptor must be one of {', '.join(DESCRIPTORS)}, got {descriptor!r}")
        if archive not in ARCHIVES:
            raise ValueError(f"novelty's archive must be one of {', '.join(ARCHIVES)}, got {archive!r}")
        for name, value, lo in (("samples", samples, 1), ("k", k, 1), ("raise_above", raise_above, 0),
                                ("lower_after", lower_after, 1)):
            if value < lo:
                raise ValueError(f"novelty's {name} must be >= {lo}, got {value}")
        if not rho_min > 0:
            raise ValueError(f"novelty's rho_min must be > 0 m, got {rho_min}")
        if not 0 <= add_probability <= 1:
            raise ValueError(f"novelty's add_probability must be in [0, 1], got {add_probability}")
        self.options = {"descriptor": descriptor, "samples": int(samples), "k": int(k), "archive": archive,
                        "rho_min": float(rho_min), "raise_above": int(raise_above), "lower_after": int(lower_after),
                        "add_probability": float(add_probability), "seed": int(seed)}
        self.archive = np.zeros((0, 0))
        self.rho = float(rho_min)  # the threshold now
        self.quiet = 0  # evaluations since the archive last grew
        self.generation = 0

    #: novelty search has no clusters: the log's n_s and n_a are 0
    n_s = n_a = 0

    def score(self, poses: np.ndarray) -> np.ndarray:
        """Novelty (N,) of one generation's rollouts by their poses (N, E, T, 3), in genome order; then the archive
        grows (and the threshold adapts) as ``archive`` says."""
        o = self.options
        pop = descriptors(poses, descriptor=o["descriptor"], samples=o["samples"])
        archive = self.archive if self.archive.size else np.zeros((0, pop.shape[1]))
        if archive.shape[1] != pop.shape[1]:
            raise ValueError(f"descriptors of {pop.shape[1]} values, the archive's of {archive.shape[1]}: another "
                             f"rollout (epochs, descriptor) than the archive's")
        f = novelty_of(pop, archive, o["k"])
        if o["archive"] == "threshold":
            added = f > self.rho
            if added.sum() > o["raise_above"]:
                self.rho *= RAISE
            self.quiet = 0 if added.any() else self.quiet + len(pop)
            if self.quiet >= o["lower_after"]:
                self.rho *= LOWER
                self.quiet = 0
        else:
            draws = np.random.default_rng([o["seed"], STREAM_ARCHIVE_DRAWS, self.generation]).random(len(pop))
            added = draws < o["add_probability"]
        self.archive = np.concatenate([archive, pop[added]])
        self.generation += 1
        return f

    def score_rollouts(self, rollouts) -> np.ndarray:
        """:meth:`score` of an :class:`evite.executors.Rollouts` (made with poses)."""
        if rollouts.poses is None:
            raise ValueError("novelty search reads the rollouts' poses: roll out with poses=True")
        return self.score(rollouts.poses)

    def state(self) -> dict[str, np.ndarray]:
        """The archive, threshold and counts as arrays (for a checkpoint)."""
        return {"archive": self.archive, "rho": np.array(self.rho), "quiet": np.array(self.quiet),
                "generation": np.array(self.generation), "options": np.array(json.dumps(self.options))}

    @classmethod
    def from_state(cls, state: dict[str, np.ndarray]) -> "NoveltyFitness":
        """Restores what :meth:`state` saved."""
        f = cls(**json.loads(str(state["options"])))
        f.archive = np.asarray(state["archive"], np.float64)
        f.rho, f.quiet, f.generation = float(state["rho"]), int(state["quiet"]), int(state["generation"])
        return f


def novelty(config, *, descriptor: str = "end", samples: int = 8, k: int = 15, archive: str = "threshold",
            rho_min: float = 0.1, raise_above: int = 4, lower_after: int = 2500, add_probability: float = 0.05):
    """Novelty search as a run's fitness (evite.evolution.fitnesses): its parameters are ``fitness.KEY``."""
    return NoveltyFitness(descriptor=descriptor, samples=samples, k=k, archive=archive, rho_min=rho_min,
                          raise_above=raise_above, lower_after=lower_after, add_probability=add_probability,
                          seed=config.seed)
