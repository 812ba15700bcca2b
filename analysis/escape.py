"""The escape filter: why the wet V_ej is fast. A liquid bridge takes work to break, so only the grains
that leave a wet surface faster than an escape speed get away, slowed by that work.

Every V_ej reading counts grains that rose 1 <d>, beyond a bridge's reach, so the wet mean is that of the
grains that escaped. Take the dry bed's ejection speeds as what the impact gives the grains; a grain held
by k bridges keeps v' = sqrt(v^2 - v_k^2) if v > v_k = sqrt(2 k W / m), W the work to pull one mean pair's
bridge from contact to its rupture distance S_c under the run's own force law (analysis/capillary.py's
easo or washino, as LIGGGHTS codes them), m a mean grain's mass (per metre of thickness for disks, as the
force). The filtered mean of the dry speeds is the wet V_ej this predicts; the fraction that passes, the
wet N_ej over the dry one. Energies in J (J/m for disks), speeds in m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import capillary

GAP_SAMPLES = 400
"""Separations from contact to S_c at which the bridge force is integrated (trapezoid rule)."""

WASHINO_START = 1e-9
"""washino's separated branch starts just above contact (its overlap branch jumps there), in units of
the grain radius: the same gap the capillary block reads its contact force at (campaign/liquid.py)."""


def grain_mass_kg(diameter_m: float, density_kg_m3: float, geometry: str = "monolayer") -> float:
    """A sphere's mass, or a disk's per metre of thickness (LIGGGHTS' `dimension 2`)."""
    if geometry == "disks":
        return density_kg_m3 * math.pi * diameter_m**2 / 4.0
    return density_kg_m3 * math.pi * diameter_m**3 / 6.0


def rupture_work_j(model: str, radius_m: float, volume_m3: float, surface_tension_n_m: float,
                   contact_angle_rad: float = 0.0) -> float:
    """The work to separate two equal grains of this radius from contact to S_c against their bridge, J."""
    force = capillary.washino_force_N if model == "washino" else capillary.easo_force_N
    s_c = capillary.rupture_distance_m(volume_m3, contact_angle_rad)
    start = WASHINO_START * radius_m if model == "washino" else 0.0
    gaps = np.linspace(start, s_c, GAP_SAMPLES)
    f = np.array([float(force(radius_m, radius_m, d, volume_m3, surface_tension_n_m, contact_angle_rad)) for d in gaps])
    return float(np.sum((f[1:] + f[:-1]) * np.diff(gaps)) / 2.0)


def escape_speed_m_s(work_j: float, mass_kg: float, bridges: int) -> float:
    """The least speed at which a grain held by `bridges` bridges of this work gets away."""
    return math.sqrt(2.0 * bridges * work_j / mass_kg)


@dataclass(frozen=True)
class Filtered:
    escape_speed_m_s: float
    passing_fraction: float
    """Of the dry ejection speeds, the share above the escape speed."""
    mean_speed_m_s: float
    """The mean of sqrt(v^2 - v_esc^2) over those: the predicted wet V_ej (NaN if none passes)."""


def filtered(dry_speeds_m_s: np.ndarray, escape_m_s: float) -> Filtered:
    """The dry speeds through the escape filter of one escape speed."""
    v = np.asarray(dry_speeds_m_s, float)
    v = v[np.isfinite(v)]
    passed = v[v > escape_m_s]
    mean = float(np.sqrt(passed**2 - escape_m_s**2).mean()) if passed.size else math.nan
    return Filtered(escape_m_s, passed.size / v.size if v.size else math.nan, mean)
