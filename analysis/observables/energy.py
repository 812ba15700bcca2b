"""Where the incident grain's kinetic energy went: the paper's energy ratio P and the energy left at t_end."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ..kinematics import grain_kinetic_energies_j, grain_speeds_m_s, kinetic_energy_j
from ..surface import SurfaceProfile
from .base import DIMENSIONLESS, Family, Plot, observable
from .context import ImpactContext, airborne


def kinetic_energy_parts_j(last: pd.DataFrame, before: SurfaceProfile, incident_id: int,
                           lift_height_m: float) -> dict[str, float]:
    """E_end split three ways, J: the incident grain, the bed grains still in flight (above h_lift over
    z_s), and the bed itself. P and E_end are read at a fixed t_end while the incident grain and the
    ejecta are mid-flight, so the split says which of them a difference in E_end between two settings
    comes from (a setting that left the bed ringing would show in the third part)."""
    incident = (last.id == incident_id).to_numpy()
    flying = airborne(last, before, lift_height_m) & ~incident
    ke = grain_kinetic_energies_j(last)
    return {"ke_end_incident_j": float(ke[incident].sum()), "ke_end_airborne_j": float(ke[flying].sum()),
            "ke_end_bed_j": float(ke[~incident & ~flying].sum())}


def energy_ratio(ke_in_j: float, ke_end_j: float, speeds_m_s: np.ndarray, rest_speed_m_s: float | None) -> float:
    """The paper's P = m_in V_in^2 / sum m_i v_i^2 at t_end, or NaN when the bed is at rest then: no grain
    faster than the run's own speed at rest (`rest_speed_m_s`, m/s: the speed below which the impact put
    grains to sleep, or the paper's settling criterion in a run where none sleeps). What such a bed still
    holds is a grain creeping or rounding, or once grains sleep nothing at all: P of such a run is 1e5..1e24
    or infinite, set by what is left over, not by the impact. None: only a bed holding no energy is at rest."""
    if ke_end_j <= 0.0:
        return math.nan
    if rest_speed_m_s is not None and (len(speeds_m_s) == 0 or float(np.max(speeds_m_s)) <= rest_speed_m_s):
        return math.nan
    return ke_in_j / ke_end_j


def rest_speed_m_s(statepoint: dict[str, Any]) -> float | None:
    """The speed below which a run's grains are at rest, m/s: the speed its impact put grains to sleep at
    (shortcuts.sleep_speed_m_s as the run used it), else the bed's settling criterion."""
    shortcuts = statepoint.get("shortcuts") or {}
    if shortcuts.get("sleep_after_impact_s") is not None and shortcuts.get("sleep_speed_m_s") is not None:
        return shortcuts["sleep_speed_m_s"]
    return statepoint["point"].get("bed", {}).get("settle_velocity_m_s")


def _part(name: str, label: str, definition: str):
    return observable(name, "J", label, definition, "summary", "convergence")


class Energy(Family):
    title = "Energy ratio"
    text = (
        "P = m_in V_in^2 / sum_i m_i |v_i|^2 over all grains (incident included) at the last full snapshot "
        "(t_end), as the paper defines it: kinetic energy before over kinetic energy after; the kinetic "
        "energy of all grains at every full snapshot is in `tables/energy.csv`. P is empty (NaN) when the bed "
        "is at rest at t_end: no grain faster than the run's own speed at rest, the speed below which its "
        "impact put grains to sleep (`shortcuts.sleep_speed_m_s` or `wet_sleep_speed_m_s`, as the run's "
        "statepoint records it), or the paper's settling criterion (`bed.settle_velocity_m_s`) in a run "
        "where none sleeps: what E_end still holds then is a grain creeping, or rounding, and P would be "
        "set by what is left over, not by the impact. E_end (`ke_end_j`) is always there, also in three parts "
        "that sum to it: the incident grain's (`ke_end_incident_j`), the bed grains' still in flight above "
        "h_lift (`ke_end_airborne_j`) and the rest of the bed's (`ke_end_bed_j`).")
    observables = (
        observable("energy_ratio", DIMENSIONLESS, "P", "P = m_in V_in^2 / sum_i m_i |v_i|^2 at t_end; NaN when the bed is at rest",
                   "paper", "summary", "convergence", "headline", "figures", "report", title="P = E_in / E_end",
                   plot=Plot(r"energy ratio $P = E_{kin,\,before} / E_{kin,\,after}$  (–)",
                             r"Fig. 7 analogue: energy ratio $P = m_{in}V_{in}^2\,/\,\Sigma_i\, m_i V_i^2$ "
                             "(all grains, at the end)", zero_baseline=False, reference=(1.0, "P = 1 (no dissipation)"))),
        observable("ke_in_j", "J", "E_in", "the incident grain's kinetic energy at launch, m_in V_in^2 / 2"),
        observable("ke_end_j", "J", "E_end", "kinetic energy of all grains at t_end", "convergence", "headline"),
        _part("ke_end_incident_j", "E_end (incident grain)", "the incident grain's part of E_end"),
        _part("ke_end_airborne_j", "E_end (grains in flight)", "the part of E_end of bed grains above h_lift over z_s"),
        _part("ke_end_bed_j", "E_end (the bed)", "the part of E_end of the rest of the bed"),
        observable("t_end_s", "s", "t_end", "time after launch of the last full snapshot"),
    )

    def compute(self, ctx: ImpactContext) -> dict[str, Any]:
        first, last = ctx.first, ctx.last
        m_in = float(first.loc[first.id == ctx.incident_id, "mass"].iloc[0])
        ke_in = 0.5 * m_in * ctx.v_in_m_s**2
        ke_end = kinetic_energy_j(last)
        return {
            "energy_ratio": energy_ratio(ke_in, ke_end, grain_speeds_m_s(last), rest_speed_m_s(ctx.statepoint)),
            "ke_in_j": ke_in,
            "ke_end_j": ke_end,
            **kinetic_energy_parts_j(last, ctx.fine_before, ctx.incident_id, ctx.h_lift_m),
            "t_end_s": ctx.full[-1].timestep * ctx.dt_s,
        }
