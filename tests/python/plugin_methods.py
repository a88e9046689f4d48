"""Methods of the tests' own, given as ``plugin_methods:NAME`` (this folder is on the tests' path): each well
formed, or wrong in one way a method's author may get wrong."""

import numpy as np

from evite import _core
from evite.methods import method


class Spinner(_core.RobotController):
    """Turns on the spot at ``speed``, or from step ``bad_from`` of each epoch on, sets ``bad`` wheels; names state 0
    and the action it holds, over the run's discretisation."""

    def __init__(self, context, *, speed: float = 300.0, bad_from: int = -1, bad: float = float("nan")):
        super().__init__()
        self.speed, self.bad_from, self.bad = speed, bad_from, bad
        self.space = (context.discretisation.n_s, context.discretisation.n_a)
        self.epochs = self.steps = 0

    def begin_epoch(self):
        self.epochs += 1
        self.steps = 0

    def act(self, ir):
        self.steps += 1
        if 0 <= self.bad_from < self.steps:
            return (self.bad, self.speed)
        return (self.speed, -self.speed)

    def last_decision(self):
        return (-1, 0, 1)

    def decision_space(self):
        return self.space


@method(label="spinner")
def spin(context, *, speed: float = 300.0):
    """A Python controller that spins, with one parameter."""
    return Spinner(context, speed=speed)


@method(label="slow Braitenberg")
def slow_braitenberg(context, *, cruise: float = 300.0):
    """A C++ controller of the core, configured by a parameter."""
    return _core.BraitenbergController(cruise=cruise)


def nan_wheels(context):
    return Spinner(context, bad_from=5)


def too_fast(context):
    return Spinner(context, bad_from=0, bad=1500.0)


def one_wheel(context):
    class OneWheel(Spinner):
        def act(self, ir):
            return np.array([1.0])

    return OneWheel(context)


def act_raises(context):
    class Raises(Spinner):
        def act(self, ir):
            return 1 / 0

    return Raises(context)


def wrong_space(context):
    class Wrong(Spinner):
        def decision_space(self):
            return (3, 2)

    return Wrong(context)


def raising(context):
    raise RuntimeError("no luck today")


def not_a_controller(context):
    return [300.0, -300.0]


def two_positional(context, other):
    return None


def no_default(context, *, speed):
    return None


def bad_default(context, *, speeds=(1, 2)):
    return None


def wide_space(context):
    class Wide(Spinner):
        def decision_space(self):
            return (self.space[0] + 1, self.space[1])

    return Wide(context)
