"""evite: evolution and information theory for autonomous robotic exploration.

The stable modules: ``evite.params`` (the configuration tree), ``evite.sim``
(the simulator), ``evite.evolution`` (phase 1), ``evite.phase2`` (phase 2),
``evite.experiment`` (the paper's experiment), ``evite.env`` (the gymnasium
environment, which registers ``evite/EPuck-v0`` when imported). ``evite._core`` is the compiled
extension behind them.
"""

__version__ = "0.1.0"
