"""What a method's factory is given: the run's context, from which it makes the controller the run starts with."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

from evite import _core


@dataclasses.dataclass(frozen=True)
class MethodContext:
    """One run of a method, as its factory sees it.

    Attributes:
        method: the method's name.
        arena: the arena the run explores (``evite._core.Arena``).
        config: the run's whole tree (:class:`evite.params.Config`); phase 2's fields are ``config.phase2``.
        run: the run's index among the runs of its (arena, method).
        run_seed: the world's seed; a controller that draws seeds its generator from :attr:`controller_seed`.
        phase1_dir: the phase-1 run folder the method reads (``best.npz``, ``archive.npz``).
        discretisation_source: the phase-1 archive's discretisation (an
            :class:`evite.phase2.discretise.Discretisation`) or the file it is read from, on first use.
    """

    method: str
    arena: object
    config: object
    run: int
    run_seed: int
    phase1_dir: Path
    discretisation_source: object = None

    @property
    def params(self) -> dict:
        """The method's parameters, as the tree holds them (``method.NAME.KEY``)."""
        return self.config.method_values(self.method)

    @property
    def controller_seed(self) -> int:
        """The seed of the controller's own generator for this run (``_core.controller_seed(run_seed)``), as the
        EvITE controller and random actions take it."""
        return _core.controller_seed(self.run_seed)

    @functools.cached_property
    def discretisation(self):
        """Phase 2's discretisation of the phase-1 archive: its sensor and motor centres (n_s, 8), (n_a, 2)."""
        from evite.phase2.discretise import Discretisation, load_discretisation  # cycle: evite.params loads the methods

        d = self.discretisation_source
        if d is None:
            raise ValueError(f"method '{self.method}': this run has no discretisation")
        return d if isinstance(d, Discretisation) else load_discretisation(Path(d))

    def best_genome(self):
        """The best network of phase 1's last generation, (112,) float32 (``evite._core.NeuralController`` takes it)."""
        from evite.evolution.run import load_best  # cycle: evite.params loads the methods

        return load_best(Path(self.phase1_dir) / "best.npz")[0][0]

    def archive(self):
        """Phase 1's archive K (:class:`evite.evolution.archive.Archive`): its trajectories (M, E, T, 8), (M, E, T, 2)."""
        from evite.evolution.archive import load_archive  # cycle: evite.params loads the methods

        return load_archive(Path(self.phase1_dir) / "archive.npz")

    def evite_controller(self):
        """The EvITE controller over the discretisation with empty tables, under phase 2's fields and seeded from
        :attr:`controller_seed` (IM's start)."""
        from evite.methods.evite_controller import make_controller  # cycle: evite.params loads the methods

        return make_controller(self.discretisation, self.config.phase2, run_seed=self.run_seed)
