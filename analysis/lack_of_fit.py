"""Lack of fit of a straight line to a quantity's V_in case means, over impact points.

"N_ej against V_in shows nonlinear characteristics" is a statement about any departure from a line,
not only a bend a quadratic term catches: a threshold (nothing ejected below some V_in, then a rise)
or a kink at one speed is nonlinear too. Here each impact point carries one value per V_in level (the
mean of its impacts there); the line is fitted to the levels' means, and each level's departure from
it is read as a share of the line's rise over the V_in range (a share, like LINEAR_MARGIN, does not
grow or shrink with the number of points). Each share's standard error is the ratio estimator's over
the points: the points move together at every V_in (one seeded surface), so their departures are the
units. A Hotelling test of all departures at once (K - 2 of them for K levels) gives the classical
lack-of-fit p-value, reported beside the margin verdict (analysis/claims.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd


@dataclass(frozen=True)
class LackOfFit:
    levels: np.ndarray
    """The V_in levels (m/s) with a value at every kept point."""
    share: np.ndarray
    """Each level's mean departure from the line over the line's rise over the V_in range."""
    se: np.ndarray
    """Each share's standard error over the points."""
    points: int
    """The impact points with a value at every level (the others are left out)."""
    n: int
    """The impacts those points hold."""
    p_value: float
    """Hotelling's test that every departure is zero (NaN when the points are too few for it)."""

    @property
    def df(self) -> float:
        return self.points - 1.0


def point_grid(x: np.ndarray, y: np.ndarray, points: np.ndarray | None) -> tuple[pd.DataFrame, int]:
    """(points x V_in levels of the points' mean values, the impacts in it), complete points only;
    without points the k-th impact of each level stands for a point (independent impacts: a random
    pairing across levels leaves the departures' covariance unbiased)."""
    table = pd.DataFrame({"x": x, "y": y}).dropna()
    table = table[np.isfinite(table.x) & np.isfinite(table.y)]
    if points is None:
        table["p"] = table.groupby("x").cumcount().to_numpy()
    else:
        table["p"] = np.asarray(points)[table.index.to_numpy()]
    grid = table.pivot_table(index="p", columns="x", values="y", aggfunc="mean").dropna()
    n = int(table[table.p.isin(grid.index)].shape[0])
    return grid, n


def _hotelling_p(u: np.ndarray) -> float:
    """P-value of Hotelling's one-sample T^2 that the rows' mean is zero (rows: points)."""
    from scipy import stats

    g, q = u.shape
    if q == 0 or g <= q:
        return math.nan
    mean, cov = u.mean(axis=0), np.atleast_2d(np.cov(u, rowvar=False))
    if not np.any(mean):
        return 1.0
    t2 = g * float(mean @ np.linalg.pinv(cov) @ mean)
    if not math.isfinite(t2):
        return 0.0
    return float(stats.f.sf(t2 * (g - q) / (q * (g - 1)), q, g - q))


def lack_of_fit(x: np.ndarray, y: np.ndarray, points: np.ndarray | None = None) -> LackOfFit | None:
    """The departures of y's V_in means from their straight line, each as a share of the line's rise;
    None with fewer than three V_in levels or three complete points, or a line that does not rise."""
    grid, n = point_grid(np.asarray(x, float), np.asarray(y, float), points)
    levels = grid.columns.to_numpy(float)
    if levels.size < 3 or len(grid) < 3:
        return None
    design = np.column_stack([np.ones_like(levels), levels])
    coef_of = np.linalg.pinv(design)  # 2 x K: a point's line from its K values
    resid_of = np.eye(levels.size) - design @ coef_of
    values = grid.to_numpy(float)  # points x K
    departures = values @ resid_of.T
    rises = (values @ coef_of.T)[:, 1] * (levels.max() - levels.min())
    mean_rise = float(rises.mean())
    if mean_rise == 0:
        return None
    share = departures.mean(axis=0) / mean_rise
    linear = (departures - np.outer(rises, share)) / mean_rise  # the ratio estimator's linearisation
    se = linear.std(axis=0, ddof=1) / math.sqrt(len(grid))
    basis = np.linalg.eigh(resid_of)[1][:, -(levels.size - 2):]  # the K - 2 departures' own directions
    return LackOfFit(levels, share, se, len(grid), n, _hotelling_p(values @ basis))
