"""Significance between methods: Mann–Whitney U over runs, with effect sizes.

The p reported is the exact two-sided p of U: the share of all C(n_a + n_b,
n_a) equally likely splits of the pooled runs into groups of the two sizes
whose U lies at least as far from its mean n_a n_b / 2 as the observed one.
Without ties this is the exact Mann–Whitney p, whose counts of splits by U
are the coefficients of the Gaussian binomial [n_a + n_b, n_a]_q (fast at
any size). Tied values take their mid-rank, and the splits are then counted
given those ties (the exact permutation test of U), one value at a time by
their rank sums, which takes time as the fourth power of the runs (well
under a second at 50 runs a method). Counts are integers throughout, exact;
no normal approximation is made at any size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: what stats.md says of its p (evite.experiment.report)
P_METHOD = ("p: exact and two-sided, the share of all splits of the pooled runs into groups of the two sizes whose U "
            "is as far from n_a n_b / 2 as the observed one or farther (no normal approximation); tied runs take "
            "their mid-rank, and the splits are then counted given the ties.")


@dataclass(frozen=True)
class Comparison:
    """A two-sided Mann–Whitney U test of sample a against sample b."""

    a: str
    b: str
    n_a: int
    n_b: int
    u: float  #: U statistic of a (the number of pairs where a beats b, ties counting one half)
    p_value: float  #: two-sided, exact (see the module's docstring)
    rank_biserial: float  #: 2 U / (n_a n_b) - 1, in [-1, 1]; > 0 when a tends to exceed b
    prob_superiority: float  #: U / (n_a n_b): Pr(a > b) + Pr(a = b) / 2
    median_a: float
    median_b: float


def mann_whitney(a, b, *, name_a: str = "a", name_b: str = "b") -> Comparison:
    """Two-sided Mann–Whitney U test, its p exact with or without ties (the module's docstring says how).

    Raises:
        ValueError: a sample is empty or not finite.
    """
    x = np.asarray(a, dtype=float).ravel()
    y = np.asarray(b, dtype=float).ravel()
    for name, s in ((name_a, x), (name_b, y)):
        if s.size == 0:
            raise ValueError(f"sample {name!r} is empty")
        if not np.isfinite(s).all():
            raise ValueError(f"sample {name!r} has non-finite values")
    ranks2 = _doubled_midranks(np.concatenate([x, y]))
    sum2 = int(ranks2[: x.size].sum())
    # U from a's rank sum: R_a - n_a (n_a + 1) / 2, in halves
    u = (sum2 - x.size * (x.size + 1)) / 2.0
    if np.unique(ranks2).size == ranks2.size:
        p = _untied_p(x.size, y.size, int(u))
    else:
        p = _tied_p(ranks2, x.size, sum2)
    nn = x.size * y.size
    return Comparison(name_a, name_b, x.size, y.size, u, p, 2.0 * u / nn - 1.0, u / nn, float(np.median(x)), float(np.median(y)))


def _doubled_midranks(pooled: np.ndarray) -> np.ndarray:
    """Twice each value's mid-rank (1-based) in the pooled sample: integers, ties sharing the mean of their ranks."""
    _, group, sizes = np.unique(pooled, return_inverse=True, return_counts=True)
    last = np.cumsum(sizes)  # each group's last rank
    return (2 * last - sizes + 1)[group].astype(np.int64)  # first + last = (last - size + 1) + last


def _int_dtype(count: int):
    """int64 while every count stays below ``count`` < 2^61 (with room for the sums of two), Python ints beyond."""
    return np.int64 if count < 2 ** 61 else object


def _untied_p(n_a: int, n_b: int, u: int) -> float:
    """Share of the splits without ties whose U is at least as far from n_a n_b / 2 as ``u``."""
    n, m = n_a + n_b, min(n_a, n_b)
    total = math.comb(n, m)
    # counts[u]: splits with that U, the coefficients of [n, m]_q = prod over i = 1..m of (1 - q^(n-m+i)) / (1 - q^i);
    # each factor changes a coefficient from those below it only, so the series cut after degree n_a n_b is exact
    counts = np.zeros(n_a * n_b + 1, _int_dtype(total))
    counts[0] = 1
    for i in range(1, m + 1):
        a = n - m + i
        counts[a:] = counts[a:] - counts[:-a]  # times (1 - q^a): nothing once a is past the series' end
        for r in range(i):  # divided by (1 - q^i): a running sum along each residue class mod i
            counts[r::i] = np.cumsum(counts[r::i])
    far = np.abs(2 * np.arange(counts.size) - n_a * n_b) >= abs(2 * u - n_a * n_b)
    return float(int(counts[far].sum()) / total)


def _tied_p(ranks2: np.ndarray, n_a: int, observed: int) -> float:
    """Share of the n_a-subsets of the pooled doubled mid-ranks whose sum lies at least as far from its mean as
    ``observed`` (U and a's rank sum differ by a constant, so their distances from their means are the same)."""
    total = math.comb(ranks2.size, n_a)
    top = int(np.sort(ranks2)[::-1][:n_a].sum())
    # ways[k, s]: subsets of k of the values seen so far whose doubled rank sum is s
    ways = np.zeros((n_a + 1, top + 1), _int_dtype(total))
    ways[0, 0] = 1
    for r in ranks2:
        r = int(r)
        # each value joins the subsets made before it (numpy copies the right side, which overlaps the left)
        ways[1:, r:] += ways[:-1, : top + 1 - r]
    centre = n_a * (ranks2.size + 1)  # the doubled rank sum's mean: n_a times the mean doubled rank, N + 1
    far = np.abs(np.arange(top + 1) - centre) >= abs(observed - centre)
    return float(int(ways[n_a][far].sum()) / total)


def u_statistic(a, b) -> float:
    """U of a by counting pairs (a brute-force reference): a > b counts 1, a = b counts one half."""
    x = np.asarray(a, dtype=float).ravel()[:, None]
    y = np.asarray(b, dtype=float).ravel()[None, :]
    return float((x > y).sum() + 0.5 * (x == y).sum())
