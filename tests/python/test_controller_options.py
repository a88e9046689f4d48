"""The controller's babbling tests and motor-vector modes through evite._core,
against recomputations from the window sizes and the decisions themselves."""

import numpy as np
import pytest

from evite import _core
from evite.params import Phase2Params


def _controller(**kw):
    sc = np.zeros((5, 8), np.float32)
    sc[:, 0] = 1000.0 * np.arange(5)
    mc = np.stack([-900.0 + 300.0 * np.arange(4), 100.0 * np.arange(4) - 400.0], axis=1).astype(np.float32)
    return _core.Controller(sc, mc, mc - 120.0, mc + 120.0, lam=10, mu=8, seed=3, **kw)


def _brute(sizes, test, threshold):
    if test == "some_untried":
        return (sizes == 0).any(axis=1)
    if test == "sum_below":
        return sizes.sum(axis=1) < threshold
    return (sizes < threshold).all(axis=1)


@pytest.mark.parametrize("test,threshold", [("all_below", 0), ("all_below", 3), ("some_untried", 0),
                                            ("sum_below", 0), ("sum_below", 25)])
def test_babbling_matches_the_window_sizes(test, threshold):
    c = _controller(babble_test=test, babble_threshold=threshold)
    t = c.params["babble_threshold"]
    rng = np.random.default_rng(1)
    flips = 0
    before = np.array([c.babbling(i) for i in range(5)])
    for _ in range(600):
        c.add_transition(int(rng.integers(5)), int(rng.choice(4, p=[0.55, 0.3, 0.1, 0.05])), int(rng.integers(5)))
        now = np.array([c.babbling(i) for i in range(5)])
        assert (now == _brute(c.window_sizes(), test, t)).all()
        flips += int((now != before).sum())
        before = now
    assert flips >= 3


def test_unknown_babble_test_and_motor_vector_are_refused():
    with pytest.raises(ValueError, match="babble_test must be one of all_below, some_untried, sum_below, got 'none'"):
        _controller(babble_test="none")
    with pytest.raises(ValueError, match="motor_vector must be one of redraw, hold, got 'keep'"):
        _controller(motor_vector="keep")
    with pytest.raises(ValueError, match=r"babble_threshold must be >= 0 and <= lam \(babble_test sum_below"):
        _controller(babble_threshold=11)
    _controller(babble_test="sum_below", babble_threshold=11)
    with pytest.raises(ValueError, match="phase2.motor_vector. must be one of redraw, hold"):
        Phase2Params(motor_vector="keep")


def test_hold_repeats_the_motor_vector_while_the_state_stays():
    c = _controller(motor_vector="hold")
    states = np.repeat(np.random.default_rng(2).integers(0, 5, 300), 4)
    s = np.zeros((len(states), 8), np.float32)
    s[:, 0] = 1000.0 * states + 3.0
    motors, st, actions, modes = c.step_many(s)
    same = np.r_[False, st[1:] == st[:-1]]
    assert same.sum() > 600
    assert (motors[1:][same[1:]] == motors[:-1][same[1:]]).all()
    assert (actions[1:][same[1:]] == actions[:-1][same[1:]]).all() and (modes[1:][same[1:]] == modes[:-1][same[1:]]).all()
    counts = c.mode_counts()
    assert [counts[m] for m in _core.CONTROLLER_MODES] == [int((modes == k).sum()) for k in range(3)]
    redraw = _controller()
    m2 = redraw.step_many(s)[0]
    assert not (m2[1:][same[1:]] == m2[:-1][same[1:]]).all(axis=1).any()


def test_defaults_are_the_structs_and_today_s_values():
    d = _core.defaults()
    assert d["controller"]["babble_test"] == "all_below" and d["controller"]["motor_vector"] == "redraw"
    assert d["controller"]["sensor_space"] == "raw" and d["controller"]["ir_table"] == "webots2022"
    assert d["controller"]["lam"] == 500 and d["controller"]["curious_probability"] == 0.95
    assert Phase2Params().babble_test == "all_below"
    d["controller"]["lam"] = 1
    assert _core.defaults()["controller"]["lam"] == 500  # a fresh dict each call
