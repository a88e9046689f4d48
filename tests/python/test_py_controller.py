"""A Python subclass of _core.RobotController driven by the batch runner (cpp/bindings/py_controller.hpp): what it
is called with and when, what it names, and the wheels it may not set."""

import numpy as np
import pytest

from evite import _core, arenas


class Recorder(_core.RobotController):
    """Drives (left, right) = (200 + step, 100) and keeps what it was given."""

    def __init__(self, space=(0, 0)):
        super().__init__()
        self.readings, self.epochs, self.space = [], 0, space

    def begin_epoch(self):
        self.epochs += 1

    def act(self, ir):
        self.readings.append(ir.copy())
        return [200.0 + len(self.readings) % 7, 100.0]

    def last_decision(self):
        n = len(self.readings)
        return (n % 3, n % max(self.space[0], 1), 0, 0.5)

    def decision_space(self):
        return self.space


def _run(controller, **kw):
    return _core.simulate(arenas.load("easy"), controller, epochs=kw.pop("epochs", 2), steps=kw.pop("steps", 30),
                          seed=5, **kw)


def test_the_runner_calls_act_once_a_step_with_the_readings_and_begin_epoch_once_an_epoch():
    c = Recorder()
    r = _run(c, record=True)
    assert c.epochs == 2 and len(c.readings) == 60
    assert all(x.shape == (8,) and x.dtype == np.float32 for x in c.readings)
    np.testing.assert_array_equal(np.stack(c.readings), r["sensors"].reshape(60, 8))  # what the robot sensed
    want = [[200.0 + (k + 1) % 7, 100.0] for k in range(60)]
    np.testing.assert_array_equal(r["motors"].reshape(60, 2), want)  # what the robot was set to
    # its modes are counted, its states and actions not tallied: it names no space
    assert r["modes"].sum() == 60 and "decisions" not in r
    np.testing.assert_array_equal(r["decision_steps"].reshape(60, 3)[:, 0], [(k + 1) % 3 for k in range(60)])


def test_a_named_decision_space_is_tallied_over_the_run():
    c = Recorder(space=(4, 2))
    r = _run(c)
    assert r["decisions"].shape == (4, 2) and r["decisions"].sum() == 60
    np.testing.assert_array_equal(r["decisions"][:, 0], [sum((k + 1) % 4 == i for k in range(60)) for i in range(4)])
    assert c.decision_space() == (4, 2) and _core.BraitenbergController().decision_space() == (0, 0)


def test_a_python_controller_runs_as_the_same_controller_in_c_plus_plus():
    class Braitenberg(_core.RobotController):
        def __init__(self):
            super().__init__()
            self.inner = _core.BraitenbergController()

        def act(self, ir):
            return self.inner.act(ir)

    a, b = _run(Braitenberg()), _run(_core.BraitenbergController())
    for k in ("p1", "p2", "collisions", "cumulative"):
        np.testing.assert_array_equal(a[k], b[k])


@pytest.mark.parametrize("wheels, says", [
    ((float("nan"), 0.0), "act() returned wheels (nan, 0) at step 3 of epoch 1: each must be a finite speed in "
                          "[-1000, 1000] steps/s"),
    ((0.0, 1000.5), "act() returned wheels (0, 1000.5) at step 3 of epoch 1"),
    ((-float("inf"), 0.0), "returned wheels (-inf, 0)"),
    ((1.0, 2.0, 3.0), "act() must return two wheel speeds (left, right), got (1.0, 2.0, 3.0) at step 3 of epoch 1"),
    ("fast", "act() must return two wheel speeds (left, right), got 'fast'"),
])
def test_wheels_the_robot_cannot_take_stop_the_run_saying_where(wheels, says):
    class Bad(Recorder):
        def act(self, ir):
            ok = super().act(ir)
            return wheels if self.epochs == 2 and len(self.readings) == 34 else ok

    with pytest.raises(_core.WheelsError) as e:
        _run(Bad())
    assert issubclass(_core.WheelsError, ValueError) and says in str(e.value)


def test_an_error_of_the_python_code_reaches_the_caller_as_it_was():
    class Raises(Recorder):
        def act(self, ir):
            raise KeyError("its own")

    with pytest.raises(KeyError, match="its own"):
        _run(Raises())
    with pytest.raises(TypeError):  # __init__ not called: pybind11 refuses it
        class NoInit(_core.RobotController):
            def __init__(self):
                pass

            def act(self, ir):
                return (0.0, 0.0)

        _run(NoInit())
    with pytest.raises(RuntimeError, match="must define act"):
        class NoAct(_core.RobotController):
            pass

        _run(NoAct())
