"""The statements of Dun et al. 2022 (sections 3.1-3.3 and the conclusions) as checks on a runs table.

Each statement becomes one row: the observable, how it is tested, the measured value with its 95%
interval and n, what the paper says, and one of four verdicts:

- reproduced: the interval lies wholly where the paper says (on the paper's side of zero for a
  direction; inside the paper's range for a value; inside the band for "independent of V_in" or
  "linear");
- contradicted: the interval excludes the paper's value or direction (the other side of zero; outside
  the paper's range or band);
- not shown: the interval holds both, values the paper's statement allows and values it excludes:
  undecided at this n (the row's `points_needed` says how many impact points would decide it);
- not testable here: the campaign lacks what the test needs (too few impacts, a moisture level or a
  speed not run, an observable the scene does not record), or the statement is only visual.

`NOT_REPRODUCED` ("not reproduced") is the word of the two-way verdicts of older tables; no check
returns it, and readers of older claims.csv files still meet it.

Wet-dry comparisons are paired: a wet impact and a dry one pair when they share V_in, the repeat (the
bed seed, as wet beds are relaxed from the dry bed of the same seed, and the impact point) and the value
of every other swept setting the two moisture levels share (a Bond number, an angle); a setting only
the wet runs carry (a Bond number the dry runs leave empty) pairs every wet run with the one dry run.
Trends in V_in are least-squares fits over impacts. The spread of an observable is its standard
deviation per (V_in, w) case, and, in rows of its own, its coefficient of variation (a count's SD grows
with its mean, so a falling spread of N_ej is a statement about the CV); its trend in V_in has a
bootstrap interval. P and E_end are heavy-tailed (a bed nearly at rest at t_end gives P ~ 1e5), so
besides the raw paired difference they are read as paired log ratios ln(wet / dry) and by a sign test
(the median of the points' log ratios with its distribution-free order-statistic interval).

Each row also gives what would decide it: `min_detectable_effect`, the true effect a campaign of this
n finds in 80% of campaigns by a two-sided 5% test, (t_{0.975,df} + t_{0.80,df}) * se, in the units of
`measured`; and `points_needed`, the impact points (impacts where n_points is empty) at which the
observed distance from the nearest boundary the verdict compares with (zero, a bound of the paper's
range or band) equals that detectable effect, the standard error scaled as 1/sqrt(points). Both are
empty where the row has no standard error (a sign test, a row without an interval) or no distance.

Every interval is taken over impact points, not impacts: each repeat hits one seeded point of one bed
seed at every V_in and w, so the impacts of a repeat share that point's surface and move together (the
spread between points is the largest in the campaign). A mean is the mean of the points' means with a
Student-t interval over the points; a fitted coefficient has a cluster-robust (CR1 sandwich) standard
error with the points as clusters and t with points - 1 degrees of freedom; the bootstrap resamples
points. A table without a `repeat` column is taken as independent impacts.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from . import confidence
from .lack_of_fit import lack_of_fit
from .stats import detectable_factor, t_quantile
from .tables import NOT_CASE_COLUMNS, SETTING_PREFIXES

REPRODUCED, CONTRADICTED, NOT_SHOWN, NOT_TESTABLE = "reproduced", "contradicted", "not shown", "not testable here"
NOT_REPRODUCED = "not reproduced"
"""The two-way verdicts' word for contradicted and not shown alike: met only in tables written before them."""
VERDICTS = (REPRODUCED, CONTRADICTED, NOT_SHOWN, NOT_TESTABLE)
V_EJ_READINGS = {"v_ej_launch": "launch", "v_ej_all_left": "all left", "v_ej_t_end": "t_end"}
FLAT_TOLERANCE = 0.2
"""'Independent of V_in': the fitted change over the campaign's V_in range stays within this fraction
of the mean."""
LINEAR_MARGIN = 0.1
"""'Linear': the curvature's share of the rise, the midpoint's departure from the chord of a quadratic
fit over the V_in range divided by the rise over it, stays within +-this. A tenth is where a curve on a
figure of seven speeds stops looking straight: V_in^1.5 over 1-7 m/s departs by 0.10, V_in^2 by 0.19,
and the paper called its dry N_ej(V_in) linear from such a figure. As a share, the margin does not
grow or shrink with the number of points, as the significance of a quadratic term does."""
HIGH_SPEEDS_FROM = 3.0
"""'At almost all V_in' read also over V_in >= this (m/s): the paper's low speeds eject few grains."""
MIN_N = 3
BOOTSTRAP = 2000
POINT = "repeat"
"""The runs-table column that names an impact's point (module docstring): the clusters of every interval."""


@dataclass(frozen=True)
class Estimate:
    value: float
    low: float
    high: float
    n: int
    points: int | None = None
    """Impact points the n values sit on; None: the values were taken as independent."""
    se: float = math.nan
    """The standard error behind the interval (NaN: an interval without one, e.g. order statistics)."""
    df: float = math.nan
    """The t's degrees of freedom of that interval."""
    bounds: tuple[float, ...] = ()
    """What the verdict compared the interval with (zero, the paper's range, a band): the distances
    `points_needed` is measured from."""

    @property
    def estimable(self) -> bool:
        return self.n >= MIN_N and math.isfinite(self.low) and math.isfinite(self.high)


def t_interval(centre: float, se: float, df: float, n: int, points: int | None = None) -> Estimate:
    """The two-sided Student-t interval centre +- t_{0.975,df} se (95%, or a sequential look's coverage:
    analysis/confidence.py), with what made it."""
    half = t_quantile(confidence.upper_probability(), df) * se
    return Estimate(centre, centre - half, centre + half, n, points, se, df)


def points_of(runs: pd.DataFrame | pd.Series) -> np.ndarray | None:
    """Each row's impact point, or None when the table does not say (a hand-made table)."""
    if isinstance(runs, pd.Series):
        names = runs.index.names
        return runs.index.get_level_values(POINT).to_numpy() if POINT in names else None
    return runs[POINT].to_numpy() if POINT in runs else None


def _finite(values: pd.Series) -> np.ndarray:
    v = pd.to_numeric(values, errors="coerce").to_numpy(float)
    return v[np.isfinite(v)]


def mean_estimate(values: pd.Series, points: np.ndarray | None = None) -> Estimate:
    """The mean with its 95% interval: over the values, or over the points' means when each value's
    impact point is given."""
    v = pd.to_numeric(values, errors="coerce").to_numpy(float)
    keep = np.isfinite(v)
    if points is None:
        v = v[keep]
        n = v.size
        if n < MIN_N:
            return Estimate(float(v.mean()) if n else math.nan, math.nan, math.nan, n)
        return t_interval(float(v.mean()), float(v.std(ddof=1)) / math.sqrt(n), n - 1, n)
    means = pd.Series(v[keep]).groupby(np.asarray(points)[keep]).mean().to_numpy()
    n, g = int(keep.sum()), means.size
    centre = float(means.mean()) if g else math.nan
    if n < MIN_N or g < 2:
        return Estimate(centre, math.nan, math.nan, n, g)
    return t_interval(centre, float(means.std(ddof=1)) / math.sqrt(g), g - 1, n, g)


def point_values(values: pd.Series, points: np.ndarray | None) -> np.ndarray:
    """One value per impact point (the mean of its finite values), or the finite values themselves
    when the table names no points: the units a distribution-free test counts."""
    v = pd.to_numeric(values, errors="coerce").to_numpy(float)
    keep = np.isfinite(v)
    if points is None:
        return v[keep]
    return pd.Series(v[keep]).groupby(np.asarray(points)[keep]).mean().to_numpy()


def median_estimate(values: pd.Series, points: np.ndarray | None = None) -> Estimate:
    """The sign test's reading: the median of the points' values with the order-statistic interval
    [x_(k), x_(g+1-k)], k the largest with coverage 1 - 2 P(Binom(g, 1/2) < k) >= 95%. It assumes no
    shape of the distribution, so one impact with P = 4e5 moves it no more than any other positive one;
    fewer than 6 points give no interval."""
    from scipy import stats

    x = np.sort(point_values(values, points))
    g, n = x.size, int(np.isfinite(pd.to_numeric(values, errors="coerce")).sum())
    centre = float(np.median(x)) if g else math.nan
    level = confidence.coverage()
    ks = [k for k in range(1, g // 2 + 1) if 1 - 2 * stats.binom.cdf(k - 1, g, 0.5) >= level]
    if not ks:
        return Estimate(centre, math.nan, math.nan, n, g if points is not None else None)
    k = ks[-1]
    return Estimate(centre, float(x[k - 1]), float(x[g - k]), n, g if points is not None else None)


def _fit(x: np.ndarray, y: np.ndarray, degree: int, points: np.ndarray | None = None):
    """Least-squares polynomial fit: (coefficients, covariance, n, points, t's degrees of freedom);
    the covariance cluster-robust (CR1) over the impact points when they are given, None (and the
    points too few) when no interval can be had; None for all when the fit itself is undefined."""
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    n = x.size
    if n < degree + 2 or np.unique(x).size <= degree:
        return None, None, n, None, math.nan
    design = np.vander(x, degree + 1, increasing=True)
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    resid = y - design @ coef
    dof = n - degree - 1
    bread = np.linalg.inv(design.T @ design)
    if points is None:
        return coef, (resid @ resid / dof) * bread, n, None, dof
    labels = np.asarray(points)[keep]
    groups = pd.unique(labels)
    g = groups.size
    if g < degree + 2:  # fewer points than a fit on points needs: no interval
        return coef, None, n, g, math.nan
    scores = np.array([design[labels == k].T @ resid[labels == k] for k in groups])
    cov = (g / (g - 1)) * ((n - 1) / dof) * bread @ (scores.T @ scores) @ bread  # CR1
    return coef, cov, n, g, g - 1


def polyfit_estimate(x: np.ndarray, y: np.ndarray, degree: int, coefficient: int,
                     points: np.ndarray | None = None) -> Estimate:
    """Least-squares polynomial fit of y on x; the estimate of one coefficient (index = power), its
    interval cluster-robust over the impact points when they are given."""
    coef, cov, n, g, df = _fit(x, y, degree, points)
    if coef is None:
        return Estimate(math.nan, math.nan, math.nan, n)
    c = float(coef[coefficient])
    if cov is None:
        return Estimate(c, math.nan, math.nan, n, g)
    var = max(float(cov[coefficient, coefficient]), 0.0)  # >= 0 but for rounding
    return t_interval(c, math.sqrt(var), df, n, g)


def curvature_share(x: np.ndarray, y: np.ndarray, points: np.ndarray | None = None) -> Estimate:
    """The curvature's share of the rise over the V_in range [x0, x1]: y = a + b u + c u^2 with
    u = x - (x0 + x1)/2 puts the whole rise in b (the rise is b (x1 - x0)) and the midpoint's departure
    from the chord in c (c (x1 - x0)^2 / 4), so the share is c (x1 - x0) / (4 b), positive for a curve
    that bends up. Its interval is the delta method on the fit's (cluster-robust) covariance."""
    keep = np.isfinite(x) & np.isfinite(y)
    if not keep.any():
        return Estimate(math.nan, math.nan, math.nan, 0)
    span, mid = float(x[keep].max() - x[keep].min()), float(x[keep].max() + x[keep].min()) / 2
    coef, cov, n, g, df = _fit(x - mid, y, 2, points)
    if coef is None or coef[1] == 0:
        return Estimate(math.nan, math.nan, math.nan, n)
    share = float(coef[2] * span / (4 * coef[1]))
    if cov is None:
        return Estimate(share, math.nan, math.nan, n, g)
    grad = np.array([0.0, -share / coef[1], span / (4 * coef[1])])
    return t_interval(share, math.sqrt(max(float(grad @ cov @ grad), 0.0)), df, n, g)


def pairing_axes(wet: pd.DataFrame, dry: pd.DataFrame) -> tuple[list[str], list[str]]:
    """(the columns a wet run and its dry run must agree on, the wet runs' other axes). Every setting
    that varies among these runs is an axis; one whose values the two levels share (an angle, a Bond
    number both carry) is matched; one they do not share (a Bond number only the wet runs carry, a
    liquid property a dry run leaves empty) belongs to one level, and its values name the wet runs
    that pair with the same dry run."""
    both = pd.concat([wet, dry])
    settings = [c for c in both.columns if c.startswith(SETTING_PREFIXES) and c not in NOT_CASE_COLUMNS
                and both[c].astype(str).nunique() > 1]
    matched = [c for c in settings if set(wet[c].astype(str)) & set(dry[c].astype(str))]
    own = [c for c in settings if c not in matched and wet[c].astype(str).nunique() > 1]
    keys = ["incident_velocity"] + ([POINT] if POINT in both else [])
    return keys + matched, own


def paired_differences(runs: pd.DataFrame, observable: str, wet: float, dry: float = 0.0,
                       speeds: list[float] | None = None) -> pd.Series:
    """observable(w = wet) - observable(w = dry) for every wet run and the dry run that shares its V_in,
    repeat (bed seed and impact point) and every other axis (`pairing_axes`); indexed by those and the
    wet runs' own axes. A wet run whose dry partner is ambiguous (two dry runs agree on every shared
    axis) has no pair, with a warning."""
    sub = runs if speeds is None else runs[runs.incident_velocity.isin(speeds)]
    a, b = sub[np.isclose(sub.moisture, wet)], sub[np.isclose(sub.moisture, dry)]
    keys, own = pairing_axes(a, b)
    b_key = b[keys].astype(str)
    twice = b_key.duplicated(keep=False)
    if twice.any():
        warnings.warn(f"{int(twice.sum())} runs at w = {dry:g} agree on every shared axis ({', '.join(keys)}): "
                      "their partners are ambiguous and left unpaired", RuntimeWarning, stacklevel=2)
    a = a.drop_duplicates(keys + own)
    left = a[keys].astype(str).assign(_a=pd.to_numeric(a[observable], errors="coerce").to_numpy(), _row=range(len(a)))
    right = b_key[~twice].assign(_b=pd.to_numeric(b[observable], errors="coerce")[~twice].to_numpy())
    pairs = left.merge(right, on=keys, how="inner").sort_values("_row")
    index = pd.MultiIndex.from_frame(a.iloc[pairs._row.to_numpy()][keys + own])
    return pd.Series((pairs._a - pairs._b).to_numpy(), index=index, name=observable)


def _spread(values: np.ndarray, axis: int, measure: str) -> np.ndarray:
    """Each case's spread along `axis`: its standard deviation, or that over the absolute mean (CV)."""
    sd = np.nanstd(values, axis=axis, ddof=1)
    return sd if measure == "sd" else sd / np.abs(np.nanmean(values, axis=axis))


def spread_trend(runs: pd.DataFrame, observable: str, seed: int = 20220052, measure: str = "sd") -> Estimate:
    """Slope of the per-(V_in, w) spread (measure "sd": standard deviation; "cv": coefficient of
    variation) against V_in, with a bootstrap 95% interval that resamples impact points (each drawn
    point brings its impacts in every case), or impacts within each case when the table has no points;
    its se is the bootstrap slopes' standard deviation, with points - 1 degrees of freedom."""
    if observable not in runs:
        return Estimate(math.nan, math.nan, math.nan, 0)
    point_ids = points_of(runs)
    table = pd.DataFrame({"v": runs.incident_velocity.to_numpy(float), "w": runs.moisture.to_numpy(float),
                          "y": pd.to_numeric(runs[observable], errors="coerce").to_numpy(float)})
    # without points, the k-th impact of every case stands in a column of its own: resampling the
    # columns then resamples each case's impacts, independently of the other cases' values
    table["point"] = point_ids if point_ids is not None else table.groupby(["v", "w"]).cumcount().to_numpy()
    table = table.dropna(subset=["y"])
    grid = table.pivot_table(index=["v", "w"], columns="point", values="y", aggfunc="mean")
    grid = grid[grid.notna().sum(axis=1) >= 2]
    n = int(grid.notna().to_numpy().sum())
    x = grid.index.get_level_values("v").to_numpy(float)
    if np.unique(x).size < 2:
        return Estimate(math.nan, math.nan, math.nan, n)
    xc = x - x.mean()

    def slope(spreads: np.ndarray) -> np.ndarray:  # least-squares slope of each row of spreads on x
        return spreads @ xc / (xc @ xc)

    m = grid.to_numpy(float)  # cases x points, NaN where a point has no value in a case
    centre = float(slope(_spread(m, 1, measure)))
    draws = np.random.default_rng(seed).integers(0, m.shape[1], (BOOTSTRAP, m.shape[1]))
    with warnings.catch_warnings():  # a draw with fewer than 2 values in a case has no spread: NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        slopes = slope(_spread(m[:, draws], 2, measure).T)  # BOOTSTRAP x cases -> BOOTSTRAP
        low, high = np.nanpercentile(slopes, confidence.tail_percentiles())
        se = float(np.nanstd(slopes, ddof=1))
    return Estimate(centre, float(low), float(high), n, m.shape[1] if point_ids is not None else None,
                    se, m.shape[1] - 1)


def too_few(est: Estimate) -> str:
    on = "" if est.points is None else f" on {est.points} impact point{'s' if est.points != 1 else ''}"
    return f"too few values for an interval (n = {est.n}{on})"


def verdict_sign(est: Estimate, expected: int) -> tuple[str, str]:
    """A direction: +1 the paper says it rises, -1 it falls. An interval that holds zero holds both
    directions: not shown, not a disagreement."""
    if not est.estimable:
        return NOT_TESTABLE, too_few(est)
    if est.low > 0 or est.high < 0:
        if (est.low > 0) == (expected > 0):
            return REPRODUCED, f"the {confidence.label()} interval lies on the paper's side of zero"
        return CONTRADICTED, f"the {confidence.label()} interval lies on the other side of zero"
    return NOT_SHOWN, f"undecided at this n: the {confidence.label()} interval contains zero"


def _band_text(low: float, high: float) -> tuple[str, str]:
    """How an interval inside and outside [low, high] is said, a one-sided band by its one bound."""
    if math.isinf(low):
        return f"below {high:.3g}", f"above {high:.3g}"
    if math.isinf(high):
        return f"above {low:.3g}", f"below {low:.3g}"
    return f"within {low:.3g} to {high:.3g}", f"outside {low:.3g} to {high:.3g}"


def verdict_band(est: Estimate, low: float, high: float, inside: str, outside: str) -> tuple[str, str]:
    """Inside [low, high] is the paper's (`inside`: what it is said to be), outside it is not: reproduced
    when the interval lies within, contradicted when it lies wholly outside, else not shown."""
    if not est.estimable:
        return NOT_TESTABLE, too_few(est)
    within, beyond = _band_text(low, high)
    if low <= est.low and est.high <= high:
        return REPRODUCED, f"the {confidence.label()} interval lies {within}: {inside}"
    if est.high < low or est.low > high:
        return CONTRADICTED, f"the {confidence.label()} interval lies {beyond}: {outside}"
    return NOT_SHOWN, f"undecided at this n: the {confidence.label()} interval holds values {within} and {beyond}"


def verdict_range(est: Estimate, low: float, high: float) -> tuple[str, str]:
    """A value: the paper's range, read as the range its mean lies in."""
    return verdict_band(est, low, high, "the paper's range", "not the paper's range")


def judged(est: Estimate, bounds: tuple[float, ...], verdict: tuple[str, str]) -> tuple[Estimate, str, str]:
    """A check's answer: the estimate carrying the boundaries its verdict compared it with."""
    return (replace(est, bounds=tuple(float(b) for b in bounds)), *verdict)


def judge_sign(est: Estimate, expected: int) -> tuple[Estimate, str, str]:
    return judged(est, (0.0,), verdict_sign(est, expected))


def min_detectable_effect(est: Estimate | None) -> float:
    """The true effect found in 80% of campaigns of this n by a two-sided 5% test, in the units of the
    estimate: (t_{0.975,df} + t_{0.80,df}) * se; NaN without a standard error."""
    if est is None or not (math.isfinite(est.se) and est.se > 0):
        return math.nan
    return detectable_factor(est.df) * est.se


def points_needed(est: Estimate | None) -> float:
    """The impact points (impacts when the values are independent) at which the observed distance from
    the nearest boundary the verdict used equals the minimum detectable effect, the standard error
    scaled as 1/sqrt(points) and the degrees of freedom keeping their offset from the points; NaN
    without a standard error, a boundary or a distance."""
    mde = min_detectable_effect(est)
    if not math.isfinite(mde) or not est.bounds or not math.isfinite(est.value):
        return math.nan
    distance = min(abs(est.value - b) for b in est.bounds)
    now = est.points if est.points is not None else est.n
    if distance <= 0 or now < 2:
        return math.nan
    offset = now - est.df
    need = max(int(math.ceil(now * (2.8016 * est.se / distance) ** 2)), int(offset) + 1)  # z_0.975 + z_0.8
    while need < 10 ** 6 and detectable_factor(need - offset) * est.se * math.sqrt(now / need) > distance:
        need += max(1, need // 50)
    return float(need)


ENERGY_READINGS = (
    ("p_low_v_rises_with_w", "at low V_in moisture intensifies the energy dissipation (P rises)",
     "energy_ratio", "P", "low", +1, "> 0"),
    ("p_high_v_falls_with_w", "at high V_in the trend reverses: moisture resists the dissipation (P falls)",
     "energy_ratio", "P", "high", -1, "< 0"),
    ("e_end_low_v_falls_with_w", "at low V_in moisture intensifies the energy dissipation (E_end falls)",
     "ke_end_j", "E_end", "low", -1, "< 0"),
    ("e_end_high_v_rises_with_w", "at high V_in the trend reverses: moisture resists the dissipation (E_end rises)",
     "ke_end_j", "E_end", "high", +1, "> 0"),
)
"""The energy statements read on heavy-tailed numbers: (id, statement, column, label, speeds, paper's sign,
paper). P = E_in / E_end with the pair's E_in alike, so E_end is P's reciprocal where P is defined, and is
defined too where the bed is at rest at t_end (P empty)."""


@dataclass(frozen=True)
class Claim:
    id: str
    section: str
    statement: str
    observable: str
    test: str
    paper: str
    check: Callable[[pd.DataFrame], tuple[Estimate | None, str, str]]


def _levels(runs: pd.DataFrame) -> tuple[list[float], list[float]]:
    w = sorted(float(x) for x in runs.moisture.unique()) if len(runs) else []
    v = sorted(float(x) for x in runs.incident_velocity.unique()) if len(runs) else []
    return w, v


def _missing(runs: pd.DataFrame, *columns: str) -> str | None:
    gone = [c for c in columns if c not in runs or runs[c].notna().sum() == 0]
    return f"the runs table has no {', '.join(gone)}" if gone else None


def _dry(runs: pd.DataFrame) -> pd.DataFrame:
    return runs[np.isclose(runs.moisture, 0.0)]


def _range_claim(observable: str, low: float, high: float, dry: bool = True, wettest: bool = False,
                 min_speed: float | None = None):
    """The mean over impact points inside the paper's range; `min_speed`: only V_in >= it (m/s)."""
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        w, _ = _levels(runs)
        if wettest:
            if not w or w[-1] <= 0:
                return None, NOT_TESTABLE, "no wet runs"
            sub = runs[np.isclose(runs.moisture, w[-1])]
        else:
            sub = _dry(runs) if dry else runs
        if min_speed is not None:
            sub = sub[sub.incident_velocity >= min_speed - 1e-9]
        est = mean_estimate(sub[observable], points_of(sub))
        return judged(est, (low, high), verdict_range(est, low, high))
    return check


def _trend_claim(observable: str, expected: int, subset: Callable[[pd.DataFrame], pd.DataFrame] = _dry,
                 degree: int = 1, coefficient: int = 1):
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        sub = subset(runs)
        est = polyfit_estimate(sub.incident_velocity.to_numpy(float),
                               pd.to_numeric(sub[observable], errors="coerce").to_numpy(float), degree, coefficient,
                               points_of(sub))
        return judge_sign(est, expected)
    return check


def _scaled(est: Estimate, factor: float) -> Estimate:
    """The estimate of factor times the quantity (a slope times the V_in span: the change over it)."""
    return Estimate(est.value * factor, est.low * factor, est.high * factor, est.n, est.points,
                    est.se * abs(factor), est.df)


def _flat_claim(observable: str):
    """'Independent of V_in': the fitted change over the V_in range inside +-FLAT_TOLERANCE of the mean."""
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        dry = _dry(runs)
        _, v = _levels(dry)
        if len(v) < 2:
            return None, NOT_TESTABLE, "fewer than two V_in"
        slope = polyfit_estimate(dry.incident_velocity.to_numpy(float),
                                 pd.to_numeric(dry[observable], errors="coerce").to_numpy(float), 1, 1, points_of(dry))
        mean = float(np.nanmean(pd.to_numeric(dry[observable], errors="coerce")))
        change = _scaled(slope, v[-1] - v[0])
        band = FLAT_TOLERANCE * abs(mean)
        verdict, why = verdict_band(change, -band, band, "flat", "it changes with V_in")
        if verdict != NOT_TESTABLE:
            why += f" (the change over {v[0]:g}-{v[-1]:g} m/s against +-{100 * FLAT_TOLERANCE:g}% of the mean {mean:.3g})"
        return judged(change, (-band, band), (verdict, why))
    return check


def _pair_levels(runs: pd.DataFrame, wet: str, dry: str, speeds: str | None):
    """(wet w, dry w, the V_in chosen or None for all), or None when the moisture levels were not run."""
    w, v = _levels(runs)
    wet_levels = [x for x in w if x > 0]
    pick = {"wettest": wet_levels[-1:], "lowest_wet": wet_levels[:1], "dry": [0.0] if 0.0 in w else []}
    a, b = pick[wet], pick[dry]
    if not a or not b or a == b:
        return None
    return a[0], b[0], None if speeds is None else (v[:2] if speeds == "low" else v[-2:])


def _log_column(runs: pd.DataFrame, observable: str) -> pd.DataFrame:
    """The runs with the observable replaced by its natural log (NaN where it is not positive)."""
    v = pd.to_numeric(runs[observable], errors="coerce")
    with np.errstate(divide="ignore", invalid="ignore"):
        return runs.assign(**{observable: np.log(v.where(v > 0))})


def _paired_claim(observable: str, expected: int, wet: str = "wettest", dry: str = "dry",
                  speeds: str | None = None, scale: str = "difference", test: str = "mean"):
    """wet/dry: 'wettest', 'lowest_wet' or 'dry'; speeds: None, 'low' (two lowest V_in), 'high' (two
    highest); scale: 'difference' (wet - dry) or 'log' (ln(wet / dry), for heavy-tailed positive
    numbers); test: 'mean' (t over points) or 'sign' (the median's order-statistic interval)."""
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        levels = _pair_levels(runs, wet, dry, speeds)
        if levels is None:
            return None, NOT_TESTABLE, "the moisture levels this needs were not run"
        table = _log_column(runs, observable) if scale == "log" else runs
        diff = paired_differences(table, observable, *levels)
        est = (median_estimate if test == "sign" else mean_estimate)(diff, points_of(diff))
        out = judge_sign(est, expected)
        if test == "sign" and est.estimable:
            above = point_values(diff, points_of(diff))
            out = (*out[:2], f"{out[2]}; {int((above > 0).sum())} of {above.size} points above zero")
        return out
    return check


def _spread_claim(observable: str, measure: str = "sd"):
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        return judge_sign(spread_trend(runs, observable, measure=measure), -1)
    return check


def _dry_tension_claim(runs: pd.DataFrame):
    if why := _missing(runs, "n_tension", "n_compression"):
        return None, NOT_TESTABLE, why
    dry = _dry(runs)
    frac = pd.to_numeric(dry.n_tension, errors="coerce") / (
        pd.to_numeric(dry.n_tension, errors="coerce") + pd.to_numeric(dry.n_compression, errors="coerce"))
    est = mean_estimate(frac, points_of(dry))
    verdict, why = verdict_band(est, -math.inf, 0.01, "fewer than 1% of the dry contacts pull",
                                "dry contacts pull while they unload: LIGGGHTS' hooke dashpot (no limitForce) "
                                "gives tension on separation; none of it is cohesion")
    return judged(est, (0.01,), (verdict, why))


def _incident_share_claim(runs: pd.DataFrame):
    """The incident grain's share of E_end over the impacts whose P is defined (a bed at rest at t_end
    holds a leftover, not the impact's energy: analysis/splash.py, energy_ratio)."""
    if why := _missing(runs, "ke_end_incident_j", "ke_end_j", "energy_ratio"):
        return None, NOT_TESTABLE, why
    total = pd.to_numeric(runs.ke_end_j, errors="coerce")
    moving = (total > 0) & pd.to_numeric(runs.energy_ratio, errors="coerce").notna()
    share = pd.to_numeric(runs.ke_end_incident_j, errors="coerce")[moving] / total[moving]
    est = mean_estimate(share, points_of(runs[moving]))
    verdict, why = verdict_band(est, 0.5, math.inf, "the incident grain holds more than half of E_end",
                                "below one half: the ejecta in flight hold more")
    return judged(est, (0.5,), (verdict, why))


def _not_testable(why: str):
    return lambda runs: (None, NOT_TESTABLE, why)


def _wettest(runs: pd.DataFrame) -> pd.DataFrame | None:
    w, _ = _levels(runs)
    return runs[np.isclose(runs.moisture, max(w))] if [x for x in w if x > 0] else None


def _wet_n_ej(runs: pd.DataFrame) -> tuple[tuple[pd.DataFrame, np.ndarray, np.ndarray] | None, str]:
    """((the wettest w's runs, their V_in, their N_ej), "") or (None, why there are none)."""
    sub = _wettest(runs)
    if sub is None:
        return None, "no wet runs"
    if why := _missing(sub, "n_ej"):
        return None, why
    return (sub, sub.incident_velocity.to_numpy(float), pd.to_numeric(sub.n_ej, errors="coerce").to_numpy(float)), ""


def _wet_nonlinear(runs: pd.DataFrame):
    found, why = _wet_n_ej(runs)
    if found is None:
        return None, NOT_TESTABLE, why
    sub, x, y = found
    est = polyfit_estimate(x, y, 2, 2, points_of(sub))
    if not est.estimable:
        return est, NOT_TESTABLE, too_few(est)
    if est.low > 0 or est.high < 0:
        return judged(est, (0.0,), (REPRODUCED, "the quadratic term of N_ej(V_in) differs from zero"))
    return judged(est, (0.0,), (NOT_SHOWN, "undecided at this n: the quadratic term's interval contains zero "
                                           "(n_ej_wet_nonlinear_margin reads it by a margin)"))


def _dry_linear(runs: pd.DataFrame):
    """The rise by its slope, 'linear' by the significance of a quadratic term (kept as it was read;
    n_ej_dry_linear_margin reads linearity by a margin)."""
    if why := _missing(runs, "n_ej"):
        return None, NOT_TESTABLE, why
    dry = _dry(runs)
    x, y = dry.incident_velocity.to_numpy(float), pd.to_numeric(dry.n_ej, errors="coerce").to_numpy(float)
    slope = polyfit_estimate(x, y, 1, 1, points_of(dry))
    curve = polyfit_estimate(x, y, 2, 2, points_of(dry))
    est, verdict, why = judge_sign(slope, +1)
    if verdict == REPRODUCED and curve.estimable and (curve.low > 0 or curve.high < 0):
        return est, CONTRADICTED, f"N_ej rises but not linearly (quadratic term {curve.value:.3g}, interval excludes 0)"
    if verdict == REPRODUCED:
        why = "N_ej rises with V_in and the quadratic term's interval contains zero"
    return est, verdict, why


def _linearity_claim(wet: bool, linear: bool):
    """N_ej(V_in) read by LINEAR_MARGIN on the curvature's share of the rise, dry or at the wettest w;
    `linear`: the paper says linear (else nonlinear)."""
    def check(runs):
        sub = _wettest(runs) if wet else _dry(runs)
        if sub is None:
            return None, NOT_TESTABLE, "no wet runs"
        if why := _missing(sub, "n_ej"):
            return None, NOT_TESTABLE, why
        est = curvature_share(sub.incident_velocity.to_numpy(float),
                              pd.to_numeric(sub.n_ej, errors="coerce").to_numpy(float), points_of(sub))
        verdict, why = verdict_band(est, -LINEAR_MARGIN, LINEAR_MARGIN, "linear", "curved")
        if not linear and verdict in (REPRODUCED, CONTRADICTED):
            verdict = CONTRADICTED if verdict == REPRODUCED else REPRODUCED
        return judged(est, (-LINEAR_MARGIN, LINEAR_MARGIN), (verdict, why))
    return check


def _deciding_level(fit, margin: float) -> int:
    """The V_in level whose departure decides: the one shown furthest beyond the margin where one is,
    else the one whose interval reaches furthest from zero (all within the margin iff it is)."""
    reach = np.abs(fit.share) + t_quantile(1 - (1 - confidence.upper_probability()) / fit.levels.size, fit.df) * fit.se
    inner = np.abs(fit.share) - (reach - np.abs(fit.share))
    return int(np.argmax(inner)) if (inner > margin).any() else int(np.argmax(reach))


def _wet_lack_of_fit(runs: pd.DataFrame):
    """Wet N_ej(V_in) against its straight line: the largest departure of a V_in mean from the line, as
    a share of the rise (analysis/lack_of_fit.py), its interval Bonferroni-widened over the levels (any
    one of K shown beyond the margin is K tests). Beyond +-LINEAR_MARGIN at some V_in: nonlinear, as the
    paper says; every level within it: linear; else undecided. A threshold or kink counts, not only a
    bend; the Hotelling p-value of all departures at once is in the note."""
    found, why = _wet_n_ej(runs)
    if found is None:
        return None, NOT_TESTABLE, why
    sub, x, y = found
    fit = lack_of_fit(x, y, points_of(sub))
    if fit is None:
        return None, NOT_TESTABLE, "fewer than three V_in levels or three impact points with a value at each"
    k = _deciding_level(fit, LINEAR_MARGIN)
    half = t_quantile(1 - (1 - confidence.upper_probability()) / fit.levels.size, fit.df) * fit.se[k]
    on_points = fit.points if points_of(sub) is not None else None
    est = Estimate(float(fit.share[k]), float(fit.share[k] - half), float(fit.share[k] + half), fit.n, on_points,
                   float(fit.se[k]), fit.df)
    verdict, why = verdict_band(est, -LINEAR_MARGIN, LINEAR_MARGIN, "linear", "off the line")
    if verdict in (REPRODUCED, CONTRADICTED):
        verdict = CONTRADICTED if verdict == REPRODUCED else REPRODUCED
    if verdict != NOT_TESTABLE:
        why += (f" (departure at V_in = {fit.levels[k]:g} m/s, the interval Bonferroni over {fit.levels.size} levels; lack-of-fit "
                f"Hotelling p = {fit.p_value:.3g})")
    return judged(est, (-LINEAR_MARGIN, LINEAR_MARGIN), (verdict, why))


CLAIMS: list[Claim] = [
    Claim("e_r_dry_range", "3.3", "the incident grain's restitution coefficient is 0.5-0.6 on a dry bed",
          "e_r", "mean of dry impacts, all V_in", "0.5-0.6", _range_claim("e_r", 0.5, 0.6)),
    Claim("e_r_rises_with_v", "3.3", "e_r grows with the incident velocity",
          "e_r", "slope of e_r against V_in, dry impacts (1/(m/s))", "> 0", _trend_claim("e_r", +1)),
    Claim("e_r_falls_with_w", "3.3, 4", "e_r decreases slightly with moisture at low moisture",
          "e_r", "paired difference, lowest wet w minus dry", "< 0 (slight)", _paired_claim("e_r", -1, wet="lowest_wet")),
    *[Claim(f"v_ej_dry_03_{name}", "3.3", "dry ejection speed V_ej reaches about 0.3 m/s at almost every V_in",
            col, f"mean of dry impacts, V_ej read at {label} (m/s)", "about 0.3 (0.25-0.35)",
            _range_claim(col, 0.25, 0.35)) for col, label in V_EJ_READINGS.items() for name in [label.replace(" ", "_")]],
    *[Claim(f"v_ej_dry_03_{label.replace(' ', '_')}_v3", "3.3",
            "dry ejection speed V_ej reaches about 0.3 m/s at almost every V_in",
            col, f"mean of dry impacts at V_in >= {HIGH_SPEEDS_FROM:g} m/s, V_ej read at {label} (m/s)",
            "about 0.3 (0.25-0.35)", _range_claim(col, 0.25, 0.35, min_speed=HIGH_SPEEDS_FROM))
      for col, label in V_EJ_READINGS.items()],
    *[Claim(f"v_ej_flat_{label.replace(' ', '_')}", "3.3, 4", "V_ej is flat in V_in (independent of it)",
            col, f"fitted change over the V_in range, dry, V_ej at {label} (m/s)",
            f"within +-{100 * FLAT_TOLERANCE:g}% of its mean", _flat_claim(col)) for col, label in V_EJ_READINGS.items()],
    *[Claim(f"v_ej_wet_range_{label.replace(' ', '_')}", "3.3", "with moisture V_ej drops to 0.1-0.15 m/s",
            col, f"mean at the wettest w, V_ej at {label} (m/s)", "0.1-0.15", _range_claim(col, 0.1, 0.15, wettest=True))
      for col, label in V_EJ_READINGS.items()],
    *[Claim(f"v_ej_wet_drop_{label.replace(' ', '_')}", "3.3", "the surface moisture decreases V_ej significantly",
            col, f"paired difference, wettest w minus dry, V_ej at {label} (m/s)", "< 0", _paired_claim(col, -1))
      for col, label in V_EJ_READINGS.items()],
    Claim("n_ej_dry_linear", "3.3", "N_ej increases linearly with V_in on a dry bed",
          "n_ej", "slope of N_ej against V_in, dry (1/(m/s)); quadratic term tested", "> 0, linear", _dry_linear),
    Claim("n_ej_dry_linear_margin", "3.3", "N_ej increases linearly with V_in on a dry bed",
          "n_ej", "curvature's share of the rise of N_ej over the V_in range, dry (quadratic fit: midpoint "
          "departure from the chord over the rise)", f"within +-{LINEAR_MARGIN:g}", _linearity_claim(False, True)),
    Claim("n_ej_falls_with_w", "3.3, abstract", "N_ej decreases significantly when the surface is wet",
          "n_ej", "paired difference, wettest w minus dry", "< 0", _paired_claim("n_ej", -1)),
    Claim("n_ej_wet_nonlinear", "3.3, 4", "wet, N_ej against V_in shows nonlinear characteristics",
          "n_ej", "quadratic coefficient of N_ej(V_in) at the wettest w", "not zero", _wet_nonlinear),
    Claim("n_ej_wet_nonlinear_margin", "3.3, 4", "wet, N_ej against V_in shows nonlinear characteristics",
          "n_ej", "curvature's share of the rise of N_ej over the V_in range at the wettest w", f"beyond +-{LINEAR_MARGIN:g}",
          _linearity_claim(True, False)),
    Claim("n_ej_wet_nonlinear_lack_of_fit", "3.3, 4", "wet, N_ej against V_in shows nonlinear characteristics",
          "n_ej", "largest departure of a V_in mean of N_ej from the straight line through the means, over the "
          "line's rise, at the wettest w (lack of fit; a threshold or kink counts)", f"beyond +-{LINEAR_MARGIN:g}",
          _wet_lack_of_fit),
    Claim("p_low_v_rises_with_w", "3.2", "at low V_in moisture intensifies the energy dissipation (P rises)",
          "energy_ratio", "paired difference of P, wettest w minus dry, two lowest V_in", "> 0",
          _paired_claim("energy_ratio", +1, speeds="low")),
    Claim("p_high_v_falls_with_w", "3.2", "at high V_in the trend reverses: moisture resists the dissipation (P falls)",
          "energy_ratio", "paired difference of P, wettest w minus dry, two highest V_in", "< 0",
          _paired_claim("energy_ratio", -1, speeds="high")),
    *[Claim(f"{cid}_{test}", "3.2", statement, obs,
            f"paired {how}, ln({label} wet / {label} dry), wettest w against dry, two {speeds}est V_in", paper,
            _paired_claim(obs, expected, speeds=speeds, scale="log", test=test))
      for cid, statement, obs, label, speeds, expected, paper in ENERGY_READINGS
      for test, how in (("log", "log ratio, mean over points"), ("sign", "sign test, median over points"))],
    Claim("incident_carries_most_energy", "3.2", "the incident grain carries most of the kinetic energy of the system",
          "ke_end_incident_j / ke_end_j", "mean share of E_end held by the incident grain at t_end, impacts with P defined",
          "> 0.5", _incident_share_claim),
    Claim("crater_area_falls_with_w", "3.1, 4", "higher moisture significantly decreases the crater's area",
          "crater_area_m2", "paired difference, wettest w minus dry (m2 in the plane)", "< 0",
          _paired_claim("crater_area_m2", -1)),
    Claim("crater_depth_rises_with_w", "3.1, 4", "higher moisture slightly increases the crater's depth",
          "crater_depth_m", "paired difference, wettest w minus dry (m)", "> 0 (slight)", _paired_claim("crater_depth_m", +1)),
    Claim("crater_depth_given_rises_with_w", "3.1, 4", "higher moisture slightly increases the crater's depth",
          "crater_depth_given_m", "paired difference of the depth, wettest w minus dry, pairs where both have a crater (m)",
          "> 0 (slight)", _paired_claim("crater_depth_given_m", +1)),
    Claim("largest_fall_rises_with_w", "3.1, 4", "higher moisture slightly increases the crater's depth",
          "largest_fall_m", "paired difference of the surface's largest fall in the crater span, no threshold, "
          "wettest w minus dry (m)", "> 0 (slight)", _paired_claim("largest_fall_m", +1)),
    Claim("dry_compression_only", "3.2", "in a dry bed there are only compression forces",
          "n_tension / (n_tension + n_compression)", "mean over dry impacts, last contact snapshot", "0", _dry_tension_claim),
    Claim("tension_chains_lengthen_with_w", "3.2", "the mean length of tension chains grows significantly with moisture",
          "tension_chain_mean_grains", "paired difference, wettest minus lowest wet w (grains)", "> 0",
          _paired_claim("tension_chain_mean_grains", +1, wet="wettest", dry="lowest_wet")),
    Claim("pulled_back_by_bridges", "3.2, 4", "wet, grains that left the surface are pulled back by the bridges",
          "n_pulled_back", "paired difference, wettest w minus dry (grains)", "> 0", _paired_claim("n_pulled_back", +1)),
    *[Claim(f"spread_falls_with_v_{obs}", "3.3", f"the standard deviation of {label} decreases with V_in",
            obs, "slope of the per-case standard deviation against V_in, bootstrap interval", "< 0", _spread_claim(obs))
      for obs, label in (("e_r", "e_r"), ("v_ej_launch", "V_ej (launch)"), ("n_ej", "N_ej"))],
    *[Claim(f"spread_cv_falls_with_v_{obs}", "3.3", f"the spread of {label} decreases with V_in",
            obs, "slope of the per-case coefficient of variation (SD / mean) against V_in, bootstrap interval",
            "< 0", _spread_claim(obs, "cv"))
      for obs, label in (("e_r", "e_r"), ("v_ej_launch", "V_ej (launch)"), ("n_ej", "N_ej"))],
    Claim("returned_fraction_rises_with_w", "3.2, 4", "wet, grains that left the surface are pulled back by the bridges",
          "returned_fraction", "paired difference of the fraction of the grains that left (above h_lift) that were back "
          "below h_lift by t_end, wettest w minus dry (h_lift lies beyond the bridges' reach)", "> 0",
          _paired_claim("returned_fraction", +1)),
    Claim("rose_pulled_back_fraction_rises_with_w", "3.2, 4",
          "wet, grains that left the surface are pulled back by the bridges", "rose_pulled_back_fraction",
          "paired difference of the fraction of the grains that rose within a bridge's reach "
          "(analysis.rise_diameters above their own height) that came back sooner than their free flight, "
          "wettest w minus dry", "> 0", _paired_claim("rose_pulled_back_fraction", +1)),
    Claim("crater_edge_closed_structure", "3.1, 4", "wet, dense contact forces form a closed structure around the crater edge",
          "contact forces near the crater", "visual (Figure 5)", "qualitative",
          _not_testable("a visual statement about Figure 5; the report draws the same figure per moisture level")),
]


def claims_table(runs: pd.DataFrame, claims: list[Claim] | None = None) -> pd.DataFrame:
    """One row per claim: id, section, statement, observable, test, paper, measured, ci95_low,
    ci95_high, n (values), n_points (the impact points they sit on, over which the interval is taken;
    NaN: the values were independent), verdict, why; then what would decide it: se (the standard error
    behind the interval, units of `measured`), df (its t's degrees of freedom), min_detectable_effect
    (units of `measured`: the effect found in 80% of campaigns of this n by a two-sided 5% test) and
    points_needed (impact points, or impacts where n_points is NaN, for that power at the observed
    distance from the verdict's nearest boundary); each NaN where undefined (module docstring)."""
    rows = []
    for claim in claims or CLAIMS:
        est, verdict, why = claim.check(runs) if len(runs) else (None, NOT_TESTABLE, "no finished impacts")
        rows.append({"id": claim.id, "section": claim.section, "statement": claim.statement,
                     "observable": claim.observable, "test": claim.test, "paper": claim.paper,
                     "measured": est.value if est else math.nan, "ci95_low": est.low if est else math.nan,
                     "ci95_high": est.high if est else math.nan, "n": est.n if est else 0,
                     "n_points": est.points if est and est.points is not None else math.nan,
                     "verdict": verdict, "why": why, "se": est.se if est else math.nan,
                     "df": est.df if est else math.nan, "min_detectable_effect": min_detectable_effect(est),
                     "points_needed": points_needed(est)})
    return pd.DataFrame(rows)


def _decides(r: pd.Series) -> str:
    """For an undecided row: the effect this n detects and the points that would decide it."""
    if r.verdict != NOT_SHOWN or not math.isfinite(r.get("min_detectable_effect", math.nan)):
        return ""
    need = r.get("points_needed", math.nan)
    more = f"; about {int(need)} points would decide it" if math.isfinite(need) else ""
    return f" Detectable at this n: {r.min_detectable_effect:.3g}{more}."


def claims_text(table: pd.DataFrame) -> str:
    """The claims as printed lines: verdict, statement, measured value with its interval; an undecided
    one with what would decide it."""
    lines = []
    for _, r in table.iterrows():
        on = f" on {int(r.n_points)} points" if "n_points" in r and math.isfinite(r.n_points) else ""
        value = "" if not math.isfinite(r.measured) else (
            f"{r.measured:.3g} [{r.ci95_low:.3g}, {r.ci95_high:.3g}], n = {r.n}{on}" if math.isfinite(r.ci95_low)
            else f"{r.measured:.3g} (no interval, n = {r.n}{on})")
        lines.append(f"  {r.verdict:>17}  {r.statement} -- {r.test}: {value or 'n/a'}; paper: {r.paper}. {r.why}"
                     + _decides(r))
    return "\n".join(lines)
