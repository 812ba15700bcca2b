"""The interval every table and figure quotes: a two-sided 95% Student-t interval of a mean."""

from __future__ import annotations

import math


def t_quantile_95(n: int) -> float:
    """t_{0.975, n-1}: the factor on the standard error that makes a two-sided 95% interval of a mean
    of n values; NaN for n < 2 (no spread to estimate)."""
    from scipy import stats

    return float(stats.t.ppf(0.975, n - 1)) if n > 1 else math.nan


def t_quantiles_95(n):
    """t_quantile_95 of every element of an array of counts at once (NaN where n < 2)."""
    import numpy as np
    from scipy import stats

    n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.where(n > 1, stats.t.ppf(0.975, np.maximum(n - 1, 1)), np.nan)


def t_quantile(p: float, df: float) -> float:
    """t_{p, df}: the Student-t quantile at probability p with df degrees of freedom; NaN for df <= 0
    or an undefined df (an interval that has no t behind it, e.g. a sign test's order statistics)."""
    from scipy import stats

    return float(stats.t.ppf(p, df)) if math.isfinite(df) and df > 0 else math.nan


def detectable_factor(df: float) -> float:
    """t_{0.975, df} + t_{0.80, df}: the standard errors a true effect must span to be found by a two-sided
    5% test in 80% of campaigns of this size (the minimum detectable effect is this times the SE)."""
    return t_quantile(0.975, df) + t_quantile(0.80, df)
