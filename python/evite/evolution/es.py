"""A plus-selection evolution strategy (parents + offspring) with self-adaptive Gaussian mutation (docs/evolution.md).

Each individual carries one step size σ. An offspring copies a parent drawn
uniformly, mutates σ log-normally (σ' = σ exp(τ N(0, 1)), τ = 1/√(2n)), then
its genome (x' = x + σ' N(0, I)). The `parents` best of parents and offspring
survive (ties: parents first, then offspring in order). Generation 0 is
`offspring` genomes drawn from N(0, init_scale²). Fitness is maximised. The
population sizes are never called μ and λ here: those are the paper's window
lengths of phase 2 (docs/model.md's glossary).

With ``reevaluate_parents``, each generation after the first asks for the
parents (first) and the offspring together, and the parents' new fitness
replaces their old one before the best are kept: under a noisy fitness a
parent that was lucky once does not stay for good. The offspring are drawn
exactly as without it.

Random draws of generation g come from ``np.random.default_rng([seed, g])``,
so the strategy's whole state is a few arrays (state_dict / load_state_dict).
"""

from __future__ import annotations

import numpy as np

SIGMA_MIN = 1e-4  #: step sizes are clipped to [SIGMA_MIN, SIGMA_MAX]
SIGMA_MAX = 10.0


def checked_fitness(fitness, *, asked: int, pending) -> np.ndarray:
    """The fitness (asked,) that tell() received, as floats; refuses a tell() out of order or of the wrong size."""
    if pending is None:
        raise RuntimeError("tell() before ask(): ask() for genomes first")
    f = np.asarray(fitness, dtype=float)
    if f.shape != (asked,):
        raise ValueError(f"tell() needs {asked} fitness values (one per asked genome), got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        raise ValueError("tell() got a fitness that is not finite")
    return f


class PlusSelectionES:
    """The plus-selection ES behind ask/tell.

    Args:
        dim: genome length.
        parents: parents kept (at most ``offspring``: the tree's rule, checked with phase1.parents; with more,
            generation 0 keeps all its offspring).
        offspring: offspring per generation.
        seed: seeds every draw.
        init_scale: std of generation 0's genomes.
        sigma0: the initial step size of every individual.
        reevaluate_parents: ask for the parents again each generation (their new fitness
            replaces the old).
    """

    def __init__(self, *, dim: int, parents: int, offspring: int, seed: int, init_scale: float, sigma0: float,
                 reevaluate_parents: bool = False):
        if dim < 1:
            raise ValueError(f"dim must be >= 1, got {dim}")
        if parents < 1 or offspring < 1:
            raise ValueError(f"need parents >= 1 and offspring >= 1, got parents={parents}, offspring={offspring}")
        if not (init_scale > 0 and sigma0 > 0):
            raise ValueError(f"init_scale and sigma0 must be > 0, got {init_scale}, {sigma0}")
        self.dim, self.n_parents, self.n_offspring, self.seed = int(dim), int(parents), int(offspring), int(seed)
        self.init_scale, self.sigma0 = float(init_scale), float(sigma0)
        self.reevaluate_parents = bool(reevaluate_parents)
        self.tau = 1.0 / np.sqrt(2.0 * self.dim)
        self.generation = 0  # generations told so far
        self.parents = np.zeros((0, self.dim), np.float32)
        self.parent_sigma = np.zeros(0)
        self.parent_fitness = np.zeros(0)
        self._pending: tuple[np.ndarray, np.ndarray] | None = None

    def ask(self) -> np.ndarray:
        """The genomes (n, dim) float32 of the current generation: the offspring, preceded by the
        parents (n = parents + offspring) with ``reevaluate_parents`` after generation 0."""
        if self._pending is not None:
            raise RuntimeError("ask() called twice: tell() the fitness of the last ask() first")
        rng = np.random.default_rng([self.seed, self.generation])
        if self.generation == 0:
            x = rng.normal(0.0, self.init_scale, (self.n_offspring, self.dim))
            sigma = np.full(self.n_offspring, self.sigma0)
        else:
            pick = rng.integers(0, len(self.parents), self.n_offspring)
            sigma = np.clip(self.parent_sigma[pick] * np.exp(self.tau * rng.standard_normal(self.n_offspring)), SIGMA_MIN, SIGMA_MAX)
            x = self.parents[pick].astype(np.float64) + sigma[:, None] * rng.standard_normal((self.n_offspring, self.dim))
        x = x.astype(np.float32)
        self._pending = (x, sigma)
        if self.reevaluate_parents and len(self.parents):
            return np.concatenate([self.parents, x])
        return x.copy()

    def tell(self, fitness) -> None:
        """The fitness of the genomes of the last ask(), in its order, higher is better."""
        again = len(self.parents) if self.reevaluate_parents else 0
        f = checked_fitness(fitness, asked=self.n_offspring + again, pending=self._pending)
        x, sigma = self._pending
        parent_f = f[:again] if again else self.parent_fitness
        pool_x = np.concatenate([self.parents, x])
        pool_s = np.concatenate([self.parent_sigma, sigma])
        pool_f = np.concatenate([parent_f, f[again:]])
        keep = np.argsort(-pool_f, kind="stable")[: self.n_parents]
        self.parents, self.parent_sigma, self.parent_fitness = pool_x[keep], pool_s[keep], pool_f[keep]
        self._pending = None
        self.generation += 1

    def best(self) -> tuple[np.ndarray, np.ndarray]:
        """The parents (parents, dim) and their fitness (parents,), best first."""
        return self.parents.copy(), self.parent_fitness.copy()

    @property
    def sigma(self) -> float:
        """Mean step size of the parents (the initial one before any tell)."""
        return float(np.mean(self.parent_sigma)) if len(self.parent_sigma) else self.sigma0

    def state_dict(self) -> dict[str, np.ndarray]:
        """The state between generations, as arrays."""
        if self._pending is not None:
            raise RuntimeError("state_dict() between ask() and tell(): tell() first")
        return {
            "generation": np.array(self.generation),
            "parents": self.parents,
            "parent_sigma": self.parent_sigma,
            "parent_fitness": self.parent_fitness,
        }

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        parents = np.asarray(state["parents"], np.float32)
        if parents.ndim != 2 or parents.shape[1] != self.dim or len(parents) > self.n_parents:
            raise ValueError(f"ES state has parents of shape {parents.shape}, expected (<= {self.n_parents}, {self.dim})")
        self.generation = int(state["generation"])
        self.parents = parents
        self.parent_sigma = np.asarray(state["parent_sigma"], float)
        self.parent_fitness = np.asarray(state["parent_fitness"], float)
        self._pending = None
