"""The evolution strategies behind ask/tell: order, counts, selection, seeds."""

import numpy as np
import pytest

from evite.evolution.cmaes import CMAES
from evite.evolution.es import PlusSelectionES

STRATEGIES = [
    lambda seed=0: PlusSelectionES(dim=6, parents=2, offspring=6, seed=seed, init_scale=1.0, sigma0=0.5),
    lambda seed=0: CMAES(dim=6, offspring=6, parents=2, seed=seed, init_scale=1.0),
]


@pytest.mark.parametrize("make", STRATEGIES, ids=["es", "cmaes"])
def test_tell_before_ask_and_wrong_count_are_refused(make):
    s = make()
    with pytest.raises(RuntimeError, match="tell\\(\\) before ask\\(\\)"):
        s.tell(np.zeros(6))
    s.ask()
    with pytest.raises(RuntimeError, match="ask\\(\\) called twice"):
        s.ask()
    with pytest.raises(ValueError, match="needs 6 fitness values .* got shape \\(5,\\)"):
        s.tell(np.zeros(5))
    s.tell(np.arange(6.0))
    with pytest.raises(RuntimeError, match="tell\\(\\) before ask\\(\\)"):
        s.tell(np.arange(6.0))


def test_constructors_are_keyword_only():
    with pytest.raises(TypeError):
        PlusSelectionES(6, 2, 6, 0)
    with pytest.raises(TypeError):
        CMAES(6, 6, 0)


@pytest.mark.parametrize("make", STRATEGIES, ids=["es", "cmaes"])
def test_same_seed_same_genomes_other_seed_others(make):
    a, b, c = make(1), make(1), make(2)
    for _ in range(3):
        xa, xb, xc = a.ask(), b.ask(), c.ask()
        np.testing.assert_array_equal(xa, xb)
        assert not np.array_equal(xa, xc)
        f = -np.sum(xa**2, axis=1)
        a.tell(f)
        b.tell(f)
        c.tell(-np.sum(xc**2, axis=1))


def test_es_keeps_the_best_of_parents_and_offspring():
    es = PlusSelectionES(dim=3, parents=2, offspring=4, seed=0, init_scale=1.0, sigma0=0.5)
    x0 = es.ask()
    es.tell([1.0, 4.0, 3.0, 2.0])
    parents, fit = es.best()
    np.testing.assert_array_equal(parents, x0[[1, 2]])
    assert fit.tolist() == [4.0, 3.0]
    x1 = es.ask()
    # an offspring equal to the best parent loses the tie; one better wins
    es.tell([3.0, 5.0, 0.0, 0.0])
    parents, fit = es.best()
    np.testing.assert_array_equal(parents, np.stack([x1[1], x0[1]]))
    assert fit.tolist() == [5.0, 4.0]


@pytest.mark.parametrize("make", STRATEGIES, ids=["es", "cmaes"])
def test_maximises_a_concave_function(make):
    s = make(3)
    target = np.linspace(-1, 1, 6)
    first = None
    for _ in range(40):
        x = s.ask()
        f = -np.sum((x - target) ** 2, axis=1)
        first = f.max() if first is None else first
        s.tell(f)
    assert s.best()[1][0] > first + 1.0


@pytest.mark.parametrize("make", STRATEGIES, ids=["es", "cmaes"])
def test_state_dict_round_trip_continues_identically(make):
    a = make(5)
    for _ in range(4):
        x = a.ask()
        a.tell(-np.abs(x).sum(1))
    b = make(5)
    b.load_state_dict(a.state_dict())
    for _ in range(3):
        xa, xb = a.ask(), b.ask()
        np.testing.assert_array_equal(xa, xb)
        a.tell(-np.abs(xa).sum(1))
        b.tell(-np.abs(xb).sum(1))


def test_cmaes_leaves_numpy_global_state_alone():
    before = np.random.get_state()[1].copy()
    s = CMAES(dim=6, offspring=6, parents=2, seed=0, init_scale=1.0)
    x = s.ask()
    s.tell(-np.sum(x**2, 1))
    np.testing.assert_array_equal(np.random.get_state()[1], before)


def _sphere(x):
    return -np.sum(np.asarray(x, float) ** 2, axis=1)


def test_reevaluated_parents_are_asked_again_and_take_their_new_fitness():
    es = PlusSelectionES(dim=4, parents=2, offspring=5, seed=3, init_scale=1.0, sigma0=0.5, reevaluate_parents=True)
    plain = PlusSelectionES(dim=4, parents=2, offspring=5, seed=3, init_scale=1.0, sigma0=0.5)
    g0 = es.ask()
    assert g0.shape == (5, 4) and np.array_equal(g0, plain.ask())
    es.tell(_sphere(g0))
    plain.tell(_sphere(g0))
    g1 = es.ask()
    parents, old = es.best()
    assert g1.shape == (7, 4) and np.array_equal(g1[:2], parents)
    assert np.array_equal(g1[2:], plain.ask())  # offspring drawn exactly as without the option
    with pytest.raises(ValueError, match="needs 7 fitness values"):
        es.tell(np.zeros(5))
    # the best parent is now unlucky: its new fitness replaces its old one and it is dropped
    f = np.r_[-1e9, old[1], np.full(5, -1e6)]
    es.tell(f)
    kept, kept_f = es.best()
    assert not any(np.array_equal(k, parents[0]) for k in kept)
    assert kept_f[0] == old[1] and np.array_equal(kept[0], parents[1])


def test_reevaluating_es_is_deterministic_for_a_seed():
    runs = []
    for _ in range(2):
        es = PlusSelectionES(dim=3, parents=2, offspring=4, seed=9, init_scale=1.0, sigma0=0.5, reevaluate_parents=True)
        rng = np.random.default_rng(0)  # a noisy fitness, the same noise in both runs
        out = []
        for _ in range(5):
            x = es.ask()
            es.tell(_sphere(x) + rng.normal(0, 0.1, len(x)))
            out.append(x)
        runs.append(np.concatenate(out))
    assert np.array_equal(runs[0], runs[1])
