"""Screening statistics: the elementary effects of each screened parameter on each quantity, with
bootstrap intervals over impact points, and the parameter sets ranked against the paper's targets.

A *quantity* is one number per parameter set read from its impacts: an observable's mean at one
moisture (over V_in and points), its least-squares slope against V_in, or its wet change (the wet mean
over the dry mean, minus 1). Every parameter set runs the same impact points (campaign/screen.py), so a
bootstrap resample draws impact points (repeats) once for all sets: the effects stay paired.

Morris (continuous parameters): an elementary effect is the change of a quantity over one step of a
trajectory divided by the step in the parameter's unit range; mu is their mean, mu* the mean of their
absolute values (the parameter's importance), sigma their standard deviation (non-linearity or
interaction). Fractional factorial (discrete parameters): mu is the main effect (mean at the second
level minus mean at the first), mu* its absolute value; sigma is left empty (one effect per parameter).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

MEAN, SLOPE, WET_CHANGE = "mean", "slope", "wet_change"


@dataclass(frozen=True)
class Quantity:
    name: str
    observable: str
    statistic: str
    moisture: float


def quantities(observables: list[str], moistures: list[float], targets: list[Quantity]) -> list[Quantity]:
    """Each observable's mean at each moisture, then the targets' own quantities (a target that is one of
    those means takes its place, under the target's name)."""
    said = {(t.observable, t.statistic, t.moisture) for t in targets}
    own = [Quantity(f"{o}_w{w:g}", o, MEAN, w) for o in observables for w in moistures if (o, MEAN, w) not in said]
    return own + list(targets)


@dataclass
class Cube:
    """values[observable][row, repeat, velocity, moisture]: one impact's number (NaN where missing)."""
    values: dict[str, np.ndarray]
    velocities: np.ndarray
    moistures: np.ndarray
    repeats: int


def cube(frame: pd.DataFrame, observables: list[str], n_rows: int) -> Cube:
    """From one line per (row, impact) with columns row, repeat, incident_velocity_m_s, moisture and
    the observables."""
    vs = np.sort(frame.incident_velocity_m_s.unique())
    ws = np.sort(frame.moisture.unique())
    reps = int(frame.repeat.max()) + 1
    r, k = frame.row.to_numpy(int), frame.repeat.to_numpy(int)
    vi, wi = np.searchsorted(vs, frame.incident_velocity_m_s), np.searchsorted(ws, frame.moisture)
    values = {}
    for obs in observables:
        arr = np.full((n_rows, reps, len(vs), len(ws)), np.nan)
        arr[r, k, vi, wi] = frame[obs].to_numpy(float)
        values[obs] = arr
    return Cube(values, vs, ws, reps)


def _nanmean(a: np.ndarray, axis: int) -> np.ndarray:
    with warnings.catch_warnings():  # an all-NaN slice (a set whose runs failed) is NaN, said by the table
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(a, axis=axis)


def quantity_values(c: Cube, q: Quantity, repeats: np.ndarray) -> np.ndarray:
    """One value per parameter set from the impact points `repeats` (indices, with repetition)."""
    means = _nanmean(c.values[q.observable][:, repeats], axis=1)  # row, velocity, moisture
    wi = int(np.searchsorted(c.moistures, q.moisture))
    if wi >= len(c.moistures) or c.moistures[wi] != q.moisture:
        return np.full(means.shape[0], np.nan)
    at = means[:, :, wi]
    if q.statistic == MEAN:
        return _nanmean(at, axis=1)
    if q.statistic == SLOPE:
        x = c.velocities - c.velocities.mean()
        return (at - at.mean(axis=1, keepdims=True)) @ x / float(x @ x)
    dry = _nanmean(means[:, :, int(np.searchsorted(c.moistures, 0.0))], axis=1)
    return _nanmean(at, axis=1) / dry - 1.0


def elementary_effects(design: pd.DataFrame, y: np.ndarray, parameter: str) -> np.ndarray:
    """The Morris elementary effects of one parameter: every step of a trajectory that moves it."""
    unit = design[f"u.{parameter}"].to_numpy(float)
    out = []
    for _, group in design[design.part == "morris"].groupby("trajectory", sort=True):
        idx = group.row.to_numpy(int)
        for a, b in zip(idx[:-1], idx[1:]):
            if unit[b] != unit[a]:
                out.append((y[b] - y[a]) / (unit[b] - unit[a]))
    return np.asarray(out)


def main_effect(design: pd.DataFrame, y: np.ndarray, parameter: str) -> float:
    """The factorial's main effect: mean at the second level minus mean at the first."""
    part = design[design.part == "factorial"]
    unit, idx = part[f"u.{parameter}"].to_numpy(float), part.row.to_numpy(int)
    return float(_nanmean(y[idx[unit == 1]], axis=0) - _nanmean(y[idx[unit == 0]], axis=0))


def effect_summary(design: pd.DataFrame, y: np.ndarray, parameter: str, kind: str) -> tuple[float, float, float]:
    """(mu*, mu, sigma) of one parameter on one quantity."""
    if kind == "factorial":
        me = main_effect(design, y, parameter)
        return abs(me), me, np.nan
    ee = elementary_effects(design, y, parameter)
    ee = ee[np.isfinite(ee)]  # a step with a set whose runs failed gives no effect
    if len(ee) == 0:
        return np.nan, np.nan, np.nan
    return float(np.mean(np.abs(ee))), float(np.mean(ee)), float(np.std(ee, ddof=1)) if len(ee) > 1 else np.nan


def screen_table(c: Cube, design: pd.DataFrame, kinds: dict[str, str], qs: list[Quantity],
                 resamples: int, seed: int) -> pd.DataFrame:
    """tables/screen.csv: per parameter and quantity, mu*, mu, sigma and their 95% bootstrap intervals
    over impact points (resampled once for every parameter set: paired)."""
    rng = np.random.default_rng(seed)
    draws = [rng.integers(0, c.repeats, c.repeats) for _ in range(resamples)]
    everything = np.arange(c.repeats)
    rows = []
    for q in qs:
        y = quantity_values(c, q, everything)
        boot_y = [quantity_values(c, q, d) for d in draws]
        for p, kind in kinds.items():
            point = effect_summary(design, y, p, kind)
            boot = np.array([effect_summary(design, b, p, kind) for b in boot_y])
            row = {"parameter": p, "design": kind, "quantity": q.name, "observable": q.observable,
                   "statistic": q.statistic, "moisture": q.moisture, "impact_points": c.repeats,
                   "resamples": resamples}
            for j, name in enumerate(("mu_star", "mu", "sigma")):
                row[name] = point[j]
                finite = boot[:, j][np.isfinite(boot[:, j])]
                row[f"{name}_low"], row[f"{name}_high"] = (np.percentile(finite, [2.5, 97.5]) if len(finite)
                                                           else (np.nan, np.nan))
            rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class Target:
    quantity: Quantity
    low: float | None
    high: float | None
    precision: float


def miss(value: float, target: Target) -> float:
    """How far outside the target's interval, in the paper's stated precisions (0 inside)."""
    if not np.isfinite(value):
        return np.nan
    below = target.low - value if target.low is not None else 0.0
    above = value - target.high if target.high is not None else 0.0
    return max(below, above, 0.0) / target.precision


def ranking(c: Cube, design: pd.DataFrame, targets: list[Target]) -> pd.DataFrame:
    """tables/screen_ranking.csv: each parameter set's target values, misses (in precisions) and the
    weighted distance sqrt(sum miss^2), nearest first; a set with a missing value ranks last."""
    frame = design.drop(columns=[k for k in design.columns if k.startswith("u.")]).copy()
    misses = []
    for t in targets:
        values = quantity_values(c, t.quantity, np.arange(c.repeats))
        frame[t.quantity.name] = values
        frame[f"{t.quantity.name}_miss"] = m = np.array([miss(v, t) for v in values])
        misses.append(m)
    frame["distance"] = np.sqrt(np.sum(np.square(misses), axis=0)) if misses else np.nan
    frame = frame.sort_values("distance", na_position="last", kind="stable").reset_index(drop=True)
    frame.insert(0, "rank", np.arange(1, len(frame) + 1))
    return frame
