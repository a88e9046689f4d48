"""Significance between methods: Mann–Whitney U over runs, with effect sizes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Comparison:
    """A two-sided Mann–Whitney U test of sample a against sample b."""

    a: str
    b: str
    n_a: int
    n_b: int
    u: float  #: U statistic of a (the number of pairs where a beats b, ties counting one half)
    p_value: float  #: two-sided
    rank_biserial: float  #: 2 U / (n_a n_b) - 1, in [-1, 1]; > 0 when a tends to exceed b
    prob_superiority: float  #: U / (n_a n_b): Pr(a > b) + Pr(a = b) / 2
    median_a: float
    median_b: float


def mann_whitney(a, b, *, name_a: str = "a", name_b: str = "b") -> Comparison:
    """Two-sided Mann–Whitney U test (exact for small samples without ties, else normal with tie correction).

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
    if np.ptp(np.concatenate([x, y])) == 0:
        # every value equal: no evidence either way
        u, p = x.size * y.size / 2.0, 1.0
    else:
        from scipy import stats as _st  # imported here: scipy.stats costs most of a second, and most commands never test

        res = _st.mannwhitneyu(x, y, alternative="two-sided", method="auto")
        u, p = float(res.statistic), float(res.pvalue)
    nn = x.size * y.size
    return Comparison(name_a, name_b, x.size, y.size, u, p, 2.0 * u / nn - 1.0, u / nn, float(np.median(x)), float(np.median(y)))


def u_statistic(a, b) -> float:
    """U of a by counting pairs (a brute-force reference): a > b counts 1, a = b counts one half."""
    x = np.asarray(a, dtype=float).ravel()[:, None]
    y = np.asarray(b, dtype=float).ravel()[None, :]
    return float((x > y).sum() + 0.5 * (x == y).sum())
