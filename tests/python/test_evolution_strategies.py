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


def test_es_generations_are_drawn_as_documented():
    """Generation 0 from N(0, init_scale²), generation g from default_rng([seed, g]): a parent drawn uniformly,
    σ' = σ exp(τ N(0, 1)) with τ = 1/√(2n) clipped to [1e-4, 10], x' = x + σ' N(0, I), recomputed here."""
    dim, n_par, n_off, seed = 5, 3, 8, 11
    es = PlusSelectionES(dim=dim, parents=n_par, offspring=n_off, seed=seed, init_scale=2.0, sigma0=0.3)
    assert es.tau == 1.0 / np.sqrt(10.0)
    x0 = es.ask()
    rng = np.random.default_rng([seed, 0])
    np.testing.assert_array_equal(x0, rng.normal(0.0, 2.0, (n_off, dim)).astype(np.float32))
    es.tell(_sphere(x0))
    for g in (1, 2, 3):
        state = es.state_dict()
        assert int(state["generation"]) == g == es.generation
        parents, sigmas = state["parents"], state["parent_sigma"]
        assert len(parents) == n_par
        x = es.ask()
        rng = np.random.default_rng([seed, g])
        pick = rng.integers(0, n_par, n_off)
        sigma = np.clip(sigmas[pick] * np.exp(rng.standard_normal(n_off) / np.sqrt(2 * dim)), 1e-4, 10.0)
        want = (parents[pick].astype(np.float64) + sigma[:, None] * rng.standard_normal((n_off, dim))).astype(np.float32)
        np.testing.assert_array_equal(x, want)
        es.tell(_sphere(x))


@pytest.mark.parametrize("sigma0,bound", [(1e-7, 1e-4), (1e3, 10.0)])
def test_es_step_sizes_are_clipped_to_their_bounds(sigma0, bound):
    es = PlusSelectionES(dim=4, parents=2, offspring=6, seed=2, init_scale=1.0, sigma0=sigma0)
    assert es.sigma == sigma0  # before any tell: the initial step size
    es.ask()
    es.tell(np.zeros(6))
    assert es.sigma == sigma0  # generation 0's parents all carry sigma0
    es.ask()
    es.tell(np.ones(6))  # every offspring beats the parents: they carry the offspring's step sizes
    s = es.state_dict()["parent_sigma"]
    assert np.all(s == bound) and es.sigma == bound


def test_es_sigma_is_the_mean_step_size_of_the_parents():
    es = PlusSelectionES(dim=4, parents=3, offspring=6, seed=4, init_scale=1.0, sigma0=0.5)
    for _ in range(3):
        x = es.ask()
        es.tell(_sphere(x))
    s = es.state_dict()["parent_sigma"]
    assert len(set(s.tolist())) > 1 and es.sigma == float(np.mean(s)) and es.sigma != 0.5


@pytest.mark.parametrize("make", STRATEGIES, ids=["es", "cmaes"])
def test_tell_refuses_more_values_or_another_shape(make):
    s = make()
    s.ask()
    for bad in (np.zeros(7), np.zeros((6, 1)), np.zeros((1, 6))):
        with pytest.raises(ValueError, match="needs 6 fitness values"):
            s.tell(bad)
    with pytest.raises(ValueError, match="not finite"):
        s.tell(np.r_[np.zeros(5), np.nan])
    s.tell(np.zeros(6))


def test_checked_fitness_and_every_constructor_argument_are_keyword_only():
    from evite.evolution.es import checked_fitness

    with pytest.raises(TypeError):
        checked_fitness(np.zeros(3), 3, object())
    with pytest.raises(TypeError):
        PlusSelectionES(6, 2, 6, 0, 1.0, 0.5)
    with pytest.raises(TypeError):
        CMAES(6, 6, 0, 1.0, None, 2)
    assert checked_fitness([1, 2], asked=2, pending=object()).tolist() == [1.0, 2.0]


def _es(**kw):
    args = dict(dim=3, parents=2, offspring=4, seed=0, init_scale=1.0, sigma0=0.5) | kw
    return PlusSelectionES(**args)


@pytest.mark.parametrize("kw", [dict(dim=1), dict(parents=1), dict(parents=4), dict(parents=4, offspring=4),
                                dict(parents=1, offspring=1), dict(init_scale=1e-9), dict(sigma0=1e-9)])
def test_es_accepts_the_smallest_and_largest_arguments(kw):
    es = _es(**kw)
    x = es.ask()
    assert x.shape == (es.n_offspring, es.dim)


@pytest.mark.parametrize("kw,match", [
    (dict(dim=0), "dim must be >= 1"), (dict(dim=-1), "dim must be >= 1"),
    (dict(parents=0), "parents >= 1 and offspring >= 1"), (dict(parents=-1), "parents >= 1 and offspring >= 1"),
    (dict(offspring=0), "parents >= 1 and offspring >= 1"), (dict(offspring=-1), "parents >= 1 and offspring >= 1"),
    (dict(init_scale=0.0), "must be > 0"), (dict(init_scale=-0.5), "must be > 0"),
    (dict(sigma0=0.0), "must be > 0"), (dict(sigma0=-0.5), "must be > 0"),
    (dict(init_scale=0.0, sigma0=0.0), "must be > 0")])
def test_es_refuses_arguments_out_of_range(kw, match):
    with pytest.raises(ValueError, match=match):
        _es(**kw)


def test_es_load_state_dict_takes_up_to_parents_rows_of_dim_and_refuses_others():
    es = _es()
    for parents in (np.zeros((1, 3)), np.zeros((2, 3))):  # fewer parents than kept, or as many
        fresh = _es()
        fresh.load_state_dict({"generation": np.array(4), "parents": parents, "parent_sigma": np.full(len(parents), 0.2),
                               "parent_fitness": np.zeros(len(parents))})
        assert fresh.generation == 4 and len(fresh.best()[0]) == len(parents)
        assert fresh.ask().shape == (4, 3)
    for bad in (np.zeros(3), np.zeros((2, 3, 1)), np.zeros((2, 2)), np.zeros((2, 4)), np.zeros((3, 3))):
        with pytest.raises(ValueError, match="ES state has parents of shape"):
            es.load_state_dict({"generation": np.array(1), "parents": bad, "parent_sigma": np.ones(2),
                                "parent_fitness": np.zeros(2)})


def _cma(**kw):
    args = dict(dim=3, offspring=4, parents=2, seed=0, init_scale=1.0) | kw
    return CMAES(**args)


@pytest.mark.parametrize("kw", [dict(dim=2), dict(offspring=2, parents=1), dict(offspring=2, parents=2),
                                dict(parents=1), dict(parents=4), dict(init_scale=1e-9), dict(x0=np.ones(3))])
def test_cmaes_accepts_the_smallest_and_largest_arguments(kw):
    c = _cma(**kw)
    assert c.ask().shape == (c.n_offspring, c.dim)


@pytest.mark.parametrize("kw,match", [
    (dict(dim=1), "dim >= 2"), (dict(dim=0), "dim >= 2"),
    (dict(offspring=1, parents=1), "offspring >= 2"), (dict(offspring=0, parents=1), "offspring >= 2"),
    (dict(parents=0), "parents >= 1"), (dict(parents=-1), "parents >= 1"),
    (dict(init_scale=0.0), "init_scale must be > 0"), (dict(init_scale=-1.0), "init_scale must be > 0"),
    (dict(x0=np.zeros(2)), "x0 must have shape"), (dict(x0=np.zeros(4)), "x0 must have shape"),
    (dict(x0=np.zeros((1, 3))), "x0 must have shape"), (dict(x0=np.zeros((3, 1))), "x0 must have shape")])
def test_cmaes_refuses_arguments_out_of_range(kw, match):
    with pytest.raises(ValueError, match=match):
        _cma(**kw)


def test_cmaes_starts_at_x0_with_step_size_init_scale():
    c = _cma(dim=4, offspring=400, parents=1)
    assert c.sigma == 1.0 and c.generation == 0
    x = c.ask()
    assert np.all(np.abs(x.mean(0)) < 0.2) and np.all(np.abs(x.std(0) - 1.0) < 0.15)
    c = _cma(dim=4, offspring=400, parents=1, init_scale=0.1, x0=np.array([5.0, -5.0, 1.0, 0.0]))
    assert c.sigma == 0.1
    x = c.ask()
    assert np.all(np.abs(x.mean(0) - [5, -5, 1, 0]) < 0.02) and np.all(np.abs(x.std(0) - 0.1) < 0.015)


def test_cmaes_best_is_the_last_generation_best_first_and_empty_before_a_tell():
    c = _cma(dim=3, offspring=5, parents=3)
    x, f = c.best()
    assert x.shape == (0, 3) and f.shape == (0,)
    for g in range(3):
        x = c.ask()
        assert c.generation == g
        fit = np.array([0.5, 3.0, -1.0, 3.0, 2.0]) + g
        c.tell(fit)
        assert c.generation == g + 1
    bx, bf = c.best()
    assert bf.tolist() == [5.0, 5.0, 4.0]  # best first, ties in the order asked
    np.testing.assert_array_equal(bx, x[[1, 3, 4]])


def test_cmaes_state_dict_of_a_fresh_strategy_is_empty_and_loads():
    c = _cma()
    h = c.state_dict()["fitness_history"]
    assert h.shape == (0, 4)
    d = _cma()
    d.load_state_dict({"fitness_history": h})
    assert d.generation == 0
    np.testing.assert_array_equal(d.ask(), _cma().ask())


def test_cmaes_load_state_dict_refuses_another_shape_and_a_used_strategy():
    for bad in (np.zeros(4), np.zeros((2, 4, 1)), np.zeros((2, 3)), np.zeros((2, 5))):
        with pytest.raises(ValueError, match="CMA-ES state has a history of shape"):
            _cma().load_state_dict({"fitness_history": bad})
    told = _cma()
    told.ask()
    told.tell(np.zeros(4))  # a history, nothing pending
    with pytest.raises(RuntimeError, match="needs a fresh CMAES"):
        told.load_state_dict({"fitness_history": np.zeros((1, 4))})
    asked = _cma()
    asked.ask()  # pending, no history
    with pytest.raises(RuntimeError, match="needs a fresh CMAES"):
        asked.load_state_dict({"fitness_history": np.zeros((1, 4))})


def test_states_of_sizes_above_the_small_integers_load():
    """Sizes above 256, which CPython keeps no single object of: compared by value."""
    es = PlusSelectionES(dim=300, parents=2, offspring=3, seed=1, init_scale=1.0, sigma0=0.5)
    es.tell(_sphere(es.ask()))
    again = PlusSelectionES(dim=300, parents=2, offspring=3, seed=1, init_scale=1.0, sigma0=0.5)
    again.load_state_dict({k: np.array(v) for k, v in es.state_dict().items()})
    np.testing.assert_array_equal(again.ask(), es.ask())
    c = CMAES(dim=2, offspring=300, parents=1, seed=0, init_scale=1.0)
    c.tell(_sphere(c.ask()))
    d = CMAES(dim=2, offspring=300, parents=1, seed=0, init_scale=1.0)
    d.load_state_dict({"fitness_history": np.array(c.state_dict()["fitness_history"])})
    np.testing.assert_array_equal(d.ask(), c.ask())
