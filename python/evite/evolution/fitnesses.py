"""Phase 1's fitnesses found by name: an entry point of the ``evite.fitness`` group, or ``package.module:Factory``
(evite.plugins).

A fitness is a factory: called with the run's tree (:class:`evite.params.Config`) and its parameters as keyword
arguments, it returns the object that scores each generation. That object has ``score_rollouts(rollouts)`` (the
fitness (N,) of an :class:`evite.executors.Rollouts`, genome by genome in order), ``n_s`` and ``n_a``
(what the log reports of its clusters; 0 for a fitness without), ``state()`` (arrays, for a checkpoint) and a
class method ``from_state(state)`` that restores it; ``needs_poses`` says that it reads the rollouts' poses.

Registered here (pyproject.toml): the curiosity fitness of the paper, one entry per entropy variant of
``phase1.entropy`` (``pairs``, ``sensor``, ``sum``: :class:`~evite.evolution.fitness.SensorimotorFitness`), and
``novelty``, novelty search (:mod:`evite.evolution.novelty`). The tree names the fitness by ``phase1.entropy``, or
by a ``[fitness]`` table for any other (evite.params.fitness_fields).
"""

from __future__ import annotations

from evite.evolution.fitness import SensorimotorFitness
from evite.params.fitness_fields import ENTROPIES, GROUP, resolve  # noqa: F401  (the group's names, checked by the tree)
from evite.params import cpp_values


def make(config):
    """A run's fitness, fresh: its factory given the tree and its parameters (``Config.fitness``)."""
    name, params = config.fitness()
    return resolve(name).factory(config, **params)


def _entropy(variant: str):
    def factory(config):
        # the scoring's fields as the tree gives them (the sensor model's from sim and clusters), the variant's entropy
        score = {**cpp_values(config, "score"), "entropy": variant}
        return SensorimotorFitness(eps_sensor=config.clusters.eps_sensor, eps_motor=config.clusters.eps_motor,
                                   clusters=config.phase1.clusters, **score)

    factory.__name__ = f"entropy_{variant}"
    factory.__doc__ = f"The curiosity fitness (the paper's Eq. 2), its epoch entropy over {variant}."
    return factory


#: the curiosity fitness of each entropy variant (registered as pairs, sensor and sum)
entropy_pairs, entropy_sensor, entropy_sum = (_entropy(v) for v in ("pairs", "sensor", "sum"))
