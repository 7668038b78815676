"""Statistics over seeds for tables and comparisons (issue 41), with SciPy.

With 5 seeds per row a percentile bootstrap undercovers, so intervals are BCa bootstrap 95 % CIs of the
mean over seeds (``scipy.stats.bootstrap``, 10,000 resamples, a fixed seed); comparisons are exact
permutation tests of the difference of means (``scipy.stats.permutation_test`` over every split of the
pooled seeds: 252 for 5 against 5; a Monte Carlo test of 10,000 random splits beyond 100,000 splits), with
the probability of improvement P(X > Y) + P(X = Y) / 2 over seed pairs (Agarwal et al. 2021) and Holm's
step-down correction over the comparisons of one table. The interquartile mean is
``scipy.stats.trim_mean(x, 0.25)``. The std convention everywhere is the population std over seeds
(``ddof = 0``), as the tables before this module.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats as sps

LEVEL = 0.95
RESAMPLES = 10_000


ALTERNATIVES = ("two-sided", "greater", "less")


def finite(x) -> np.ndarray:
    x = np.asarray(x, np.float64)
    return x[np.isfinite(x)]


def iqm(x) -> float:
    x = finite(x)
    return float(sps.trim_mean(x, 0.25)) if len(x) else float("nan")


def bootstrap_ci(x, level: float = LEVEL, seed: int = 0) -> tuple[float, float]:
    """BCa bootstrap CI of the mean of ``x`` (NaNs dropped); a point for one value or all-equal values."""
    x = finite(x)
    if len(x) == 0:
        return float("nan"), float("nan")
    if len(x) == 1 or np.all(x == x[0]):
        return float(x[0]), float(x[0])
    res = sps.bootstrap((x,), np.mean, confidence_level=level, n_resamples=RESAMPLES, method="BCa",
                        random_state=np.random.default_rng(seed))
    lo, hi = res.confidence_interval
    if not (np.isfinite(lo) and np.isfinite(hi)):  # BCa degenerate (e.g. one outlier): fall back to percentile
        res = sps.bootstrap((x,), np.mean, confidence_level=level, n_resamples=RESAMPLES, method="percentile",
                            random_state=np.random.default_rng(seed))
        lo, hi = res.confidence_interval
    return float(lo), float(hi)


MAX_EXACT = 100_000  # splits; beyond, a Monte Carlo test of RESAMPLES random splits (15 vs 15: 155 million)


def permutation_p(x, y, alternative: str = "two-sided") -> float:
    """Permutation test of mean(x) - mean(y) over every split of the pooled values (exact up to
    ``MAX_EXACT`` splits, else ``RESAMPLES`` random splits with a fixed seed): two-sided, or one-sided,
    ``greater`` (H1: x above y; the share of splits whose difference is at least the observed) or ``less``
    (H1: x below y)."""
    if alternative not in ALTERNATIVES:
        raise ValueError(f"alternative must be one of {ALTERNATIVES}, got {alternative!r}")
    x, y = finite(x), finite(y)
    if len(x) < 2 or len(y) < 2:
        return float("nan")
    exact = math.comb(len(x) + len(y), len(x)) <= MAX_EXACT
    res = sps.permutation_test((x, y), lambda a, b, axis=-1: np.mean(a, axis=axis) - np.mean(b, axis=axis),
                               permutation_type="independent", alternative=alternative,
                               n_resamples=np.inf if exact else RESAMPLES, random_state=0, vectorized=True)
    return float(min(1.0, res.pvalue))


def prob_improvement(x, y) -> float:
    """P(X > Y) + P(X = Y) / 2 over every pair of a seed of ``x`` and a seed of ``y``."""
    x, y = finite(x), finite(y)
    if not len(x) or not len(y):
        return float("nan")
    d = x[:, None] - y[None, :]
    return float(np.mean(d > 0) + 0.5 * np.mean(d == 0))


def holm(pvalues) -> np.ndarray:
    """Holm's step-down adjusted p-values (NaNs stay NaN and do not count as comparisons)."""
    p = np.asarray(pvalues, np.float64)
    out = np.full_like(p, np.nan)
    ok = np.flatnonzero(np.isfinite(p))
    order = ok[np.argsort(p[ok], kind="stable")]
    m, running = len(order), 0.0
    for i, j in enumerate(order):
        running = max(running, min(1.0, (m - i) * p[j]))
        out[j] = running
    return out


def summary(x) -> dict:
    """Mean, population std, IQM, BCa 95 % CI and the per-seed values of one row."""
    v = finite(x)
    lo, hi = bootstrap_ci(v)
    return {"n": int(len(v)), "mean": float(np.mean(v)) if len(v) else float("nan"),
            "std": float(np.std(v)) if len(v) else float("nan"), "iqm": iqm(v), "ci": (lo, hi),
            "values": [float(a) for a in v]}


def compare(pairs: list[tuple[str, np.ndarray, str, np.ndarray]], alpha: float = 0.05,
            alternative: str = "two-sided") -> list[dict]:
    """Each ``(label_a, a, label_b, b)``: the difference of means, the permutation p (``permutation_p``: two-sided, or
    one-sided: ``greater``, H1 a above b; ``less``, H1 a below b), its Holm-adjusted p over all the pairs
    given, P(A > B), and a verdict: "A above B" / "A below B" where the adjusted p is below ``alpha``, else
    "within noise"."""
    rows = []
    for la, a, lb, b in pairs:
        rows.append({"a": la, "b": lb, "diff": float(np.mean(finite(a)) - np.mean(finite(b))),
                     "p": permutation_p(a, b, alternative), "p_improve": prob_improvement(a, b)})
    for r, ph in zip(rows, holm([r["p"] for r in rows])):
        r["p_holm"] = float(ph)
        r["verdict"] = ("within noise" if not (ph < alpha) else
                        f"{r['a']} {'above' if r['diff'] > 0 else 'below'} {r['b']}")
    return rows


__all__ = ["ALTERNATIVES", "bootstrap_ci", "compare", "holm", "iqm", "permutation_p", "prob_improvement", "summary"]
