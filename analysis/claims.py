"""The statements of Dun et al. 2022 (sections 3.1-3.3 and the conclusions) as checks on a runs table.

Each statement becomes one row: the observable, how it is tested, the measured value with its 95%
interval and n, what the paper says, and a verdict:

- reproduced: the interval agrees with the paper (lies on the paper's side of zero for a direction;
  overlaps the paper's range for a value; lies within the flatness band for "independent of V_in");
- not reproduced: the interval disagrees, or shows no detectable effect where the paper reports one;
- not testable here: the campaign lacks what the test needs (too few impacts, a moisture level or a
  speed not run, an observable the scene does not record), or the statement is only visual.

Wet-dry comparisons are paired: a wet impact and a dry one pair when they share V_in and the repeat,
i.e. the bed seed (wet beds are relaxed from the dry bed of the same seed) and the impact point.
Trends in V_in are least-squares fits over impacts. The spread of an observable is its standard
deviation per (V_in, w) case; its trend in V_in has a bootstrap interval.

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
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .stats import t_quantile_95

REPRODUCED, NOT_REPRODUCED, NOT_TESTABLE = "reproduced", "not reproduced", "not testable here"
V_EJ_READINGS = {"v_ej_launch": "launch", "v_ej_all_left": "all left", "v_ej_t_end": "t_end"}
FLAT_TOLERANCE = 0.2
"""'Independent of V_in': the fitted change over the campaign's V_in range stays within this fraction
of the mean."""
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

    @property
    def estimable(self) -> bool:
        return self.n >= MIN_N and math.isfinite(self.low) and math.isfinite(self.high)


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
        half = t_quantile_95(n) * v.std(ddof=1) / math.sqrt(n)
        return Estimate(float(v.mean()), float(v.mean() - half), float(v.mean() + half), n)
    means = pd.Series(v[keep]).groupby(np.asarray(points)[keep]).mean().to_numpy()
    n, g = int(keep.sum()), means.size
    centre = float(means.mean()) if g else math.nan
    if n < MIN_N or g < 2:
        return Estimate(centre, math.nan, math.nan, n, g)
    half = t_quantile_95(g) * means.std(ddof=1) / math.sqrt(g)
    return Estimate(centre, centre - half, centre + half, n, g)


def polyfit_estimate(x: np.ndarray, y: np.ndarray, degree: int, coefficient: int,
                     points: np.ndarray | None = None) -> Estimate:
    """Least-squares polynomial fit of y on x; the estimate of one coefficient (index = power), its
    interval cluster-robust over the impact points when they are given."""
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    n = x.size
    if n < degree + 2 or np.unique(x).size <= degree:
        return Estimate(math.nan, math.nan, math.nan, n)
    design = np.vander(x, degree + 1, increasing=True)
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    resid = y - design @ coef
    dof = n - degree - 1
    bread = np.linalg.inv(design.T @ design)
    c = float(coef[coefficient])
    if points is None:
        cov = (resid @ resid / dof) * bread
        half = t_quantile_95(dof + 1) * math.sqrt(cov[coefficient, coefficient])  # t with dof degrees of freedom
        return Estimate(c, c - half, c + half, n)
    labels = np.asarray(points)[keep]
    groups = pd.unique(labels)
    g = groups.size
    if g < degree + 2:  # fewer points than a fit on points needs: no interval
        return Estimate(c, math.nan, math.nan, n, g)
    scores = np.array([design[labels == k].T @ resid[labels == k] for k in groups])
    cov = (g / (g - 1)) * ((n - 1) / dof) * bread @ (scores.T @ scores) @ bread  # CR1
    var = max(float(cov[coefficient, coefficient]), 0.0)  # >= 0 but for rounding
    half = t_quantile_95(g) * math.sqrt(var)  # t with g - 1 degrees of freedom
    return Estimate(c, c - half, c + half, n, g)


def paired_differences(runs: pd.DataFrame, observable: str, wet: float, dry: float = 0.0,
                       speeds: list[float] | None = None) -> pd.Series:
    """observable(w = wet) - observable(w = dry) for every (V_in, repeat) run at both levels."""
    sub = runs if speeds is None else runs[runs.incident_velocity.isin(speeds)]
    key = ["incident_velocity", "repeat"]
    a = sub[np.isclose(sub.moisture, wet)].drop_duplicates(key).set_index(key)[observable]
    b = sub[np.isclose(sub.moisture, dry)].drop_duplicates(key).set_index(key)[observable]
    both = a.index.intersection(b.index)
    return pd.to_numeric(a.loc[both], errors="coerce") - pd.to_numeric(b.loc[both], errors="coerce")


def spread_trend(runs: pd.DataFrame, observable: str, seed: int = 20220052) -> Estimate:
    """Slope of the per-(V_in, w) standard deviation against V_in, with a bootstrap 95% interval that
    resamples impact points (each drawn point brings its impacts in every case), or impacts within
    each case when the table has no points."""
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

    def slope(stds: np.ndarray) -> np.ndarray:  # least-squares slope of each row of stds on x
        return stds @ xc / (xc @ xc)

    m = grid.to_numpy(float)  # cases x points, NaN where a point has no value in a case
    centre = float(slope(np.nanstd(m, axis=1, ddof=1)))
    draws = np.random.default_rng(seed).integers(0, m.shape[1], (BOOTSTRAP, m.shape[1]))
    with warnings.catch_warnings():  # a draw with fewer than 2 values in a case has no spread: NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        slopes = slope(np.nanstd(m[:, draws], axis=2, ddof=1).T)  # BOOTSTRAP x cases -> BOOTSTRAP
    low, high = np.nanpercentile(slopes, [2.5, 97.5])
    return Estimate(centre, float(low), float(high), n, m.shape[1] if point_ids is not None else None)


def too_few(est: Estimate) -> str:
    on = "" if est.points is None else f" on {est.points} impact point{'s' if est.points != 1 else ''}"
    return f"too few values for an interval (n = {est.n}{on})"


def verdict_sign(est: Estimate, expected: int) -> tuple[str, str]:
    """A direction: +1 the paper says it rises, -1 it falls."""
    if not est.estimable:
        return NOT_TESTABLE, too_few(est)
    if est.low > 0 or est.high < 0:
        if (est.low > 0) == (expected > 0):
            return REPRODUCED, "the 95% interval lies on the paper's side of zero"
        return NOT_REPRODUCED, "the 95% interval lies on the other side of zero"
    return NOT_REPRODUCED, "no detectable effect: the 95% interval contains zero"


def verdict_range(est: Estimate, low: float, high: float) -> tuple[str, str]:
    if not est.estimable:
        return NOT_TESTABLE, too_few(est)
    if est.high < low or est.low > high:
        return NOT_REPRODUCED, f"the 95% interval lies outside {low:g}-{high:g}"
    return REPRODUCED, f"the 95% interval overlaps {low:g}-{high:g}"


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


def _range_claim(observable: str, low: float, high: float, dry: bool = True, wettest: bool = False):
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
        est = mean_estimate(sub[observable], points_of(sub))
        return (est, *verdict_range(est, low, high))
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
        return (est, *verdict_sign(est, expected))
    return check


def _flat_claim(observable: str):
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        dry = _dry(runs)
        _, v = _levels(dry)
        if len(v) < 2:
            return None, NOT_TESTABLE, "fewer than two V_in"
        slope = polyfit_estimate(dry.incident_velocity.to_numpy(float),
                                 pd.to_numeric(dry[observable], errors="coerce").to_numpy(float), 1, 1, points_of(dry))
        span = v[-1] - v[0]
        mean = float(np.nanmean(pd.to_numeric(dry[observable], errors="coerce")))
        change = Estimate(slope.value * span, slope.low * span, slope.high * span, slope.n, slope.points)
        if not change.estimable:
            return change, NOT_TESTABLE, too_few(change)
        band = FLAT_TOLERANCE * abs(mean)
        if -band <= change.low and change.high <= band:
            return change, REPRODUCED, (f"the change over {v[0]:g}-{v[-1]:g} m/s stays within "
                                        f"+-{100 * FLAT_TOLERANCE:g}% of the mean {mean:.3g}")
        return change, NOT_REPRODUCED, (f"the change over {v[0]:g}-{v[-1]:g} m/s may leave "
                                        f"+-{100 * FLAT_TOLERANCE:g}% of the mean {mean:.3g}")
    return check


def _paired_claim(observable: str, expected: int, wet: str = "wettest", dry: str = "dry",
                  speeds: str | None = None):
    """wet/dry: 'wettest', 'lowest_wet' or 'dry'; speeds: None, 'low' (two lowest V_in), 'high' (two highest)."""
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        w, v = _levels(runs)
        wet_levels = [x for x in w if x > 0]
        pick = {"wettest": wet_levels[-1:] , "lowest_wet": wet_levels[:1], "dry": [0.0] if 0.0 in w else []}
        a, b = pick[wet], pick[dry]
        if not a or not b or a == b:
            return None, NOT_TESTABLE, "the moisture levels this needs were not run"
        chosen = None if speeds is None else (v[:2] if speeds == "low" else v[-2:])
        diff = paired_differences(runs, observable, a[0], b[0], chosen)
        est = mean_estimate(diff, points_of(diff))
        return (est, *verdict_sign(est, expected))
    return check


def _spread_claim(observable: str):
    def check(runs):
        if why := _missing(runs, observable):
            return None, NOT_TESTABLE, why
        est = spread_trend(runs, observable)
        return (est, *verdict_sign(est, -1))
    return check


def _dry_tension_claim(runs: pd.DataFrame):
    if why := _missing(runs, "n_tension", "n_compression"):
        return None, NOT_TESTABLE, why
    dry = _dry(runs)
    frac = pd.to_numeric(dry.n_tension, errors="coerce") / (
        pd.to_numeric(dry.n_tension, errors="coerce") + pd.to_numeric(dry.n_compression, errors="coerce"))
    est = mean_estimate(frac, points_of(dry))
    if not est.estimable:
        return est, NOT_TESTABLE, too_few(est)
    if est.high < 0.01:
        return est, REPRODUCED, "fewer than 1% of the dry contacts pull"
    return est, NOT_REPRODUCED, ("dry contacts pull while they unload: LIGGGHTS' hooke dashpot (no limitForce) "
                                 "gives tension on separation; none of it is cohesion")


def _incident_share_claim(runs: pd.DataFrame):
    """The incident grain's share of E_end over the impacts whose P is defined (a bed at rest at t_end
    holds a leftover, not the impact's energy: analysis/splash.py, energy_ratio)."""
    if why := _missing(runs, "ke_end_incident_j", "ke_end_j", "energy_ratio"):
        return None, NOT_TESTABLE, why
    total = pd.to_numeric(runs.ke_end_j, errors="coerce")
    moving = (total > 0) & pd.to_numeric(runs.energy_ratio, errors="coerce").notna()
    share = pd.to_numeric(runs.ke_end_incident_j, errors="coerce")[moving] / total[moving]
    est = mean_estimate(share, points_of(runs[moving]))
    if not est.estimable:
        return est, NOT_TESTABLE, too_few(est)
    if est.low > 0.5:
        return est, REPRODUCED, "the 95% interval of the incident grain's share of E_end lies above one half"
    if est.high < 0.5:
        return est, NOT_REPRODUCED, "the 95% interval lies below one half: the ejecta in flight hold more"
    return est, NOT_REPRODUCED, "not shown: the 95% interval contains one half"


def _not_testable(why: str):
    return lambda runs: (None, NOT_TESTABLE, why)


def _wet_nonlinear(runs: pd.DataFrame):
    w, _ = _levels(runs)
    if not [x for x in w if x > 0]:
        return None, NOT_TESTABLE, "no wet runs"
    sub = runs[np.isclose(runs.moisture, max(w))]
    if why := _missing(sub, "n_ej"):
        return None, NOT_TESTABLE, why
    est = polyfit_estimate(sub.incident_velocity.to_numpy(float), pd.to_numeric(sub.n_ej, errors="coerce").to_numpy(float),
                           2, 2, points_of(sub))
    if not est.estimable:
        return est, NOT_TESTABLE, too_few(est)
    if est.low > 0 or est.high < 0:
        return est, REPRODUCED, "the quadratic term of N_ej(V_in) differs from zero"
    return est, NOT_REPRODUCED, "no detectable curvature: the quadratic term's interval contains zero"


def _dry_linear(runs: pd.DataFrame):
    if why := _missing(runs, "n_ej"):
        return None, NOT_TESTABLE, why
    dry = _dry(runs)
    x, y = dry.incident_velocity.to_numpy(float), pd.to_numeric(dry.n_ej, errors="coerce").to_numpy(float)
    slope = polyfit_estimate(x, y, 1, 1, points_of(dry))
    curve = polyfit_estimate(x, y, 2, 2, points_of(dry))
    verdict, why = verdict_sign(slope, +1)
    if verdict == REPRODUCED and curve.estimable and (curve.low > 0 or curve.high < 0):
        return slope, NOT_REPRODUCED, f"N_ej rises but not linearly (quadratic term {curve.value:.3g}, interval excludes 0)"
    if verdict == REPRODUCED:
        why = "N_ej rises with V_in and the quadratic term's interval contains zero"
    return slope, verdict, why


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
    Claim("n_ej_falls_with_w", "3.3, abstract", "N_ej decreases significantly when the surface is wet",
          "n_ej", "paired difference, wettest w minus dry", "< 0", _paired_claim("n_ej", -1)),
    Claim("n_ej_wet_nonlinear", "3.3, 4", "wet, N_ej against V_in shows nonlinear characteristics",
          "n_ej", "quadratic coefficient of N_ej(V_in) at the wettest w", "not zero", _wet_nonlinear),
    Claim("p_low_v_rises_with_w", "3.2", "at low V_in moisture intensifies the energy dissipation (P rises)",
          "energy_ratio", "paired difference of P, wettest w minus dry, two lowest V_in", "> 0",
          _paired_claim("energy_ratio", +1, speeds="low")),
    Claim("p_high_v_falls_with_w", "3.2", "at high V_in the trend reverses: moisture resists the dissipation (P falls)",
          "energy_ratio", "paired difference of P, wettest w minus dry, two highest V_in", "< 0",
          _paired_claim("energy_ratio", -1, speeds="high")),
    Claim("incident_carries_most_energy", "3.2", "the incident grain carries most of the kinetic energy of the system",
          "ke_end_incident_j / ke_end_j", "mean share of E_end held by the incident grain at t_end, impacts with P defined",
          "> 0.5", _incident_share_claim),
    Claim("crater_area_falls_with_w", "3.1, 4", "higher moisture significantly decreases the crater's area",
          "crater_area_m2", "paired difference, wettest w minus dry (m2 in the plane)", "< 0",
          _paired_claim("crater_area_m2", -1)),
    Claim("crater_depth_rises_with_w", "3.1, 4", "higher moisture slightly increases the crater's depth",
          "crater_depth_m", "paired difference, wettest w minus dry (m)", "> 0 (slight)", _paired_claim("crater_depth_m", +1)),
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
    Claim("crater_edge_closed_structure", "3.1, 4", "wet, dense contact forces form a closed structure around the crater edge",
          "contact forces near the crater", "visual (Figure 5)", "qualitative",
          _not_testable("a visual statement about Figure 5; the report draws the same figure per moisture level")),
]


def claims_table(runs: pd.DataFrame, claims: list[Claim] | None = None) -> pd.DataFrame:
    """One row per claim: id, section, statement, observable, test, paper, measured, ci95_low,
    ci95_high, n (values), n_points (the impact points they sit on, over which the interval is taken;
    NaN: the values were independent), verdict, why."""
    rows = []
    for claim in claims or CLAIMS:
        est, verdict, why = claim.check(runs) if len(runs) else (None, NOT_TESTABLE, "no finished impacts")
        rows.append({"id": claim.id, "section": claim.section, "statement": claim.statement,
                     "observable": claim.observable, "test": claim.test, "paper": claim.paper,
                     "measured": est.value if est else math.nan, "ci95_low": est.low if est else math.nan,
                     "ci95_high": est.high if est else math.nan, "n": est.n if est else 0,
                     "n_points": est.points if est and est.points is not None else math.nan,
                     "verdict": verdict, "why": why})
    return pd.DataFrame(rows)


def claims_text(table: pd.DataFrame) -> str:
    """The claims as printed lines: verdict, statement, measured value with its interval."""
    lines = []
    for _, r in table.iterrows():
        on = f" on {int(r.n_points)} points" if "n_points" in r and math.isfinite(r.n_points) else ""
        value = "" if not math.isfinite(r.measured) else (
            f"{r.measured:.3g} [{r.ci95_low:.3g}, {r.ci95_high:.3g}], n = {r.n}{on}" if math.isfinite(r.ci95_low)
            else f"{r.measured:.3g} (no interval, n = {r.n}{on})")
        lines.append(f"  {r.verdict:>17}  {r.statement} -- {r.test}: {value or 'n/a'}; paper: {r.paper}. {r.why}")
    return "\n".join(lines)
