"""Mann–Whitney U and effect sizes on samples with known answers, and the exact p at the reported 15 runs a method,
with and without ties, against oracles of the standard library alone (no scipy)."""

import functools
import itertools
import math
import sys
from fractions import Fraction

import numpy as np
import pytest

from evite.experiment.report import RunResult, stats_markdown
from evite.experiment.stats import mann_whitney, u_statistic

#: the runs a method of a full reproduction has (experiment.runs)
RUNS = 15


def test_fully_separated_samples_have_u_zero_and_the_exact_p():
    c = mann_whitney([1, 2, 3, 4, 5], [6, 7, 8, 9, 10])
    assert c.u == 0
    # exact two-sided p: 2 of the C(10, 5) = 252 equally likely rank splits are this extreme
    assert c.p_value == pytest.approx(2 / 252)
    assert c.rank_biserial == -1.0
    assert c.prob_superiority == 0.0


def test_reversed_samples_mirror_the_statistic():
    a, b = [3.1, 4.5, 2.2, 8.0], [1.0, 2.5, 0.5]
    ab, ba = mann_whitney(a, b), mann_whitney(b, a)
    assert ab.u + ba.u == len(a) * len(b)
    assert ab.p_value == pytest.approx(ba.p_value)
    assert ab.rank_biserial == pytest.approx(-ba.rank_biserial)


def test_u_matches_the_pairwise_count_with_ties():
    rng = np.random.default_rng(0)
    a = rng.integers(0, 6, size=15)
    b = rng.integers(1, 7, size=15)
    assert mann_whitney(a, b).u == pytest.approx(u_statistic(a, b))


def test_one_exchange_has_the_exact_p():
    # ranks of a: 1, 2, 4 in a pooled sample of 6: U = 1; two-sided exact p = 2 * P(U <= 1) = 2 * 2/20
    c = mann_whitney([1, 2, 4], [3, 5, 6])
    assert c.u == 1
    assert c.p_value == pytest.approx(0.2)


def test_identical_samples_give_no_evidence():
    c = mann_whitney([5, 5, 5], [5, 5])
    assert c.p_value == 1.0 and c.rank_biserial == 0.0


def test_bad_samples_are_refused():
    with pytest.raises(ValueError, match="'evite' is empty"):
        mann_whitney([], [1.0], name_a="evite")
    with pytest.raises(ValueError, match="non-finite"):
        mann_whitney([1.0, np.nan], [1.0])


def test_samples_a_unit_apart_are_compared_not_taken_for_equal():
    c = mann_whitney([1, 1, 1], [0, 0, 0])
    assert c.u == 9 and c.rank_biserial == 1.0 and c.prob_superiority == 1.0 and c.p_value < 1.0


def test_a_comparison_cannot_be_changed_once_made():
    import dataclasses

    c = mann_whitney([1, 2], [3, 4])
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.p_value = 0.0


# ---------------------------------------------------------------- oracles by other routes than stats.py's


@functools.lru_cache(maxsize=None)
def _splits_by_u(m: int, n: int) -> tuple[int, ...]:
    """How many of the C(m + n, m) orderings of m values of A among n of B, none tied, give A's U = 0, 1, ..., m n:
    Mann and Whitney's (1947) recurrence on the largest value, which is A's (it beats all n of B) or B's."""
    if m == 0 or n == 0:
        return (1,) + (0,) * (m * n)
    a_largest, b_largest = _splits_by_u(m - 1, n), _splits_by_u(m, n - 1)
    return tuple((a_largest[u - n] if u >= n else 0) + (b_largest[u] if u < len(b_largest) else 0)
                 for u in range(m * n + 1))


def _untied_oracle(u: int, m: int, n: int) -> Fraction:
    """The exact two-sided p of an untied U by the recurrence's counts."""
    counts = _splits_by_u(m, n)
    far = [v for v in range(m * n + 1) if abs(2 * v - m * n) >= abs(2 * u - m * n)]
    return Fraction(sum(counts[v] for v in far), math.comb(m + n, m))


def _tied_oracle(a, b) -> Fraction:
    """The exact two-sided p of samples with ties, every split enumerated by how many of each tied value go to A:
    c_g of group g's t_g make prod C(t_g, c_g) splits, whose U counts A's c_g against B's values below, and half
    against B's values equal."""
    values = sorted(set(a) | set(b))
    sizes = [list(a).count(v) + list(b).count(v) for v in values]

    def u_of(taken):
        below, u2 = 0, 0  # B's values below the group, and twice U
        for c, t in zip(taken, sizes):
            u2 += 2 * c * below + c * (t - c)
            below += t - c
        return u2

    observed = u_of([list(a).count(v) for v in values])
    centre = len(a) * len(b)  # twice the mean U
    extreme = total = 0
    for taken in itertools.product(*[range(t + 1) for t in sizes]):
        if sum(taken) != len(a):
            continue
        ways = math.prod(math.comb(t, c) for t, c in zip(sizes, taken))
        total += ways
        extreme += ways if abs(u_of(taken) - centre) >= abs(observed - centre) else 0
    assert total == math.comb(len(a) + len(b), len(a))
    return Fraction(extreme, total)


def test_the_oracles_agree_with_brute_force_at_small_sizes():
    # every split of 3 + 4 values, with and without ties, counted one by one
    for a, b in (([1, 4, 6], [2, 3, 5, 7]), ([1, 2, 2], [2, 3, 3, 1])):
        pooled = a + b

        def u2(group):
            rest = [pooled[k] for k in range(len(pooled)) if k not in group]
            return sum(2 * (pooled[k] > y) + (pooled[k] == y) for k in group for y in rest)

        splits = list(itertools.combinations(range(len(pooled)), len(a)))
        obs = u2(range(len(a)))
        want = Fraction(sum(abs(u2(g) - 12) >= abs(obs - 12) for g in splits), len(splits))
        assert _tied_oracle(a, b) == want
        if len(set(pooled)) == len(pooled):
            assert _untied_oracle(obs // 2, len(a), len(b)) == want


@pytest.mark.parametrize("seed", range(6))
def test_the_p_at_15_runs_without_ties_is_the_exact_one(seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=RUNS) + 0.4 * seed
    b = rng.normal(size=RUNS)
    c = mann_whitney(a, b)
    assert c.u == u_statistic(a, b) and c.u == int(c.u)
    assert c.p_value == float(_untied_oracle(int(c.u), RUNS, RUNS))


def test_the_p_of_15_runs_above_15_is_two_splits_in_all():
    # with ties within each sample too: only the two complete separations are as extreme
    for a, b in ((np.arange(RUNS) + RUNS, np.arange(RUNS)), (np.full(RUNS, 2.0), np.full(RUNS, 1.0))):
        c = mann_whitney(a, b)
        assert c.u == RUNS * RUNS and c.p_value == 2 / math.comb(2 * RUNS, RUNS)


@pytest.mark.parametrize("seed", range(6))
def test_the_p_at_15_runs_with_ties_counts_the_splits_given_the_ties(seed):
    # run means on a coarse grid, as collisions or saturated coverage give them: many ties within and across
    rng = np.random.default_rng(100 + seed)
    a = rng.integers(0, 5 + seed, size=RUNS).astype(float)
    b = rng.integers(seed % 3, 6 + seed, size=RUNS).astype(float)
    c = mann_whitney(a, b)
    assert c.u == u_statistic(a, b)
    assert c.p_value == float(_tied_oracle(a.tolist(), b.tolist()))


def test_stats_md_prints_the_exact_p_of_15_runs_and_says_which_p_it_is():
    rng = np.random.default_rng(7)
    results = []
    for method, shift in (("im", 0.0), ("evite", 0.8)):
        for run in range(RUNS):
            p1 = np.round(1000 + 100 * (rng.normal(size=4) + shift))
            results.append(RunResult("easy", method, run, p1, p1 // 2, np.zeros(4), np.zeros((2, 2)), np.zeros((2, 2)),
                                     7, 3, "footprint"))
    text = stats_markdown(results)
    assert "p: exact and two-sided" in text and "no normal approximation" in text and "given the ties" in text
    row = next(line for line in text.splitlines() if line.startswith("| easy | p1 |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    means = {m: [r.p1.mean() for r in results if r.method == m] for m in ("im", "evite")}
    assert len(set(means["im"]) | set(means["evite"])) == 2 * RUNS  # no ties: the untied oracle holds
    u = u_statistic(means["evite"], means["im"])
    assert cells[2:4] == ["EvITE", "IM"] and float(cells[6]) == u
    assert cells[7] == f"{float(_untied_oracle(int(u), RUNS, RUNS)):.3g}"


def test_the_p_of_samples_whose_splits_overflow_64_bits_is_still_exact():
    # C(80, 40) and C(70, 35) splits are beyond an int64: the counts go on in Python's integers, and stay exact
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 1000))
    rng = np.random.default_rng(11)
    a, b = rng.normal(size=40) + 0.3, rng.normal(size=40)
    c = mann_whitney(a, b)
    assert math.comb(80, 40) > 2 ** 63 and c.p_value == float(_untied_oracle(int(c.u), 40, 40))
    a, b = rng.integers(0, 5, size=35).astype(float), rng.integers(1, 6, size=35).astype(float)
    assert mann_whitney(a, b).p_value == float(_tied_oracle(a.tolist(), b.tolist()))
