"""From the sweep's liquid settings to the numbers of LIGGGHTS' capillary block.

Two bridge-volume mappings (setting `liquid.bridge_volume`):

- paper: V = 0.4/3 pi (R1^3 + R2^3) = 0.1 (V1 + V2) for every wet case. It does not depend on w, so
  in this mapping w only switches the bridges on; it is what the paper's Section 2.3 writes.
- moisture: grain i carries the liquid volume w rho_s/rho_l V_i, shared evenly among its
  `coordination` bridges, so a bridge holds V = w rho_s/rho_l (V1 + V2) / Z. The volume grows with w,
  which is what makes the paper's w = 0.01, 0.02, 0.03 differ.

LIGGGHTS parameterises liquid per grain (surfaceLiquidContent, a volume fraction of the grain) and
builds bridges by its own rule, so the mapping differs by model:

- washino with `modifyLbVolume on`: V = f (V_L1 + V_L2) with f = lbVolumeFraction; both mappings are
  exact for every pair (slc f = 0.1 for paper; slc = w rho_s/rho_l, f = 1/Z for moisture).
- easo: V = sum_i V_Li g_i with g_i = (1 - sqrt(1 - Rj^2/(Ri+Rj)^2))/2 (g = 0.0669873 for equal
  grains); slc is chosen so the mean pair gets the intended volume; unequal pairs deviate (the
  volume ratio is reported as `easo_volume_ratio_extreme`).

The Debian build computes the effective contact angle as 0.5 theta_i theta_j in radians (the upstream
fix of 2021 is missing), so the angle is corrected on input: theta_in = sqrt(2 theta) rad.

The viscous part of either model is 6 pi eta rEff v / max(minSeparationDistanceRatio, gap/rEff) (normal)
and a log term of the same ratio (tangential); `liquid.viscosity_scaling` keeps the capillary number when
the Bond number scales the surface tension, and campaign/lubrication.py checks the time step its
drag needs when `min_separation_ratio` lets it rise toward contact.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from analysis import capillary

from .derive import diameter_range_m
from .physics import G_M_S2, grain_mass_kg
from .settings import PointLike, as_point, as_section

REACH_MARGIN = 1.05
"""maxSeparationDistanceRatio is set 5% beyond the largest S_c/(Ri+Rj) of the bed's pairs."""


@dataclass(frozen=True)
class CapillaryBlock:
    """Everything the capillary partial renders, and what it means for the mean pair."""

    model: str
    surface_tension_n_m: float
    physical_surface_tension_n_m: float
    contact_angle_input_deg: float
    contact_angle_deg: float
    viscosity_pa_s: float
    physical_viscosity_pa_s: float
    viscosity_scaling: str
    min_separation_ratio: float
    max_separation_ratio: float
    liquid_content: float
    lb_volume_fraction: float | None
    transfer: str
    bridge_volume_mean_m3: float
    rupture_distance_mean_m: float
    rupture_distance_max_ratio: float
    contact_force_mean_n: float
    bond_number: float
    easo_volume_ratio_extreme: float | None

    def as_record(self) -> dict[str, Any]:
        return asdict(self)


def intended_bridge_volume_m3(liquid: Any, grain_density: float, r1: float, r2: float) -> float:
    """The bridge volume the chosen mapping means for a pair of radii r1, r2 (m); `liquid`: the typed
    section or its dict."""
    liquid = as_section("liquid", liquid)
    if liquid.bridge_volume == "paper":
        return capillary.paper_bridge_volume_m3(r1, r2)
    v1, v2 = (4.0 / 3.0 * math.pi * r**3 for r in (r1, r2))
    return liquid.moisture * grain_density / liquid.density_kg_m3 * (v1 + v2) / liquid.coordination


def _model_inputs(liquid: Any, grain_density: float, r_mean: float) -> tuple[float, float | None]:
    """surfaceLiquidContentInitial and lbVolumeFraction that make the mean pair's bridge intended."""
    target = intended_bridge_volume_m3(liquid, grain_density, r_mean, r_mean)
    v_grain = 4.0 / 3.0 * math.pi * r_mean**3
    if liquid.model == "washino":
        if liquid.bridge_volume == "paper":
            return 0.1, 1.0
        return liquid.moisture * grain_density / liquid.density_kg_m3, 1.0 / liquid.coordination
    g = capillary.easo_bridge_volume_m3(r_mean, r_mean, 1.0, 1.0) / (2 * v_grain)
    return target / (2 * g * v_grain), None


def model_bridge_volume_m3(block_model: str, slc: float, f: float | None, r1: float, r2: float) -> float:
    if block_model == "washino":
        return capillary.washino_bridge_volume_m3(r1, r2, slc, slc, f)
    return capillary.easo_bridge_volume_m3(r1, r2, slc, slc)


def model_force_n(block_model: str, r1: float, r2: float, gap_m: float, volume: float, gamma: float,
                  alpha_rad: float) -> float:
    fn = capillary.washino_force_N if block_model == "washino" else capillary.easo_force_N
    return float(fn(r1, r2, gap_m, volume, gamma, alpha_rad))


def mean_pair_bridge_volume_m3(liquid: Any, grains: Any) -> float:
    """The bridge volume the block gives a pair of mean grains (the model's, not the intended one), m^3."""
    r_mean = grains.diameter_mean_m / 2
    slc, f = _model_inputs(liquid, grains.density_kg_m3, r_mean)
    return model_bridge_volume_m3(liquid.model, slc, f, r_mean, r_mean)


def bridge_volume_problems(point: PointLike) -> list[str]:
    """A wet point whose mean pair's bridge is below LIGGGHTS_MIN_BRIDGE_VOLUME_M3: the binary applies
    no capillary force to it (volBond1000 < 1e-14 in its cohesion model), so the case would run dry
    under a wet name, and a w near the smallest float (5e-324) gives no volume at all."""
    point = as_point(point)
    liquid, grains = point.liquid, point.grains
    if not point.wet:
        return []
    volume = mean_pair_bridge_volume_m3(liquid, grains)
    if volume >= capillary.LIGGGHTS_MIN_BRIDGE_VOLUME_M3:
        return []
    # the volume is proportional to w (the paper's mapping, w-independent, never gets here)
    per_unit_w = mean_pair_bridge_volume_m3(point.with_liquid(moisture=1.0).liquid, grains)
    smallest = capillary.LIGGGHTS_MIN_BRIDGE_VOLUME_M3 / per_unit_w
    return [f"liquid.moisture: w = {liquid.moisture:.3g} gives the mean pair a bridge of {volume:.3g} m^3, below "
            f"the {capillary.LIGGGHTS_MIN_BRIDGE_VOLUME_M3:g} m^3 under which LIGGGHTS 3.8.0 applies no capillary "
            f"force: the case would be dry; give 0 or at least {smallest:.2g} for these grains"]


def scaled_viscosity_pa_s(liquid: Any, surface_tension_n_m: float) -> float:
    """The viscosity the deck gets, Pa s: as given, or (viscosity_scaling: with_surface_tension) scaled
    by the factor the Bond number scaled the surface tension by, which keeps the capillary number
    Ca = eta v / gamma of the physical liquid: the viscous and capillary forces keep their ratio at
    every Bond number, instead of a weak bridge with the physical viscosity being a viscous one."""
    if liquid.viscosity_scaling == "with_surface_tension":
        return liquid.viscosity_pa_s * surface_tension_n_m / liquid.surface_tension_n_m
    return liquid.viscosity_pa_s


def capillary_block(point: PointLike) -> CapillaryBlock | None:
    """The block for a wet point, or None for a dry one (a dry deck carries no cohesion model)."""
    point = as_point(point)
    liquid, grains = point.liquid, point.grains
    if not point.wet:
        return None
    rho = grains.density_kg_m3
    r_mean = grains.diameter_mean_m / 2
    dmin, dmax = diameter_range_m(grains)
    model = liquid.model
    slc, f = _model_inputs(liquid, rho, r_mean)
    alpha = math.radians(liquid.contact_angle_deg)
    # Debian's 0.5*theta_i*theta_j (radians): enter sqrt(2 theta) so the model sees theta
    alpha_in_deg = math.degrees(math.sqrt(2.0 * alpha)) if alpha > 0 else 0.0

    pairs = [(dmin / 2, dmin / 2), (dmin / 2, dmax / 2), (dmax / 2, dmax / 2), (r_mean, r_mean)]
    ratios = []
    for r1, r2 in pairs:
        vb = model_bridge_volume_m3(model, slc, f, r1, r2)
        ratios.append(capillary.rupture_distance_m(vb, alpha) / (r1 + r2))
    vb_mean = mean_pair_bridge_volume_m3(liquid, grains)
    gamma_phys = liquid.surface_tension_n_m
    # force at contact of the mean pair (washino: just above contact, its separated branch)
    gap0 = 1e-9 * r_mean if model == "washino" else 0.0
    f_unit = model_force_n(model, r_mean, r_mean, gap0, vb_mean, 1.0, alpha)
    # a disk's weight is per metre of thickness, as its bridge force (LIGGGHTS applies the same force law)
    weight = grain_mass_kg(2 * r_mean, rho, point.shortcuts.geometry) * G_M_S2
    if liquid.cohesion == "bond_number":
        gamma = liquid.target_bond_number * weight / f_unit
    else:
        gamma = gamma_phys
    eta = scaled_viscosity_pa_s(liquid, gamma)
    easo_ratio = None
    if model == "easo":
        r1, r2 = dmin / 2, dmax / 2
        easo_ratio = (model_bridge_volume_m3(model, slc, f, r1, r2)
                      / intended_bridge_volume_m3(liquid, rho, r1, r2))
    return CapillaryBlock(
        model=model,
        surface_tension_n_m=gamma,
        physical_surface_tension_n_m=gamma_phys,
        contact_angle_input_deg=alpha_in_deg,
        contact_angle_deg=liquid.contact_angle_deg,
        viscosity_pa_s=eta,
        physical_viscosity_pa_s=liquid.viscosity_pa_s,
        viscosity_scaling=liquid.viscosity_scaling,
        min_separation_ratio=liquid.min_separation_ratio,
        max_separation_ratio=1.0 + REACH_MARGIN * max(ratios),
        liquid_content=slc,
        lb_volume_fraction=f,
        transfer=liquid.transfer,
        bridge_volume_mean_m3=vb_mean,
        rupture_distance_mean_m=capillary.rupture_distance_m(vb_mean, alpha),
        rupture_distance_max_ratio=max(ratios),
        contact_force_mean_n=f_unit * gamma,
        bond_number=f_unit * gamma / weight,
        easo_volume_ratio_extreme=easo_ratio,
    )
