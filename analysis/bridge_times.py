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
    grain = np.array([[x, z, r]])
    return bool(_held(grain, others[["x", "z", "radius"]].to_numpy(float), length_m, sc_mean_m, r_mean_m)[0])


def _held(grains: np.ndarray, others: np.ndarray, length_m: float, sc_mean_m: float, r_mean_m: float) -> np.ndarray:
    """Per row (x, z, radius) of `grains`: whether it lies within S_c of any row of `others` (x periodic
    over length_m); a grain's own row (gap -2 r) is not a bridge."""
    x, z, r = (grains[:, k, None] for k in range(3))
    dx = np.mod(others[None, :, 0] - x + length_m / 2.0, length_m) - length_m / 2.0
    gap = np.hypot(dx, others[None, :, 1] - z) - r - others[None, :, 2]
    sc = pair_rupture_distance_m(sc_mean_m, r_mean_m, r, others[None, :, 2])
    return np.any((gap > -0.5 * r) & (gap < sc), axis=1)


class _Scene:
    """Every grain's place at each motion sample, as arrays: the latest full snapshot (every grain,
    sorted by id) with the grains the motion dump has at that time moved to where it has them."""

    def __init__(self, ctx: ImpactContext):
        self.rest_times = np.array([s.timestep * ctx.dt_s for s in ctx.full])
        self.rests = []
        for s in ctx.full:
            atoms = to_plane(s.atoms, ctx.geometry).sort_values("id")
            self.rests.append((atoms.id.to_numpy(np.int64), atoms[["x", "z", "radius"]].to_numpy(float)))
        motion = ctx.motion.sort_values(["time", "id"], kind="stable")
        self.times = motion.time.to_numpy(float)
        self.ids = motion.id.to_numpy(np.int64)
        self.xzr = motion[["x", "z", "radius"]].to_numpy(float)

    def sample(self, t: float) -> slice:
        """The motion dump's rows at time t."""
        return slice(int(np.searchsorted(self.times, t, "left")), int(np.searchsorted(self.times, t, "right")))

    def everyone(self, t: float, rows: slice) -> np.ndarray:
        """(x, z, radius) of every grain at motion time t: before the first full snapshot, the first one."""
        k = max(int(np.searchsorted(self.rest_times, t + 1e-12, "right")) - 1, 0)
        rest_ids, rest = self.rests[k]
        kept = ~np.isin(rest_ids, self.ids[rows], assume_unique=True)
        return np.concatenate([rest[kept], self.xzr[rows]])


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
    scene = _Scene(ctx)
    samples: dict[int, list[tuple[float, bool]]] = {i: [] for i in ids}
    looked_at = np.isin(scene.ids, ids)
    grains, grain_of_row = np.unique(scene.ids, return_inverse=True)
    free = np.zeros(len(grains), bool)  # per grain of the motion dump: free at an earlier sample
    for t in np.unique(scene.times[looked_at]):
        rows = scene.sample(float(t))
        wanted = np.flatnonzero(looked_at[rows] & ~free[grain_of_row[rows]]) + rows.start
        if not len(wanted):
            continue
        held = _held(scene.xzr[wanted], scene.everyone(float(t), rows), ctx.length_m, sc_mean, r_mean)
        for grain, h in zip(scene.ids[wanted], held):
            samples[int(grain)].append((float(t), bool(h)))
        free[grain_of_row[wanted[~held]]] = True
    return pd.DataFrame([{"id": i, **_last_rupture(samples[i])} for i in ids], columns=COLUMNS)


def _last_rupture(samples: list[tuple[float, bool]]) -> dict:
    """From one grain's (time, bridged) samples in time order: the first sample free of every bridge
    (its last bed bridge broke there; bridges it forms after landing are later ones), NaN if it never was."""
    free = [t for t, held in samples if not held]
    if not free:
        return {"rupture_time_s": math.nan, "never_free": bool(samples)}
    return {"rupture_time_s": free[0], "never_free": False}
