"""When each ejected grain's last liquid bridge broke, from the dumps an impact already writes.

A bridge lives while the gap between two grains is below its rupture distance S_c (both LIGGGHTS models
break it there, campaign/liquid.py). The pair dumps come every 25 ms, too seldom to see a bridge break,
so the times are read from positions: the motion dump (every moving grain, every 0.1 ms) gives the
ejected grain and its moving neighbours, the latest full snapshot (every 5 ms) those at rest. An ejected
grain starts in the bed, held by its neighbours' bridges; the last of them broke at its first motion
sample free of every bridge. A grain that lands forms new bridges: those are not its launch's. S_c of a
pair is the mean pair's (the run's capillary block, `rupture_distance_mean_m`) scaled as the cube root
of the pair's volume (R1^3 + R2^3), exact for the paper's and the moisture mapping's volumes and
washino's, within a few % for easo's (liquid.py). Times in s after launch, lengths in m.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .observables.context import ImpactContext
from .plane import to_plane

COLUMNS = ["id", "rupture_time_s", "never_free"]


def pair_rupture_distance_m(sc_mean_m: float, r_mean_m: float, r1: np.ndarray | float, r2: np.ndarray | float):
    """S_c of pairs of radii r1, r2 from the mean pair's, as the cube root of R1^3 + R2^3."""
    return sc_mean_m * np.cbrt((np.asarray(r1) ** 3 + np.asarray(r2) ** 3) / (2.0 * r_mean_m**3))


def bridged(x: float, z: float, r: float, others: pd.DataFrame, length_m: float, sc_mean_m: float,
            r_mean_m: float) -> bool:
    """Whether a grain at (x, z) of radius r lies within S_c of any of `others` (x periodic over length_m)."""
    dx = np.mod(others.x.to_numpy() - x + length_m / 2.0, length_m) - length_m / 2.0
    gap = np.hypot(dx, others.z.to_numpy() - z) - r - others.radius.to_numpy()
    near = gap > -0.5 * r  # leave out the grain itself (its own row, gap = -2 r)
    sc = pair_rupture_distance_m(sc_mean_m, r_mean_m, r, others.radius.to_numpy())
    return bool(np.any(near & (gap < sc)))


def _frames_at(rests: list[tuple[float, pd.DataFrame]], moving: pd.DataFrame, t: float) -> pd.DataFrame:
    """Every grain's place at motion time t: the latest full snapshot (`rests`: each snapshot's time and
    its grains indexed by id), moved to where the motion dump's sample at t (`moving`) has them."""
    rest = next((f for ft, f in reversed(rests) if ft <= t + 1e-12), rests[0][1])
    moving = moving.set_index("id")[["x", "z", "radius"]]
    return pd.concat([rest.drop(index=rest.index.intersection(moving.index)), moving])


def rupture_times(ctx: ImpactContext, ids) -> pd.DataFrame:
    """For each grain id in `ids` (the run's ejected grains): when its last bed bridge broke (its first
    motion sample free of every bridge) and whether it never was free (a cluster that flew together).
    A grain is looked at until its first free sample: the later ones cannot change its answer, and
    skipping them keeps the report's cost near the few samples an ejectum takes to come free."""
    block = ctx.statepoint.get("capillary") or {}
    sc_mean = block.get("rupture_distance_mean_m")
    ids = [int(i) for i in ids]
    if sc_mean is None or not ids:
        return pd.DataFrame(columns=COLUMNS)
    r_mean = ctx.diameter_m / 2.0
    rests = [(s.timestep * ctx.dt_s, to_plane(s.atoms, ctx.geometry).set_index("id")[["x", "z", "radius"]])
             for s in ctx.full]
    motion = ctx.motion
    at_time = dict(tuple(motion.groupby("time", sort=True)))
    samples: dict[int, list[tuple[float, bool]]] = {i: [] for i in ids}
    free: set[int] = set()
    for t, rows in motion[motion.id.isin(ids)].groupby("time", sort=True):
        rows = rows[~rows.id.isin(list(free))]
        if rows.empty:
            continue
        everyone = _frames_at(rests, at_time[t], float(t))
        for row in rows.itertuples():
            held = bridged(row.x, row.z, row.radius, everyone, ctx.length_m, sc_mean, r_mean)
            samples[int(row.id)].append((float(t), held))
            if not held:
                free.add(int(row.id))
    return pd.DataFrame([{"id": i, **_last_rupture(samples[i])} for i in ids], columns=COLUMNS)


def _last_rupture(samples: list[tuple[float, bool]]) -> dict:
    """From one grain's (time, bridged) samples in time order: the first sample free of every bridge
    (its last bed bridge broke there; bridges it forms after landing are later ones), NaN if it never was."""
    free = [t for t, held in samples if not held]
    if not free:
        return {"rupture_time_s": math.nan, "never_free": bool(samples)}
    return {"rupture_time_s": free[0], "never_free": False}
