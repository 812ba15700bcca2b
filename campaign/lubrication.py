"""The time step the bridges' viscous force needs, checked before anything runs.

LIGGGHTS 3.8.0's easo and washino models (cohesion_model_*_capillary_viscous.h) add to every bridge
a dashpot: normal 6 pi eta rEff v_n / max(s, gap/rEff), tangential 6 pi eta rEff (8/15 ln(1/max(s,
gap/rEff)) + 0.9588) v_t, with s = minSeparationDistanceRatio (`liquid.min_separation_ratio`); while
the grains touch the force is taken at s. With s = 1.01 the drag is about Stokes'; with s = 0.01 the
normal drag near contact is 100 times that, a lubrication force ~ 1/separation. The integrator is
explicit: a dashpot of coefficient c on the pair's effective mass m advances the relative velocity by
the factor 1 - c dt / m per step, which reverses the velocity above 1 and grows without bound above 2.
The smallest pair is the stiffest (c grows as r, the mass as r^3), so it sets the step.
"""

from __future__ import annotations

import math

from .derive import derive_numerics, diameter_range_m
from .liquid import bridge_volume_problems, capillary_block
from .physics import grain_mass_kg
from .settings import PointLike, as_point

VISCOUS_STEP_LIMIT = 1.0
"""Largest c dt / m of the smallest pair's bridge dashpot a run may have: above it one step's drag
reverses the relative velocity (explicit Euler's factor 1 - c dt / m turns negative); 2 is where it
diverges. 1 leaves that factor of 2 for a grain held by several bridges at once."""

TANGENTIAL_MASS_SHARE = {"monolayer": 2.0 / 7.0, "disks": 1.0 / 3.0}
"""The effective mass of a pair's relative sliding at the contact point over its reduced mass, rotation
included: 1 / (1 + m r^2 / I) for equal grains (spheres I = 2/5 m r^2; disks 1/2 m r^2)."""


def drag_coefficients_kg_s(viscosity_pa_s: float, r_eff_m: float, min_separation_ratio: float) -> tuple[float, float]:
    """(normal, tangential) viscous coefficients of a bridge at its closest (gap/rEff at the cap), kg/s."""
    stokes = 6.0 * math.pi * viscosity_pa_s * r_eff_m
    return stokes / min_separation_ratio, stokes * abs(8.0 / 15.0 * math.log(1.0 / min_separation_ratio) + 0.9588)


def stable_timestep_s(viscosity_pa_s: float, radius_m: float, mass_kg: float, min_separation_ratio: float,
                      geometry: str) -> float:
    """The largest step at which the smallest pair's bridge dashpot has c dt / m <= VISCOUS_STEP_LIMIT, s
    (inf without viscosity)."""
    c_n, c_t = drag_coefficients_kg_s(viscosity_pa_s, radius_m / 2.0, min_separation_ratio)
    m_n = mass_kg / 2.0
    rate = max(c_n / m_n, c_t / (TANGENTIAL_MASS_SHARE[geometry] * m_n))
    return math.inf if rate == 0 else VISCOUS_STEP_LIMIT / rate


def smallest_stable_ratio(viscosity_pa_s: float, radius_m: float, mass_kg: float, timestep_s: float,
                          geometry: str) -> float:
    """The least min_separation_ratio whose drag this time step holds (bisection: the drag falls as it rises)."""
    low, high = 0.01, 2.0
    if stable_timestep_s(viscosity_pa_s, radius_m, mass_kg, high, geometry) < timestep_s:
        return math.inf
    for _ in range(50):
        mid = math.sqrt(low * high)
        low, high = (mid, high) if stable_timestep_s(viscosity_pa_s, radius_m, mass_kg, mid, geometry) < timestep_s \
            else (low, mid)
    return high


def viscous_timestep_problems(point: PointLike, relaxed: bool = False) -> list[str]:
    """A wet point whose time step (its own: an impact's, or a bed's with `relaxed` as derive_numerics
    takes it) is above what the smallest pair's bridge drag needs; empty for a dry point or one that holds."""
    point = as_point(point)
    dmin, _ = diameter_range_m(point.grains)
    if dmin <= 0:
        return []  # no smallest grain, so no bridge to size: numerics_problems says why
    if bridge_volume_problems(point):
        return []  # no bridge to drag: liquid.bridge_volume_problems says why (a volume below the binary's floor)
    block = capillary_block(point)
    if block is None or block.viscosity_pa_s == 0:
        return []
    geometry = point.shortcuts.geometry
    mass = grain_mass_kg(dmin, point.grains.density_kg_m3, geometry)
    dt = derive_numerics(point, relaxed).timestep_s
    s, eta = block.min_separation_ratio, block.viscosity_pa_s
    needed = stable_timestep_s(eta, dmin / 2, mass, s, geometry)
    if dt <= needed:
        return []
    least = smallest_stable_ratio(eta, dmin / 2, mass, dt, geometry)
    raise_to = f"raise liquid.min_separation_ratio to at least {least:.3g}, or " if math.isfinite(least) else ""
    return [f"liquid.min_separation_ratio: {s:g} makes the bridge drag of the smallest pair ({dmin:.3g} m grains, "
            f"eta = {eta:.3g} Pa s) a dashpot that needs a time step <= {needed:.3g} s (c dt / m <= "
            f"{VISCOUS_STEP_LIMIT:g}); the run's step is {dt:.3g} s, at which the drag reverses the grains' "
            f"relative velocity each step: {raise_to}lower the time step to {needed / dt:.3g} of it "
            "(numerics.timestep_fraction, or the bed's settle/relax fraction)"]
