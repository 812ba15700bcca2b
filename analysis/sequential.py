"""Group-sequential stopping for impact points added round by round.

Ten impact points per case decide some of the paper's statements after four and leave others open at
eighty. Adding points until an interval is narrow enough, or until a verdict is decided, is only honest if
the rule is fixed before the first run: looking after every round with the fixed-n 95% interval and
stopping at the first one that excludes zero decides a true null far more often than 5% of the time.

The rule here is the one clinical trials use for the same problem: an alpha-spending function
(Lan & DeMets 1983) of O'Brien-Fleming type, alpha(t) = 2 - 2 Phi(z_{1-alpha/2} / sqrt(t)), where t is the
information fraction (points so far / largest number of points). At each look the interval is the
*repeated confidence interval* (Jennison & Turnbull 2000, ch. 9): mean +- c_k se with the look's critical
value c_k, whose crossing probabilities under the null add up to alpha over all looks. So any verdict read
from any look, including the one where the campaign stopped, keeps a 95% simultaneous coverage. Early
looks spend almost nothing (c_1 = 4.9 at the first of five), the last one nearly the fixed-n 1.96.

The critical values come from the exact recursion on the score process's density (numerical integration
on a grid; Armitage, McPherson and Rowe 1969), so they are deterministic, unlike a Monte Carlo
multivariate normal. For the few points of a case the normal value is carried to Student's t with the
look's degrees of freedom by keeping its two-sided level.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

GRID_POINTS = 401
"""Points (odd, for Simpson's rule) of the grid over each look's continuation region."""
GRID_HALF_WIDTH = 12.0
"""A look that spends nothing keeps scores within +-12 standard deviations: beyond, the density is
below 1e-30."""

STOP_DECIDED = "decided"
STOP_PRECISE = "precise"
STOP_MAX_POINTS = "max points"
CONTINUE = "continue"


def obrien_fleming_spent(t: float, alpha: float = 0.05) -> float:
    """The two-sided error spent by information fraction t (0 < t <= 1): alpha at t = 1."""
    if not 0 < t <= 1:
        raise ValueError(f"information fraction must be in (0, 1], got {t}")
    return float(2 - 2 * stats.norm.cdf(stats.norm.ppf(1 - alpha / 2) / math.sqrt(t)))


def _simpson_weights(grid: np.ndarray) -> np.ndarray:
    """Simpson's rule weights on an evenly spaced grid of an odd number of points."""
    w = np.ones(grid.size)
    w[1:-1:2], w[2:-1:2] = 4.0, 2.0
    return w * (grid[1] - grid[0]) / 3.0


def _continuation_grid(c: float, t: float) -> np.ndarray:
    """The scores still running after a look at fraction t with critical value c (capped where the look
    spent nothing: c infinite)."""
    b = min(c, GRID_HALF_WIDTH) * math.sqrt(t)
    return np.linspace(-b, b, GRID_POINTS)


@functools.lru_cache(maxsize=256)
def _critical_values(fractions: tuple[float, ...], alpha: float) -> tuple[float, ...]:
    t = np.asarray(fractions)
    spent = np.array([obrien_fleming_spent(x, alpha) for x in t])
    values, previous = [], 0.0
    grid = density = weights = None
    for k, tk in enumerate(t):
        share = spent[k] - previous
        if k == 0:
            def crossed(c):
                return 2 * stats.norm.sf(c)
        else:
            sd = math.sqrt(tk - t[k - 1])

            def crossed(c, grid=grid, density=density, weights=weights, sd=sd, tk=tk):
                edge = c * math.sqrt(tk)
                tails = stats.norm.cdf((-edge - grid) / sd) + stats.norm.sf((edge - grid) / sd)
                return float(np.sum(weights * density * tails))
        c = optimize.brentq(lambda c, s=share: crossed(c) - s, 0.05, 40.0, xtol=1e-9) if share > 1e-15 else math.inf
        values.append(c)
        new_grid = _continuation_grid(c, tk)
        if k == 0:
            density = stats.norm.pdf(new_grid / math.sqrt(tk)) / math.sqrt(tk)
        else:
            kernel = stats.norm.pdf((new_grid[:, None] - grid[None, :]) / sd) / sd
            density = kernel @ (weights * density)
        grid, weights = new_grid, _simpson_weights(new_grid)
        previous = spent[k]
    return tuple(values)


def critical_values(fractions: list[float] | np.ndarray, alpha: float = 0.05) -> np.ndarray:
    """Two-sided critical values c_k (on the z scale) for looks at increasing information fractions,
    each look spending alpha(t_k) - alpha(t_{k-1}) of the O'Brien-Fleming-type function."""
    t = np.asarray(fractions, dtype=float)
    if t.size == 0 or np.any(np.diff(t) <= 0) or t[0] <= 0 or t[-1] > 1:
        raise ValueError(f"information fractions must increase within (0, 1], got {list(t)}")
    return np.asarray(_critical_values(tuple(round(float(x), 12) for x in t), float(alpha)))


T_BOUNDARY_STREAMS = 400_000
"""Simulated null streams behind the t boundaries: the crossing probability each look spends is met to
about +-0.0003 (binomial sd of 0.05 over this many)."""
T_BOUNDARY_MAX_POINTS = 400
"""Looks beyond this many points take the level-carried t: the simulation's cost grows with the looks only,
but by then t and z differ by under 0.5% at every look of 30 points or more."""


def _null_t_statistics(points: tuple[int, ...], streams: int, seed: int) -> np.ndarray:
    """|t| of the running mean at each look of `streams` normal null streams, shape (streams, looks).
    Each look's new values enter only through their sum S ~ N(0, m) and their own sum of squared
    deviations W ~ chi2(m - 1), independent of S: the same statistics as drawing every value, in
    memory of one number per look."""
    rng = np.random.default_rng(seed)
    total = np.zeros(streams)
    squares = np.zeros(streams)
    out = np.empty((streams, len(points)))
    previous = 0
    for k, n in enumerate(points):
        m = n - previous
        s = rng.normal(0.0, math.sqrt(m), streams)
        w = rng.chisquare(m - 1, streams) if m > 1 else np.zeros(streams)
        total += s
        squares += w + s * s / m
        var = (squares - total * total / n) / (n - 1) if n > 1 else np.full(streams, np.nan)
        out[:, k] = np.abs(total / n) / np.sqrt(var / n)
        previous = n
    return out


@functools.lru_cache(maxsize=128)
def _t_critical_values(points: tuple[int, ...], max_points: int, alpha: float, streams: int) -> tuple[float, ...]:
    spent = [obrien_fleming_spent(min(n, max_points) / max_points, alpha) for n in points]
    t = _null_t_statistics(points, streams, seed=20220052)
    alive = np.ones(streams, dtype=bool)
    values, previous = [], 0.0
    for k, n in enumerate(points):
        crossings = int(round((spent[k] - previous) * streams))
        column = t[alive, k]
        if n < 2 or crossings < 1 or column.size <= crossings:
            c = math.inf
        else:
            c = float(np.partition(column, column.size - crossings - 1)[column.size - crossings - 1])
        values.append(c)
        alive &= ~(t[:, k] > c)
        previous = spent[k]
    return tuple(values)


def t_boundaries(points: list[int], max_points: int, alpha: float = 0.05) -> np.ndarray:
    """Critical values for Student's t statistic of the running mean at looks with these point counts:
    each look's crossing probability under a normal null is the O'Brien-Fleming spending's increment,
    found by simulating the t statistics themselves (deterministic seed). Carrying the normal boundaries
    to t by their level leaks when the first looks have few points (5.9% instead of 5% at eight looks
    of ten points: docs/notebook/2026-12-24-adaptive-points.md); these do not. Beyond
    T_BOUNDARY_MAX_POINTS the level-carried values are returned."""
    counts = tuple(int(n) for n in points)
    if counts[-1] > T_BOUNDARY_MAX_POINTS:
        z = critical_values([min(n, max_points) / max_points for n in counts], alpha)
        return np.array([t_critical(c, n - 1) for c, n in zip(z, counts)])
    return np.asarray(_t_critical_values(counts, int(max_points), float(alpha), T_BOUNDARY_STREAMS))


def t_critical(z: float, df: float) -> float:
    """The Student-t critical value with the same two-sided level as the normal's z."""
    if not math.isfinite(z):
        return z
    return float(stats.t.isf(stats.norm.sf(z), df)) if df > 0 else float("inf")


@dataclass(frozen=True)
class SequentialRule:
    """A stopping rule fixed before the first run: at most `max_points` impact points per case, looked at
    after each of `rounds` rounds of equal size; a case stops when its repeated interval excludes zero
    (decided), or its half-width is at most `target_relative_half_width` of |mean| (precise), or at
    `max_points`."""
    max_points: int
    rounds: int
    target_relative_half_width: float | None = None
    alpha: float = 0.05

    def __post_init__(self):
        if self.rounds < 1 or self.max_points < self.rounds:
            raise ValueError(f"need 1 <= rounds <= max_points, got rounds {self.rounds}, max_points {self.max_points}")

    def points_after(self, round_: int) -> int:
        """The planned impact points per case once round `round_` (1-based) has run."""
        return math.ceil(self.max_points * round_ / self.rounds)

    def boundaries(self, points: list[int]) -> np.ndarray:
        """z critical values for looks at the given point counts (the counts observed so far: Lan-DeMets
        spending takes the real fractions, so a round with failed runs spends its own share)."""
        return critical_values([min(n, self.max_points) / self.max_points for n in points], self.alpha)

    def t_boundaries(self, points: list[int]) -> np.ndarray:
        """The same looks' critical values for the t statistic (t_boundaries)."""
        return t_boundaries(points, self.max_points, self.alpha)


@dataclass(frozen=True)
class Look:
    """One case's state after a round: the repeated interval and whether (and why) it stops."""
    n: int
    mean: float
    low: float
    high: float
    critical: float
    """The spending's boundary on the normal scale, z."""
    decision: str
    critical_t: float = math.inf
    """The factor on the standard error the interval used: the t boundary of this look."""


def look(values: np.ndarray, rule: SequentialRule, history: list[int], null: float | None = 0.0) -> Look:
    """The repeated confidence interval of the values' mean at this look (`history`: point counts of all
    looks so far, this one last) and the rule's decision. `null`: the value a claim's verdict is about
    (0 for a paired difference or a slope: decided once the interval excludes it); None for a case's
    mean (N_ej, e_r), which stops on precision or at max_points only."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = x.size
    if n < 2:
        return Look(n, float("nan"), float("nan"), float("nan"), float("inf"),
                    STOP_MAX_POINTS if n >= rule.max_points else CONTINUE)
    z = rule.boundaries(history)[-1]
    c = float(rule.t_boundaries(history)[-1])
    mean, se = float(x.mean()), float(x.std(ddof=1) / math.sqrt(n))
    low, high = mean - c * se, mean + c * se
    if null is not None and (low > null or high < null):
        decision = STOP_DECIDED
    elif rule.target_relative_half_width is not None and mean != 0 \
            and c * se <= rule.target_relative_half_width * abs(mean):
        decision = STOP_PRECISE
    elif n >= rule.max_points:
        decision = STOP_MAX_POINTS
    else:
        decision = CONTINUE
    return Look(n, mean, low, high, z, decision, c)


def run_stream(stream: np.ndarray, rule: SequentialRule, null: float | None = 0.0) -> Look:
    """Feed one case's outcomes round by round until the rule stops; the last look."""
    history: list[int] = []
    for r in range(1, rule.rounds + 1):
        n = min(rule.points_after(r), stream.size)
        history.append(n)
        result = look(stream[:n], rule, history, null)
        if result.decision != CONTINUE:
            return result
    return result


def simulated_error_rate(rule: SequentialRule, effect: float = 0.0, sd: float = 1.0, streams: int = 4000,
                         seed: int = 20220052) -> tuple[float, float]:
    """The fraction of simulated normal outcome streams whose stopping look excludes the true effect
    (the repeated interval's error), with its 95% Wilson interval's half-width; under a true null this is
    the rate of deciding a direction that is not there."""
    rng = np.random.default_rng(seed)
    wrong = 0
    for _ in range(streams):
        last = run_stream(rng.normal(effect, sd, rule.max_points), rule)
        wrong += int(last.low > effect or last.high < effect)
    p = wrong / streams
    return p, 1.96 * math.sqrt(p * (1 - p) / streams + 1e-12)
