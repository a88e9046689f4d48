"""The evolution strategies behind ask/tell: order, counts, selection, seeds."""

import numpy as np
import pytest

from evite.evolution.cmaes import CMAES
from evite.evolution.es import MuPlusLambdaES

STRATEGIES = [
    lambda seed=0: MuPlusLambdaES(dim=6, mu=2, lam=6, seed=seed, init_scale=1.0, sigma0=0.5),
    lambda seed=0: CMAES(dim=6, lam=6, mu=2, seed=seed),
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
        MuPlusLambdaES(6, 2, 6, 0)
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


def test_es_keeps_the_mu_best_of_parents_and_offspring():
    es = MuPlusLambdaES(dim=3, mu=2, lam=4, seed=0, init_scale=1.0, sigma0=0.5)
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
    s = CMAES(dim=6, lam=6, seed=0)
    x = s.ask()
    s.tell(-np.sum(x**2, 1))
    np.testing.assert_array_equal(np.random.get_state()[1], before)
