"""Mann–Whitney U and effect sizes on samples with known answers."""

import numpy as np
import pytest

from evite.experiment.stats import mann_whitney, u_statistic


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
