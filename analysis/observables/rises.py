"""Grains that rose a little above their own place: what a liquid bridge can still pull back.

The ejecta family's heights (h_lift = 0.5 <d> above the surface top, h_ej = 1 <d>) lie beyond a bridge's
rupture distance (0.19-0.28 <d> at w = 0.01-0.03): no grain counted there can have been pulled back by a
bridge, and a count of pulled-back grains falls with w because fewer grains leave. Here a grain has
*risen* once its centre is more than `analysis.rise_diameters` above its own height in the first
snapshot while it moves up, a rise a bridge spans; the pulled-back fraction is over the grains that rose,
and the escape fraction says how many of them went on to leave the surface.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ..constants import G_M_S2
from .base import DIMENSIONLESS, Family, observable
from .context import ImpactContext
from .ejecta import PULL_BACK_FRACTION, Ejecta, _first_rows


def rise_table(motion: pd.DataFrame, first: pd.DataFrame, incident_id: int, rise_m: float) -> pd.DataFrame:
    """One row per bed grain that rose more than rise_m above its first-snapshot height while moving up:
    its id, when it rose, and whether it came back below that level (moving down) sooner than
    PULL_BACK_FRACTION of its free flight 2 vz/g from the moment it rose."""
    columns = ["id", "rise_time_s", "back_time_s", "pulled_back"]
    m = motion[motion.id.to_numpy() != incident_id]
    if m.empty:
        return pd.DataFrame(columns=columns)
    start = first.set_index("id").z
    order = np.argsort(m.time.to_numpy(), kind="stable")
    ids, t, z, vz = (m[c].to_numpy()[order] for c in ("id", "time", "z", "vz"))
    known = np.isin(ids, start.index.to_numpy())
    ids, t, z, vz = ids[known], t[known], z[known], vz[known]
    level = start.reindex(ids).to_numpy() + rise_m
    rose_ids, ri = _first_rows(ids, (z > level) & (vz > 0))
    if rose_ids.size == 0:
        return pd.DataFrame(columns=columns)
    grain = np.searchsorted(rose_ids, ids)
    mine = np.isin(ids, rose_ids)
    t_rose = np.full(ids.size, np.inf)
    t_rose[mine] = t[ri][grain[mine]]
    back_ids, bi = _first_rows(ids, mine & (t > t_rose) & (z < level) & (vz < 0))
    t_back = np.full(rose_ids.size, np.nan)
    t_back[np.searchsorted(rose_ids, back_ids)] = t[bi]
    free_flight = 2.0 * vz[ri] / G_M_S2
    return pd.DataFrame({"id": rose_ids.astype("int64"), "rise_time_s": t[ri], "back_time_s": t_back,
                         "pulled_back": (t_back - t[ri]) < PULL_BACK_FRACTION * free_flight})


def rise_summary(rises: pd.DataFrame, left_ids: np.ndarray) -> dict[str, Any]:
    """The counts and the two fractions (NaN when no grain rose)."""
    n = int(len(rises))
    pulled = int(rises.pulled_back.astype(bool).sum()) if n else 0
    escaped = int(np.isin(rises.id.to_numpy(), left_ids).sum()) if n else 0
    return {"n_rose": n, "n_rose_pulled_back": pulled,
            "rose_pulled_back_fraction": pulled / n if n else math.nan,
            "escape_fraction": escaped / n if n else math.nan}


class Rises(Family):
    title = "Rises within a bridge's reach"
    text = (
        "a bed grain has *risen* at the first sample where its centre is more than `analysis.rise_diameters` "
        "({rise_diameters:g} <d>) above its own height in the first snapshot while it moves up: a rise a "
        "liquid bridge spans (the bridges' rupture distance is 0.19-0.28 <d> at w = 0.01-0.03), where h_lift "
        "and h_ej lie beyond it. A risen grain back below that level, moving down, sooner than 0.8 of its free "
        "flight 2 vz/g from the moment it rose was pulled back; `rose_pulled_back_fraction` is their share of "
        "the risen grains, and `escape_fraction` the share of the risen grains that also left the surface "
        "(cleared h_lift).")
    observables = (
        observable("n_rose", DIMENSIONLESS, "N_rose",
                   "bed grains that rose more than analysis.rise_diameters above their own first height, moving up",
                   "summary", display_unit="grains"),
        observable("n_rose_pulled_back", DIMENSIONLESS, "N_rose pulled back",
                   "risen grains back below that level sooner than 0.8 of their free flight", "summary",
                   display_unit="grains"),
        observable("rose_pulled_back_fraction", DIMENSIONLESS, "pulled-back fraction",
                   "n_rose_pulled_back / n_rose; NaN when no grain rose", "summary"),
        observable("escape_fraction", DIMENSIONLESS, "escape fraction",
                   "of the risen grains, the share that also left the surface (cleared h_lift); NaN when none rose",
                   "summary"),
    )

    def compute(self, ctx: ImpactContext) -> dict[str, Any]:
        rises = rise_table(ctx.motion, ctx.first, ctx.incident_id, ctx.diameters("rise_diameters"))
        return rise_summary(rises, Ejecta.table(ctx).id.to_numpy())
