"""The C++ controller through evite._core: the paper's Fig. 1 lists, the curious score and the action it chooses on
tables computed here by hand, modes, sampling inside clusters, determinism, input checks, the benchmark."""

import math

import numpy as np
import pytest

from evite import _core


def _line(n_s=4, n_a=4, **kw):
    sc = np.zeros((n_s, 8), np.float32)
    sc[:, 0] = 1000.0 * np.arange(n_s)
    mc = np.stack([-900.0 + 300.0 * np.arange(n_a), 100.0 * np.arange(n_a) - 400.0], axis=1).astype(np.float32)
    return _core.Controller(sc, mc, mc - 120.0, mc + 120.0, **kw)


def _sensors(states):
    s = np.zeros((len(states), 8), np.float32)
    s[:, 0] = 1000.0 * np.asarray(states) + 3.0
    return s


def _motors(actions):
    a = np.asarray(actions)
    return np.stack([-900.0 + 300.0 * a + 10.0, 100.0 * a - 405.0], axis=1).astype(np.float32)


def test_fig1_trajectory_gives_the_lists_and_entropies():
    # i(s_t) = 1 1 2 1 3 1 2 4, j(a_t) = 2 2 1 2 3 2 1 4 (1-based)
    states = np.array([1, 1, 2, 1, 3, 1, 2, 4]) - 1
    actions = np.array([2, 2, 1, 2, 3, 2, 1, 4]) - 1
    c = _line(lam=8, mu=8)
    c.learn_trajectory(_sensors(states), _motors(actions))
    assert list(c.window_states(0, 1)) == [0, 1, 2, 1]
    assert c.q(0, 1) == pytest.approx(1.5 * math.log(2), abs=1e-6)
    assert c.stay_probability(0, 1) == 0.25
    assert list(c.window_states(1, 0)) == [0, 3]
    assert c.q(1, 0) == pytest.approx(math.log(2), abs=1e-6)
    assert list(c.window_states(2, 2)) == [0]
    assert c.q(2, 2) == 0.0
    sizes = c.window_sizes()
    assert sizes.sum() == 7 and (sizes > 0).sum() == 3
    assert np.all(c.q_matrix()[sizes == 0] == 0.0)


def _hand_made(alpha):
    """Two states, three actions, windows of 4 filled by hand: from state 0, action 0 always leads to state 1,
    action 1 to states 0, 1, 0, 1 and action 2 back to state 0; the curious mode alone once out of babbling."""
    c = _line(n_s=2, n_a=3, lam=4, mu=4, alpha=alpha, curious_probability=1.0, seed=1)
    for j, nexts in ((0, [1, 1, 1, 1]), (1, [0, 1, 0, 1]), (2, [0, 0, 0, 0])):
        for k in nexts:
            c.add_transition(0, j, k)
    return c


# the scores by hand: (1 - alpha) Q + alpha (1 - Pr(stay)); Q(0, 0) = Q(0, 2) = 0 (one next state), Q(0, 1) = ln 2
# (two, half each); Pr(stay in 0) is 0, 1/2 and 1
HAND_SCORES = {0.5: [0.5, 0.5 * math.log(2) + 0.25, 0.0], 1.0: [1.0, 0.5, 0.0], 0.0: [0.0, math.log(2), 0.0]}


@pytest.mark.parametrize("alpha,best", [(0.5, 1), (1.0, 0), (0.0, 1)])
def test_the_curious_score_and_choice_on_a_table_computed_by_hand(alpha, best):
    c = _hand_made(alpha)
    assert not c.babbling(0)  # every window of state 0 holds lam = 4 entries
    for j, want in enumerate(HAND_SCORES[alpha]):
        assert c.score(0, j) == pytest.approx(want, abs=1e-6)
    assert [c.q(0, j) for j in range(3)] == pytest.approx([0.0, math.log(2), 0.0], abs=1e-6)
    assert [c.stay_probability(0, j) for j in range(3)] == [0.0, 0.5, 1.0]
    assert int(np.argmax(HAND_SCORES[alpha])) == best
    motor, state, action, mode = c.step(_sensors([0])[0])
    assert (state, action, mode) == (0, best, 1)  # curious, the best-scored action
    assert c.classify_motor(motor) == best


def test_a_tie_of_curious_scores_is_broken_among_the_tied_actions_only():
    c = _line(n_s=2, n_a=3, lam=4, mu=4, alpha=0.0, curious_probability=1.0, seed=2)
    for j, nexts in ((0, [0, 1, 0, 1]), (1, [1, 1, 1, 1]), (2, [1, 0, 1, 0])):
        for k in nexts:
            c.add_transition(0, j, k)
    chosen = set()
    for _ in range(200):
        c.begin_epoch()
        chosen.add(c.step(_sensors([0])[0])[2])
    assert chosen == {0, 2}  # Q = ln 2 for both, 0 for action 1


def test_modes_and_motor_vectors():
    c = _line(n_s=5, n_a=4, lam=16, mu=12, babble_threshold=2, seed=4)
    rng = np.random.default_rng(0)
    motors, states, actions, modes = c.step_many(_sensors(rng.integers(0, 5, 40000)))
    counts = c.mode_counts()
    assert counts["babbling"] + counts["curious"] + counts["exploratory"] == 40000 == c.steps
    assert np.bincount(modes, minlength=3).tolist() == [counts["babbling"], counts["curious"], counts["exploratory"]]
    out = counts["curious"] + counts["exploratory"]
    assert counts["curious"] / out == pytest.approx(0.95, abs=0.01)
    for k in range(0, 40000, 97):
        assert c.classify_motor(motors[k]) == actions[k]


def test_same_seed_same_run_and_step_matches_step_many():
    s = _sensors(np.random.default_rng(1).integers(0, 4, 500))
    a, b = _line(lam=8, mu=8, seed=9), _line(lam=8, mu=8, seed=9)
    m1, _, act1, mode1 = a.step_many(s)
    for t in range(500):
        motor, state, action, mode = b.step(s[t])
        assert (action, mode) == (act1[t], mode1[t]) and np.array_equal(motor, m1[t])
    assert a.to_table_bytes() == b.to_table_bytes()


def test_inputs_are_checked_with_clear_errors():
    c = _line()
    with pytest.raises(ValueError, match=r"sensors: expected shape \(8,\), got \(7,\)"):
        c.step(np.zeros(7, np.float32))
    with pytest.raises(ValueError, match="non_finite"):
        c.step(np.full(8, np.nan, np.float32))
    cap = _core.Controller.MAX_SENSOR_CLUSTERS
    with pytest.raises(ValueError, match=rf"n_s = {cap + 1} not in \[1, {cap}\]"):
        _line(n_s=cap + 1)
    with pytest.raises(ValueError, match=r"Controller: lam must be <= 500 \(this build's capacity\), got 501"):
        _line(lam=501)
    with pytest.raises(ValueError, match=r"Controller: alpha must be >= 0 and <= 1, got 2.0"):
        _line(lam=8, alpha=2.0)
    with pytest.raises(TypeError, match="Controller: unknown keyword argument 'lambda_'; accepted: lam, mu, alpha"):
        _line(lambda_=8)
    with pytest.raises(TypeError, match="Controller: mu must be an integer, got 2.5"):
        _line(mu=2.5)
    with pytest.raises(ValueError, match="action 4 not in"):
        c.q(0, 4)
    with pytest.raises(ValueError, match=r"motors: expected shape \(3, 2\)"):
        c.learn_trajectory(_sensors([0, 1, 2]), np.zeros((2, 2), np.float32))


def test_bench_controller_reports_a_time():
    ns = _core.bench_controller(30, 16, 20000, 0)
    assert ns > 0.0
    with pytest.raises(ValueError, match="n_s = 0 not in"):
        _core.bench_controller(0, 16, 10, 0)
    with pytest.raises(ValueError, match="n_a = 33 not in"):
        _core.bench_controller(30, 33, 10, 0)
