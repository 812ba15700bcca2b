"""The bed grains the impact set in motion: which left the surface, which were ejected, which came back,
and how fast they went."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ..constants import G_M_S2
from ..kinematics import grain_speeds_m_s
from ..surface import SurfaceProfile
from .base import DIMENSIONLESS, Family, Plot, observable
from .context import ImpactContext

EJECTA_COLUMNS = ["id", "diameter_m", "ejection_time_s", "ejection_speed_m_s", "ejection_angle_deg",
                  "max_height_m", "left_time_s", "left_speed_m_s", "ejected", "returned", "return_time_s",
                  "pulled_back", "speed_t_end_m_s"]

EJECTA_GRAIN_COLUMNS = {
    "id": ("", "the grain's LIGGGHTS id"), "diameter_m": ("m", "the grain's diameter"),
    "ejection_time_s": ("s", "when it cleared h_ej above z_s, moving up; NaN if never"),
    "ejection_speed_m_s": ("m/s", "its speed there"), "ejection_angle_deg": ("deg", "its angle above the horizontal there"),
    "max_height_m": ("m", "its highest centre above z_s"), "left_time_s": ("s", "when it left the surface (cleared h_lift)"),
    "left_speed_m_s": ("m/s", "its speed then"), "ejected": ("1", "whether it cleared h_ej"),
    "returned": ("1", "whether it was back below h_lift by t_end"), "return_time_s": ("s", "when it came back; NaN if not"),
    "pulled_back": ("1", "whether it came back sooner than 0.8 of its free flight 2 vz/g"),
    "speed_t_end_m_s": ("m/s", "its speed at t_end"),
}
"""The per-grain columns of tables/ejecta: (unit, definition)."""

PULL_BACK_FRACTION = 0.8
"""A grain back below h_lift sooner than this fraction of its free flight (2 vz/g from the moment
it left) was pulled back: by a liquid bridge (or a collision), not by gravity alone."""


def _first_rows(ids: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ids, row of each id's first row where mask holds), ids ascending, in rows ordered by time."""
    rows = np.nonzero(mask)[0]
    first_ids, k = np.unique(ids[rows], return_index=True)
    return first_ids, rows[k]


def ejecta_table(motion: pd.DataFrame, surface: SurfaceProfile, incident_id: int, eject_height_m: float,
                 lift_height_m: float | None = None, final: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per bed grain that left the surface (Ejecta.text): when and how fast it left,
    whether it was ejected (cleared eject_height_m) and whether it was pulled back by t_end.

    On numpy arrays in time order: a grain's first sample above a height is its first row there. With
    pandas group-bys this table was a fifth of the campaign's own work per impact."""
    lift = eject_height_m if lift_height_m is None else lift_height_m
    m = motion[motion.id.to_numpy() != incident_id]
    if m.empty:
        return pd.DataFrame(columns=EJECTA_COLUMNS)
    order = np.argsort(m.time.to_numpy(), kind="stable")
    ids, t, x, z, vx, vz, radius = (m[c].to_numpy()[order] for c in ("id", "time", "x", "z", "vx", "vz", "radius"))
    height = z - surface.at(x)
    left_ids, li = _first_rows(ids, (height > min(lift, eject_height_m)) & (vz > 0))
    if left_ids.size == 0:
        return pd.DataFrame(columns=EJECTA_COLUMNS)
    ejected_ids, ei = _first_rows(ids, (height > eject_height_m) & (vz > 0))
    ejected = np.isin(left_ids, ejected_ids)
    at_ejection = np.searchsorted(left_ids, ejected_ids)

    def where_ejected(values: np.ndarray) -> np.ndarray:
        out = np.full(left_ids.size, np.nan)
        out[at_ejection] = values
        return out

    mine = np.isin(ids, left_ids)  # every sample of the grains that left
    grain = np.searchsorted(left_ids, ids[mine])
    peak = np.full(left_ids.size, -np.inf)
    np.maximum.at(peak, grain, height[mine])
    t_left = t[li]
    # back below h_lift, moving down, after having left: the first such sample is the return
    back = (t[mine] > t_left[grain]) & (height[mine] < lift) & (vz[mine] < 0)
    back_ids, bi = _first_rows(ids[mine], back)
    t_return = np.full(left_ids.size, np.nan)
    t_return[np.searchsorted(left_ids, back_ids)] = t[mine][bi]
    returned = ~np.isnan(t_return)
    speed_t_end = np.full(left_ids.size, np.nan)
    if final is not None:  # grains at rest are not in the motion dump: use the last full snapshot
        f = final.set_index("id").reindex(left_ids)
        speed_t_end = grain_speeds_m_s(f)
        returned = returned | (f.z.to_numpy() - surface.at(f.x.to_numpy()) < lift)
    free_flight = 2.0 * vz[li] / G_M_S2
    table = pd.DataFrame({
        "id": left_ids.astype("int64"),
        "diameter_m": 2.0 * radius[li],
        "ejection_time_s": where_ejected(t[ei]),
        "ejection_speed_m_s": where_ejected(np.hypot(vx[ei], vz[ei])),
        "ejection_angle_deg": where_ejected(np.degrees(np.arctan2(vz[ei], vx[ei]))),
        "max_height_m": peak,
        "left_time_s": t_left,
        "left_speed_m_s": np.hypot(vx[li], vz[li]),
        "ejected": ejected,
        "returned": returned,
        "return_time_s": t_return,
        "pulled_back": returned & ((t_return - t_left) < PULL_BACK_FRACTION * free_flight),
        "speed_t_end_m_s": speed_t_end,
    })
    return table[EJECTA_COLUMNS]


def ejection_summary(ejecta: pd.DataFrame, definition: str = "launch") -> dict[str, Any]:
    """N_ej, pulled-back grains and V_ej under each reading (Ejecta.text)."""
    ej = ejecta[ejecta.ejected.astype(bool)] if len(ejecta) else ejecta

    def mean(series: pd.Series) -> float:
        series = pd.to_numeric(series, errors="coerce").dropna()
        return float(series.mean()) if len(series) else math.nan

    speeds = {
        "launch": mean(ej.ejection_speed_m_s) if len(ej) else math.nan,
        "all_left": mean(ejecta.left_speed_m_s) if len(ejecta) else math.nan,
        "t_end": mean(ej.speed_t_end_m_s) if len(ej) else math.nan,
    }
    return {
        "n_ej": int(len(ej)),
        "n_left": int(len(ejecta)),
        "n_returned": int(ejecta.returned.astype(bool).sum()) if len(ejecta) else 0,
        "n_pulled_back": int(ejecta.pulled_back.astype(bool).sum()) if len(ejecta) else 0,
        "n_ej_pulled_back": int((ej.pulled_back.astype(bool)).sum()) if len(ej) else 0,
        "v_ej": speeds[definition],
        "v_ej_launch": speeds["launch"],
        "v_ej_all_left": speeds["all_left"],
        "v_ej_t_end": speeds["t_end"],
        "ejection_angle_deg": mean(ej.ejection_angle_deg) if len(ej) else math.nan,
    }


def _count(name: str, label: str, definition: str, *shown: str, **more: Any):
    return observable(name, DIMENSIONLESS, label, definition, *shown, display_unit="grains", **more)


class Ejecta(Family):
    title = "Ejecta"
    text = (
        "a bed grain has *left the surface* at the first sample (every `output.motion_dump_interval_s`) where "
        "its centre is more than h_lift = `analysis.lift_height_diameters` ({lift_height_diameters:g} <d>) "
        "above z_s at its current x while it moves up; it is *ejected* at the first sample where its centre "
        "is more than h_ej above z_s while it moves up. Its ejection speed and angle are taken at that sample "
        "(speed at the height h_ej, not the contact-exit speed, which is at most sqrt(v^2 + 2 g h_ej) and "
        "differs by < 2% at 0.3 m/s for h_ej = 0.25 mm). A grain that left the surface and came back below "
        "h_lift (moving down) before t_end has *returned* (`n_returned`); it was *pulled back* "
        "(`n_pulled_back`, reported apart) when it returned sooner than 0.8 of its free flight 2 vz/g from "
        "the moment it left: gravity alone cannot do that, a liquid bridge (or a collision) did. N_ej "
        "(`n_ej`) counts the ejected ones. V_ej has three readings of the paper, all reported: "
        "`v_ej_launch` (ejected grains at the h_ej crossing), `v_ej_all_left` (every grain that left the "
        "surface, pulled-back ones included, at the h_lift crossing), `v_ej_t_end` (the ejected grains' "
        "speed at t_end); `v_ej` is the one `analysis.ejection_speed_definition` names (default "
        "`{ejection_speed_definition}`).")
    observables = (
        _count("n_ej", "N_ej", "bed grains ejected: risen more than h_ej above z_s, moving up",
               "paper", "summary", "convergence", "headline", "figures", "report",
               plot=Plot(r"ejected grains per impact $N_{ej}$  (–)", "Fig. 10 analogue: number of ejected grains",
                         zero_baseline=True)),
        _count("n_left", "N_left", "bed grains that left the surface: risen more than h_lift above z_s, moving up",
               "summary"),
        _count("n_returned", "N_returned", "grains that left the surface and were back below h_lift by t_end",
               "summary"),
        _count("n_pulled_back", "N_pulled back",
               "returned grains that came back sooner than 0.8 of their free flight 2 vz/g", "summary"),
        _count("n_ej_pulled_back", "N_ej pulled back", "ejected grains that were pulled back"),
        observable("v_ej", "m/s", "V_ej", "mean ejection speed under `analysis.ejection_speed_definition`",
                   "paper", "figures", "report",
                   plot=Plot(r"mean ejection speed $V_{ej}$  (m/s)", "Fig. 9 analogue: mean speed of the ejected grains",
                             zero_baseline=True)),
        observable("v_ej_launch", "m/s", "V_ej launch", "mean speed of the ejected grains as they cleared h_ej",
                   "summary", "convergence", "headline"),
        observable("v_ej_all_left", "m/s", "V_ej all left",
                   "mean speed of every grain that left the surface, as it crossed h_lift", "summary", "convergence"),
        observable("v_ej_t_end", "m/s", "V_ej t_end", "mean speed of the ejected grains at t_end",
                   "summary", "convergence"),
        observable("ejection_angle_deg", "deg", "ejection angle",
                   "mean angle above the horizontal of the ejected grains as they cleared h_ej", "summary"),
        observable("returned_fraction", DIMENSIONLESS, "returned fraction",
                   "n_returned / n_left: of the grains that left the surface, the fraction back below h_lift by "
                   "t_end (pulled back or fallen); NaN when none left", "summary"),
    )

    @staticmethod
    def table(ctx: ImpactContext) -> pd.DataFrame:
        """The per-grain rows (tables/ejecta), made once per impact."""
        return ctx.memo("ejecta", lambda: ejecta_table(ctx.motion, ctx.surface, ctx.incident_id, ctx.h_ej_m,
                                                       ctx.h_lift_m, ctx.last))

    def compute(self, ctx: ImpactContext) -> dict[str, Any]:
        out = ejection_summary(self.table(ctx), ctx.definitions["ejection_speed_definition"])
        out["returned_fraction"] = out["n_returned"] / out["n_left"] if out["n_left"] else math.nan
        return out
