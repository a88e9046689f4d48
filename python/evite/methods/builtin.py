"""The experiment's six methods (docs/experiment.md), registered in the ``evite.methods`` group as any method is.

Each reads what its paper's definition needs of the run's context: Curiosity the best network of phase 1,
IM the EvITE controller with empty tables, EvITE the same filled from phase 1's archive K (or another prior),
the control EvITE whose phase 1 ran on the target arena, and the two references that read nothing but the world.
"""

from __future__ import annotations

from evite import _core
from evite.methods.registry import method


@method(label="Curiosity")
def curiosity(context):
    """The best network of phase 1's last generation, unchanged."""
    return _core.NeuralController(context.best_genome())


@method(label="IM")
def im(context):
    """The EvITE controller over the discretisation, its tables empty: information seeking with no prior."""
    return context.evite_controller()


@method(label="EvITE")
def evite(context):
    """The EvITE controller whose tables learned every trajectory of phase 1's archive K (or of the prior
    ``phase2.prior`` names: evite.phase2.priors)."""
    from evite.phase2.priors import prior_trajectories  # cycle: evite.params loads the methods
    from evite.methods.evite_controller import fill_from_archive  # cycle: evite.params loads the methods

    controller = context.evite_controller()
    fill_from_archive(controller, *prior_trajectories(context.phase1_dir, context.config.phase2.prior))
    return controller


@method(label="EvITE, phase 1 on this arena", phase1_on_target=True)
def evite_local(context):
    """EvITE from a phase 1 run on the target arena itself: the control of how much the arena of phase 1 matters."""
    return evite(context)


@method(label="Braitenberg", reference=True)
def braitenberg(context):
    """The e-puck's classic obstacle avoider."""
    return _core.BraitenbergController()


@method(label="random actions", reference=True)
def random(context):
    """Random wheel speeds, from a generator seeded for the run."""
    return _core.RandomController(seed=context.controller_seed)
