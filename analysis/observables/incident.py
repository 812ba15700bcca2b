"""The incident grain: when and how it hit the bed, and whether and how it rebounded."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ..constants import G_M_S2
from ..surface import SurfaceProfile
from .base import DIMENSIONLESS, Family, Plot, observable
from .context import ImpactContext

DEPARTURE_TOLERANCE = 0.01
"""Relative velocity change that marks the incident grain's first contact."""


def incident_stats(track: pd.DataFrame, surface: SurfaceProfile, launch: dict[str, float],
                   height_m: float, speed_in_m_s: float) -> dict[str, Any]:
    """Impact and rebound of the incident grain from its sampled trajectory (IncidentGrain.text)."""
    track = track.sort_values("time")
    t = track.time.to_numpy()
    vx, vz = track.vx.to_numpy(), track.vz.to_numpy()
    vx_free = np.full_like(t, launch["vx_m_s"])
    vz_free = launch["vz_m_s"] - G_M_S2 * t
    departed = np.hypot(vx - vx_free, vz - vz_free) > DEPARTURE_TOLERANCE * speed_in_m_s
    out: dict[str, Any] = {"impact_time_s": math.nan, "impact_speed_m_s": math.nan,
                           "impact_angle_deg": math.nan, "rebounded": False, "e_r": math.nan,
                           "rebound_speed_m_s": math.nan, "rebound_angle_deg": math.nan,
                           "rebound_time_s": math.nan}
    if not departed.any():
        return out
    k = int(np.argmax(departed))
    j = max(k - 1, 0)
    v_imp = math.hypot(vx[j], vz[j])
    out.update(impact_time_s=float(t[k]), impact_speed_m_s=v_imp,
               impact_angle_deg=math.degrees(math.atan2(-vz[j], vx[j])))
    above = (track.z.to_numpy() - surface.at(track.x.to_numpy()) > height_m) & (vz > 0)
    above[: k + 1] = False
    if above.any():
        r = int(np.argmax(above))
        v_reb = math.hypot(vx[r], vz[r])
        out.update(rebounded=True, e_r=v_reb / v_imp, rebound_speed_m_s=v_reb,
                   rebound_angle_deg=math.degrees(math.atan2(vz[r], vx[r])), rebound_time_s=float(t[r]))
    return out


class IncidentGrain(Family):
    title = "Incident grain"
    text = (
        "contact starts at the first sample whose velocity departs from the drag-free flight by more than "
        "1% of V_in; the impact velocity is the last sample before it. The grain has *left the bed* at the "
        "first later sample where its centre is more than h_ej = `analysis.ejection_height_diameters` "
        "({ejection_height_diameters:g} <d>) above z_s at its x and it moves up; its speed and angle there "
        "are the rebound speed and angle, and e_r = rebound speed / impact speed. A grain that never leaves "
        "the bed before t_end is *trapped*: e_r is NaN and `rebounded` is false.")
    observables = (
        observable("impact_time_s", "s", "t_impact", "time after launch of the incident grain's first contact"),
        observable("impact_speed_m_s", "m/s", "V_impact", "the incident grain's speed at the sample before contact"),
        observable("impact_angle_deg", "deg", "impact angle",
                   "the incident grain's angle below the horizontal at the sample before contact"),
        observable("rebounded", DIMENSIONLESS, "rebounded",
                   "true when the incident grain left the bed (rose h_ej above z_s, moving up) before t_end",
                   "summary", display_unit="true/false"),
        observable("e_r", DIMENSIONLESS, "e_r", "restitution coefficient: rebound speed / impact speed; NaN if trapped",
                   "paper", "summary", "convergence", "headline", "figures", "report",
                   plot=Plot(r"restitution coefficient $e_r$  (–)",
                             "Fig. 8 analogue: restitution coefficient of the incident grain", zero_baseline=False)),
        observable("rebound_speed_m_s", "m/s", "V_rebound", "the incident grain's speed as it left the bed"),
        observable("rebound_angle_deg", "deg", "rebound angle",
                   "the incident grain's angle above the horizontal as it left the bed", "summary"),
        observable("rebound_time_s", "s", "t_rebound", "time after launch at which the incident grain left the bed"),
    )

    def compute(self, ctx: ImpactContext) -> dict[str, Any]:
        return incident_stats(ctx.incident_track, ctx.surface, ctx.statepoint["derived"]["launch"], ctx.h_ej_m,
                              ctx.v_in_m_s)
