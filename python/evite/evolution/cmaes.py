"""CMA-ES from the ``cma`` package behind the same ask/tell as the plus-selection ES.

``cma`` minimises, so fitness is negated. Its random draws come from a
``np.random.default_rng(seed)`` passed as its ``randn`` option, never from
NumPy's global state. The state kept for a checkpoint is the history of
fitness values: reloading replays every ask/tell, which rebuilds the exact
state since each ask depends only on the seed and the fitness told before.
"""

from __future__ import annotations

import numpy as np

from evite.evolution.es import checked_fitness


class CMAES:
    """CMA-ES behind ask/tell, maximising fitness.

    Args:
        dim: genome length.
        offspring: population size.
        seed: seeds every draw.
        init_scale: the std of generation 0 around x0, which is CMA-ES's initial step size (its ``sigma0``): the
            tree's ``phase1.init_scale``, as the plus-selection ES's generation 0 is N(0, init_scale²). The ES's own
            initial mutation step (``phase1.sigma0``) has no counterpart here.
        x0: initial mean; zeros if not given.
        parents: how many best genomes best() returns (at most ``offspring``: the tree's rule, checked with
            phase1.parents; with more, best() returns the whole last generation).
    """

    def __init__(self, *, dim: int, offspring: int, seed: int, init_scale: float, x0=None, parents: int):
        import cma  # imported here: cma takes about 2 s, and only this strategy needs it

        if dim < 2:
            raise ValueError(f"CMA-ES needs dim >= 2, got {dim}")
        if offspring < 2 or parents < 1:
            raise ValueError(f"need offspring >= 2 and parents >= 1, got offspring={offspring}, parents={parents}")
        if not init_scale > 0:
            raise ValueError(f"init_scale must be > 0, got {init_scale}")
        self.dim, self.n_offspring, self.n_parents = int(dim), int(offspring), int(parents)
        self.seed, self.init_scale = int(seed), float(init_scale)
        self._x0 = np.zeros(self.dim) if x0 is None else np.asarray(x0, float)
        if self._x0.shape != (self.dim,):
            raise ValueError(f"x0 must have shape ({self.dim},), got {self._x0.shape}")
        rng = np.random.default_rng(self.seed)
        opts = {
            "popsize": self.n_offspring,
            "seed": np.nan,  # no global seeding: draws come from randn below
            "randn": lambda *shape: rng.standard_normal(shape),
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "maxiter": np.inf,
            "tolfun": 0,
            "tolx": 0,
            "tolfunhist": 0,
            "tolstagnation": np.inf,
            "tolflatfitness": np.inf,
        }
        self._es = cma.CMAEvolutionStrategy(self._x0, self.init_scale, opts)
        self._pending: list | None = None
        self._history: list[np.ndarray] = []
        self._last_x = np.zeros((0, self.dim), np.float32)
        self._last_f = np.zeros(0)

    @property
    def generation(self) -> int:
        return len(self._history)

    def ask(self) -> np.ndarray:
        """The offspring (offspring, dim) float32 of the current generation."""
        if self._pending is not None:
            raise RuntimeError("ask() called twice: tell() the fitness of the last ask() first")
        self._pending = self._es.ask()
        return np.asarray(self._pending, dtype=np.float32)

    def tell(self, fitness) -> None:
        """The fitness (offspring,) of the genomes of the last ask(), higher is better."""
        f = checked_fitness(fitness, asked=self.n_offspring, pending=self._pending)
        self._es.tell(self._pending, list(-f))
        self._last_x = np.asarray(self._pending, dtype=np.float32)
        self._last_f = f.copy()
        self._history.append(f.copy())
        self._pending = None

    def best(self) -> tuple[np.ndarray, np.ndarray]:
        """The `parents` best genomes (parents, dim) of the last generation and their fitness, best first."""
        order = np.argsort(-self._last_f, kind="stable")[: self.n_parents]
        return self._last_x[order].copy(), self._last_f[order].copy()

    @property
    def sigma(self) -> float:
        """CMA-ES's global step size."""
        return float(self._es.sigma)

    def state_dict(self) -> dict[str, np.ndarray]:
        if self._pending is not None:
            raise RuntimeError("state_dict() between ask() and tell(): tell() first")
        h = np.array(self._history) if self._history else np.zeros((0, self.n_offspring))
        return {"fitness_history": h}

    def load_state_dict(self, state: dict[str, np.ndarray]) -> None:
        """Replays the saved fitness history on a fresh strategy of the same arguments."""
        if self._history or self._pending is not None:
            raise RuntimeError("load_state_dict() needs a fresh CMAES")
        h = np.asarray(state["fitness_history"], float)
        if h.ndim != 2 or h.shape[1] != self.n_offspring:
            raise ValueError(f"CMA-ES state has a history of shape {h.shape}, expected (G, {self.n_offspring})")
        for f in h:
            self.ask()
            self.tell(f)
