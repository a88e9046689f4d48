"""A count-based explorer for evite: in each sensor state, the action it has tried least.

Its states and actions are the run's discretisation, the clusters EvITE's tables are over: a reading's state is
its nearest sensor centre, in the sensor space the centres are in; an action is a motor centre's wheel speeds.
It counts each (state, action) it chose over the whole run and picks the least tried; ties are broken by a
generator seeded for the run, so a run is the same whoever runs it.
"""

import numpy as np

from evite import _core
from evite.methods import method


@method(label="count-based")
class CountBased(_core.RobotController):
    """The explorer. ``hold``: the control steps each chosen action is kept (1: a choice at every step)."""

    def __init__(self, context, *, hold: int = 1):
        super().__init__()
        if hold < 1:
            raise ValueError(f"hold must be >= 1 step, got {hold}")
        disc = context.discretisation
        self.space, self.ir_table = disc.sensor_space, disc.ir_table
        self.centres = np.asarray(disc.sensor_centres, dtype=np.float64)
        self.speeds = np.asarray(disc.motor_centres, dtype=np.float64)
        self.counts = np.zeros((disc.n_s, disc.n_a), dtype=np.int64)
        self.rng = np.random.default_rng(context.controller_seed)
        self.hold, self.left = hold, 0
        self.state = self.action = -1

    def begin_epoch(self):
        self.left = 0  # back at the start pose: choose at once

    def act(self, ir):
        if self.left == 0:
            x = _core.sensor_transform(ir[None, :], space=self.space, ir_table=self.ir_table)[0]
            self.state = int(np.argmin(((self.centres - x) ** 2).sum(axis=1)))
            row = self.counts[self.state]
            least = np.flatnonzero(row == row.min())
            self.action = int(least[self.rng.integers(least.size)])
            self.counts[self.state, self.action] += 1
            self.left = self.hold
        self.left -= 1
        return self.speeds[self.action]

    def last_decision(self):
        return (-1, self.state, self.action)  # no modes; the state and action it chose

    def decision_space(self):
        return self.counts.shape
