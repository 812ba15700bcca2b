"""Contact mechanics the tool needs before a run: stiffness, contact time, time step, launch.

These reproduce what LIGGGHTS 3.8.0's `model hooke` computes from the material properties
(normal_model_hooke.h, see shared/notes/liggghts-3.8.0-facts.md section 2), so the tool can pick
and check a time step, and pick a stiffness, without running the binary. SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from analysis.constants import G_M_S2  # noqa: F401  (the decks and the launch use the analysis's g)

MAX_STABLE_TIMESTEP_FRACTION = 0.25
"""Largest time step, as a fraction of the smallest pair's contact time, that the tool accepts.

A single linear spring integrated by velocity Verlet is stable below 2/omega = 0.64 t_c, but a grain
in a packed bed has several contacts in series and parallel, which raises its highest frequency; on the
Debian binary a settled bed stays quiet up to about t_c/4 and heats at t_c/3 (facts file section 7).
"""

DAMPED_TIMESTEP_LIMIT = (0.75, 0.1)
"""(restitution, fraction): below this restitution the time step may be at most this fraction of t_c.
hooke's tangential dashpot (gamma_t = gamma_n) acts on the tangential-rotational mode, about 1.9 times as
fast as the normal one for spheres, and a stronger dashpot narrows an explicit integrator's stable step.
Measured on a settled 1000-grain bed (d 0.35 mm) relaxed to E 3.67e7 Pa: at e 0.633 and 0.2 t_c 80-200
grains inside the bed kept jittering at 1e-4 to 9e-4 m/s for 0.25 s under the cooling drag; the same
deck settled within 0.045 s at 0.1 t_c, with tangential_damping off, or at e 0.9; at e 0.767 and 0.2 t_c
another bed settled in 0.8 CPU s (docs/notebook/2026-12-24-screen.md, "The low-e beds that did not settle")."""


RESTITUTION_TOLERANCE_AT_TENTH = 0.025
"""Relative error of a binary collision's restitution at dt = t_c/10, over every phase of the contact
onset within a step: `make bench` measured 0.882 to 0.918 for a set 0.9 (mean 0.90)."""

HARD_PARTICLES_ABOVE_PA = 1.0e9
"""LIGGGHTS refuses youngsModulus above this without `hard_particles yes`."""

LIGGGHTS_MIN_YOUNGS_PA = 5.0e6
"""The documented lower bound of youngsModulus in SI units."""


def sphere_mass_kg(diameter_m: float, density_kg_m3: float) -> float:
    return density_kg_m3 * math.pi / 6.0 * diameter_m**3


DISK_THICKNESS_M = 1.0
"""A 2D disk's thickness: LIGGGHTS with `dimension 2` gives a grain the mass rho pi r^2 x 1 m, as PFC 2D
does; every mass, energy and force of the disks geometry is per metre of thickness."""


def grain_mass_kg(diameter_m: float, density_kg_m3: float, geometry: str = "monolayer") -> float:
    """The mass LIGGGHTS gives a grain: a sphere's (monolayer), or a disk's of unit thickness (disks, kg
    per metre of thickness)."""
    if geometry == "disks":
        return density_kg_m3 * math.pi / 4.0 * diameter_m**2 * DISK_THICKNESS_M
    return sphere_mass_kg(diameter_m, density_kg_m3)


def effective_youngs_pa(youngs_pa: float, poisson: float) -> float:
    """Yeff of two grains of the same material (LIGGGHTS: 1/((1-nu^2)/Y + (1-nu^2)/Y))."""
    return youngs_pa / (2.0 * (1.0 - poisson**2))


@dataclass(frozen=True)
class Pair:
    """Two grains in contact, reduced to what the contact law sees; radius_b=inf is a wall."""

    radius_a_m: float
    radius_b_m: float
    density_kg_m3: float
    geometry: str = "monolayer"

    @property
    def reff_m(self) -> float:
        if math.isinf(self.radius_b_m):
            return self.radius_a_m
        return self.radius_a_m * self.radius_b_m / (self.radius_a_m + self.radius_b_m)

    @property
    def meff_kg(self) -> float:
        ma = grain_mass_kg(2 * self.radius_a_m, self.density_kg_m3, self.geometry)
        if math.isinf(self.radius_b_m):
            return ma
        mb = grain_mass_kg(2 * self.radius_b_m, self.density_kg_m3, self.geometry)
        return ma * mb / (ma + mb)


def hooke_kn_n_m(pair: Pair, youngs_pa: float, poisson: float, char_velocity_m_s: float) -> float:
    """Normal stiffness of LIGGGHTS `hooke`: the Hertz-equivalent spring at the characteristic velocity.

    kn = 16/15 sqrt(reff) Yeff (15 meff V^2 / (16 sqrt(reff) Yeff))^(1/5).
    """
    yeff = effective_youngs_pa(youngs_pa, poisson)
    sr = math.sqrt(pair.reff_m)
    return 16.0 / 15.0 * sr * yeff * (15.0 * pair.meff_kg * char_velocity_m_s**2 / (16.0 * sr * yeff)) ** 0.2


CONTACT_LAWS = ("hooke", "linear_paper")
"""The normal springs a deck can use: LIGGGHTS' `hooke` (the Hertz-equivalent spring at the characteristic
velocity, from E and the pair's mass) or the paper's linear law (its eq. 9), rendered through
`hooke/stiffness` (campaign/contact_law.py)."""

LINEAR_DECK_SHARE = 0.5
"""min(R_i, R_j)/(R_i + R_j) of the pair whose spring the linear law's deck uses for every pair: the mean
pair, as every pair of equal grains: k_n = E x 1 m / 2 (campaign/contact_law.py measures what one spring for
the whole size distribution costs)."""


def normal_stiffness_n_m(pair: Pair, youngs_pa: float, poisson: float, char_velocity_m_s: float,
                         law: str = "hooke") -> float:
    """The normal spring a deck gives this pair, N/m (per metre of thickness for disks): hooke's, or the
    linear law's one k_n per type pair, E x 1 m x LINEAR_DECK_SHARE (no Poisson ratio, no velocity)."""
    if law == "linear_paper":
        return youngs_pa * DISK_THICKNESS_M * LINEAR_DECK_SHARE
    if law != "hooke":
        raise ValueError(f"numerics.contact_law: {law!r} is not one of {', '.join(CONTACT_LAWS)}")
    return hooke_kn_n_m(pair, youngs_pa, poisson, char_velocity_m_s)


def damping_ratio_factor(restitution: float) -> float:
    """sqrt(ln^2 e + pi^2): ties the contact time of a damped linear spring to sqrt(meff/kn)."""
    ln_e = math.log(restitution)
    return math.sqrt(ln_e**2 + math.pi**2)


def contact_time_s(pair: Pair, youngs_pa: float, poisson: float, char_velocity_m_s: float,
                   restitution: float, law: str = "hooke") -> float:
    """Duration of one binary collision of the damped linear spring (independent of impact speed).

    With gamma_n = sqrt(4 meff kn ln^2 e / (ln^2 e + pi^2)) the damped frequency is
    sqrt(kn/meff) pi / sqrt(ln^2 e + pi^2), so t_c = sqrt(meff/kn) sqrt(ln^2 e + pi^2). The linear law's
    one damping per type pair is the mean pair's, so a smaller pair is a little less damped and its
    contact a little shorter than this: by (1 - zeta^2)^(1/2), under 0.1% at e = 0.9.
    """
    kn = normal_stiffness_n_m(pair, youngs_pa, poisson, char_velocity_m_s, law)
    return math.sqrt(pair.meff_kg / kn) * damping_ratio_factor(restitution)


def max_overlap_m(pair: Pair, youngs_pa: float, poisson: float, char_velocity_m_s: float,
                  impact_velocity_m_s: float, law: str = "hooke") -> float:
    """Largest overlap of an undamped linear spring hit at this normal speed: v sqrt(meff/kn).

    The dashpot only lowers it, so this bounds the overlap from above.
    """
    kn = normal_stiffness_n_m(pair, youngs_pa, poisson, char_velocity_m_s, law)
    return impact_velocity_m_s * math.sqrt(pair.meff_kg / kn)


def youngs_for_max_overlap_pa(pair: Pair, poisson: float, char_velocity_m_s: float,
                              impact_velocity_m_s: float, overlap_m: float, law: str = "hooke") -> float:
    """Invert max_overlap_m for E: hooke's kn scales as Yeff^(4/5), the linear law's as E, so the
    inversion is closed-form."""
    kn_needed = pair.meff_kg * impact_velocity_m_s**2 / overlap_m**2
    if law == "linear_paper":
        return kn_needed / (DISK_THICKNESS_M * LINEAR_DECK_SHARE)
    sr = math.sqrt(pair.reff_m)
    c = 16.0 / 15.0 * sr * (15.0 * pair.meff_kg * char_velocity_m_s**2 / (16.0 * sr)) ** 0.2
    yeff = (kn_needed / c) ** 1.25
    return yeff * 2.0 * (1.0 - poisson**2)


def rayleigh_time_s(radius_m: float, density_kg_m3: float, youngs_pa: float, poisson: float) -> float:
    """Rayleigh-wave crossing time of a grain, the limit LIGGGHTS' check/timestep/gran quotes."""
    shear = youngs_pa / (2.0 * (1.0 + poisson))
    return math.pi * radius_m * math.sqrt(density_kg_m3 / shear) / (0.1631 * poisson + 0.8766)


@dataclass(frozen=True)
class Launch:
    """Where the incident grain starts and with which velocity, so that it lands on the target."""

    x_m: float
    z_m: float
    vx_m_s: float
    vz_m_s: float
    flight_time_s: float
    impact_speed_m_s: float
    impact_angle_deg: float


def ballistic_launch(target_x_m: float, surface_z_m: float, height_m: float, radius_m: float,
                     speed_m_s: float, angle_deg: float, g: float = G_M_S2) -> Launch:
    """Launch V_in at angle_deg below horizontal from `height_m` above the surface, aimed at target_x.

    The paper launches at 10<d> height with V_in and 11.5 degrees; gravity then bends the path, so the
    launch x is found by solving the drag-free flight until the grain's lowest point reaches the surface.
    """
    a = math.radians(angle_deg)
    vx, vz = speed_m_s * math.cos(a), -speed_m_s * math.sin(a)
    drop = height_m - radius_m  # the grain's bottom starts this far above the surface
    # bottom height: drop + vz t - g t^2/2 = 0  ->  t = (vz + sqrt(vz^2 + 2 g drop)) / g
    t = (vz + math.sqrt(vz * vz + 2.0 * g * drop)) / g
    vz_hit = vz - g * t
    return Launch(
        x_m=target_x_m - vx * t,
        z_m=surface_z_m + height_m,
        vx_m_s=vx,
        vz_m_s=vz,
        flight_time_s=t,
        impact_speed_m_s=math.hypot(vx, vz_hit),
        impact_angle_deg=math.degrees(math.atan2(-vz_hit, vx)),
    )
