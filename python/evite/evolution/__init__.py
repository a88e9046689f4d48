"""Phase 1: curiosity-driven neuroevolution (the paper's §3.1; docs/evolution.md).

The network and the ε-clustering run in C++ (``evite._core``); this package
holds the strategies (ask/tell), the resumable run and its outputs, and the
``evolve`` command; the rollouts run on an executor (``evite.executors``).
"""

from evite.arenas import resolve_arena
from evite.evolution.archive import Archive, load_archive
from evite.evolution.cmaes import CMAES
from evite.evolution.es import PlusSelectionES
from evite.evolution.fitness import SensorimotorFitness, entropy, epsilon_count
from evite.evolution.run import EvolutionResult, load_best, phase1_key, read_log, run_evolution, world_seeds

__all__ = [
    "Archive", "CMAES", "EvolutionResult", "PlusSelectionES", "SensorimotorFitness", "entropy", "epsilon_count",
    "load_archive", "load_best", "phase1_key", "read_log", "resolve_arena", "run_evolution", "world_seeds",
]
