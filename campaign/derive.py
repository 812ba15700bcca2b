"""Numbers a run needs that follow from its settings: simulated stiffness, time step, size range.

They are derived, not hashed: the run id sees the settings, the run record sees these as well, so a
reader can check which E and time step a run really used. `numerics_problems` is the pre-flight check
that refuses a time step above the stable limit before anything runs, and a step count (of a run, a
dump interval) that LIGGGHTS cannot take; `bed_step_problems` checks the bed decks' step counts.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from . import contact_law, physics
from .bedgen import loose_packing_height_m
from .settings import Point, PointLike, as_point, as_section

MAX_RUN_STEPS = 2**31 - 1
"""The most steps LIGGGHTS 3.8.0 takes in one number of steps. `run N` refuses N > MAXSMALLINT and
`run N upto` a gap N - step > MAXSMALLINT ("Invalid run command N value", src/run.cpp), MAXSMALLINT
being INT_MAX = 2^31 - 1 in every build (src/lmptype.h); a dump's or thermo's interval and a `variable
loop` count are C ints read by Force::inumeric with atoi (src/force.cpp, output.cpp, variable.cpp), so
a larger one is silently wrong rather than refused. Every such number a deck holds is checked against
this before anything runs."""

MAX_DECK_STEP = 2**63 - 1
"""The largest step a deck's step counter may reach: MAXBIGINT, INT64_MAX ("Too many timesteps",
src/run.cpp). A bed deck never resets its counter, so its runs add up: up to settle_max_time_s of
checks in each of its cooling loops."""


@dataclass(frozen=True)
class DerivedNumerics:
    """What the stiffness policy and time-step rule resolve to for one point."""

    youngs_modulus_pa: float
    hard_particles: bool
    characteristic_velocity_m_s: float
    diameter_min_m: float
    diameter_max_m: float
    contact_time_min_s: float
    timestep_s: float
    timestep_fraction: float
    max_overlap_fraction: float
    rayleigh_time_min_s: float
    skin_m: float
    contact_law: str = "hooke"
    kn_mean_pair_n_m: float = math.nan
    paper_kn_fraction: float | None = None
    spring: dict[str, float] | None = None
    pair_error: dict[str, float] | None = None

    def as_record(self) -> dict[str, Any]:
        return asdict(self)


def geometry(point: PointLike) -> str:
    """monolayer (spheres in a plane) or disks (2D, unit thickness): what a grain's mass means."""
    return as_point(point).shortcuts.geometry


def diameter_range_m(grains: Any) -> tuple[float, float]:
    """The smallest and largest grain diameter, m (grains: the typed section or its dict)."""
    g = as_section("grains", grains)
    k = g.truncation_sigma
    return g.diameter_mean_m - k * g.diameter_std_m, g.diameter_mean_m + k * g.diameter_std_m


def grain_pair(point: Point, d1_m: float, d2_m: float) -> physics.Pair:
    """Two of the point's grains of these diameters, in its geometry."""
    return physics.Pair(d1_m / 2, d2_m / 2, point.grains.density_kg_m3, point.shortcuts.geometry)


def _mean_pair(point: Point) -> physics.Pair:
    """The reference collision of the stiffness policy: two mean grains.

    It must not depend on impact settings: a bed and every impact on it share one stiffness.
    """
    return grain_pair(point, point.grains.diameter_mean_m, point.grains.diameter_mean_m)


def simulated_youngs_pa(point: PointLike) -> float:
    point = as_point(point)
    n, m = point.numerics, point.material
    if n.stiffness_policy == "paper":
        return m.youngs_modulus_pa
    if n.stiffness_policy == "reduced":
        return n.reduced_youngs_modulus_pa
    vc = n.characteristic_velocity_m_s
    target = n.max_overlap_fraction * point.grains.diameter_mean_m
    youngs = physics.youngs_for_max_overlap_pa(_mean_pair(point), m.poissons_ratio, vc, vc, target, n.contact_law)
    # never stiffer than the physical material, never below what LIGGGHTS' youngsModulus accepts (the
    # linear law's hooke/stiffness takes its spring without one)
    floor = physics.LIGGGHTS_MIN_YOUNGS_PA if n.contact_law == "hooke" else 0.0
    return float(min(m.youngs_modulus_pa, max(youngs, floor)))


def base_bed_characteristic_velocity_m_s(point: PointLike) -> float:
    """The characteristic velocity of the base bed's spring: bed.settle_characteristic_velocity_m_s, else
    the impact's."""
    point = as_point(point)
    own = point.bed.settle_characteristic_velocity_m_s
    return point.numerics.characteristic_velocity_m_s if own is None else own


BED_SKIN_DIAMETERS = 0.2
"""Neighbour skin of every bed-preparation run, in <d>: grains settle slowly, so the skin only sets
the cost, and one fixed value lets impacts that differ in their own skin share beds."""


def timestep_fraction(point: PointLike, relaxed: bool = False) -> float:
    """An impact's own time-step fraction; a bed point has none and uses bed.settle_timestep_fraction
    (bed.relax_timestep_fraction, where set, for a bed relaxed from a parent), so impacts that differ only
    in their time step share one bed."""
    point = as_point(point)
    if not point.is_bed:
        return point.numerics.timestep_fraction
    relax_frac = point.bed.relax_timestep_fraction if relaxed else None
    return point.bed.settle_timestep_fraction if relax_frac is None else relax_frac


def smallest_diameter_m(point: Point) -> float:
    """The smallest grain a run holds: the bed's smallest, or a smaller incident grain (a bed point has
    no incident grain)."""
    dmin, _ = diameter_range_m(point.grains)
    return dmin if point.is_bed else min(dmin, point.impact.incident_diameter_m)


def smallest_contact_time_s(point: PointLike, youngs_pa: float) -> float:
    """Contact time of the fastest pair a run holds at this E: the smallest grains (and a smaller
    incident grain, for an impact)."""
    point = as_point(point)
    m = point.material
    dmin, _ = diameter_range_m(point.grains)
    pairs = [grain_pair(point, dmin, dmin), grain_pair(point, smallest_diameter_m(point), dmin)]
    vc = point.numerics.characteristic_velocity_m_s
    law = point.numerics.contact_law
    return min(physics.contact_time_s(p, youngs_pa, m.poissons_ratio, vc, m.restitution_coefficient, law)
               for p in pairs)


def derive_numerics(point: PointLike, relaxed: bool = False) -> DerivedNumerics:
    """The stiffness, time step and skin a run of this point uses; `relaxed`: a bed made from a parent bed."""
    point = as_point(point)
    g, m, n = point.grains, point.material, point.numerics
    dmin, dmax = diameter_range_m(g)
    youngs = simulated_youngs_pa(point)
    vc = n.characteristic_velocity_m_s
    smallest = smallest_diameter_m(point)
    t_c = smallest_contact_time_s(point, youngs)
    frac = timestep_fraction(point, relaxed)
    overlap = physics.max_overlap_m(_mean_pair(point), youngs, m.poissons_ratio, vc, vc, n.contact_law)
    skin_diameters = BED_SKIN_DIAMETERS if point.is_bed else n.neighbor_skin_diameters
    return DerivedNumerics(
        youngs_modulus_pa=youngs,
        hard_particles=youngs > physics.HARD_PARTICLES_ABOVE_PA,
        characteristic_velocity_m_s=vc,
        diameter_min_m=dmin,
        diameter_max_m=dmax,
        contact_time_min_s=t_c,
        timestep_s=frac * t_c,
        timestep_fraction=frac,
        max_overlap_fraction=overlap / g.diameter_mean_m,
        rayleigh_time_min_s=physics.rayleigh_time_s(smallest / 2, g.density_kg_m3, youngs, m.poissons_ratio),
        skin_m=skin_diameters * g.diameter_mean_m,
        **spring_record(point, youngs),
    )


def spring_record(point: Point, youngs_pa: float) -> dict[str, Any]:
    """The deck's normal spring of the mean pair, N/m, and on disks its fraction of the paper's
    (E min/sum x 1 m at the physical E); for the linear law also what hooke/stiffness is given and its
    error over the pairs of the size distribution (campaign/contact_law.py)."""
    n, m, g = point.numerics, point.material, point.grains
    mean = _mean_pair(point)
    kn = physics.normal_stiffness_n_m(mean, youngs_pa, m.poissons_ratio, n.characteristic_velocity_m_s,
                                      n.contact_law)
    out: dict[str, Any] = {"contact_law": n.contact_law, "kn_mean_pair_n_m": kn}
    if point.shortcuts.geometry == "disks":
        paper = contact_law.paper_pair_kn_n_m(mean.radius_a_m, mean.radius_b_m, m.youngs_modulus_pa)
        out["paper_kn_fraction"] = float(kn / paper)
    if n.contact_law == "linear_paper":
        out["spring"] = contact_law.linear_spring(youngs_pa, mean, m.restitution_coefficient, m.tangential_stiffness,
                                                  m.tangential_damping).as_record()
        sizes = contact_law.size_quantiles_m(g.diameter_mean_m, g.diameter_std_m, g.truncation_sigma)
        out["pair_error"] = contact_law.pair_error(sizes, g.density_kg_m3, youngs_pa, m.restitution_coefficient,
                                                   g.diameter_mean_m).as_record()
    return out


def numerics_problems(point: PointLike) -> list[str]:
    """Why an impact's point cannot be run, one line per reason; empty when it can."""
    point = as_point(point)
    problems = []
    dmin, _ = diameter_range_m(point.grains)
    if dmin <= 0:
        problems.append(
            "grains.truncation_sigma: mean - truncation_sigma * std must be > 0 "
            f"(it is {dmin:.3g} m); lower the spread or the truncation"
        )
        return problems
    frac = point.numerics.timestep_fraction
    if frac > physics.MAX_STABLE_TIMESTEP_FRACTION:
        t = derive_numerics(point)
        problems.append(
            f"numerics.timestep_fraction: {frac:g} of the smallest contact time "
            f"({t.contact_time_min_s:.3g} s) is above the stable limit "
            f"{physics.MAX_STABLE_TIMESTEP_FRACTION:g}: a packed bed's stiffest mode then grows "
            "each step and the bed heats up or explodes; use a value <= "
            f"{physics.MAX_STABLE_TIMESTEP_FRACTION:g} (0.1 keeps a binary collision's restitution "
            f"within {physics.RESTITUTION_TOLERANCE_AT_TENTH:.1%}, measured by make bench)"
        )
    problems += _damped_step_problems(point, "numerics.timestep_fraction", frac)
    if point.numerics.characteristic_velocity_m_s < 0.01:
        problems.append("numerics.characteristic_velocity_m_s: LIGGGHTS requires >= 0.01 m/s")
    problems += _geometry_problems(point)
    return problems


def _damped_step_problems(point: Point, field: str, fraction: float) -> list[str]:
    """A time step too long for hooke's tangential dashpot at a low restitution (physics.DAMPED_TIMESTEP_LIMIT)."""
    e = point.material.restitution_coefficient
    below, limit = physics.DAMPED_TIMESTEP_LIMIT
    if (e >= below or point.numerics.contact_law != "hooke" or point.material.tangential_damping == "off"
            or fraction <= limit):
        return []
    return [f"{field}: {fraction:g} of t_c is too long at material.restitution_coefficient {e:g}: below e = {below:g} "
            f"hooke's tangential dashpot makes a bed at rest jitter (measured at e 0.633 and 0.2); use a value <= "
            f"{limit:g}, or material.tangential_damping: off"]


MIN_DUMP_STEPS = 10
"""A dump written more often than every this many steps is refused: the output would cost more than
the physics it records."""

MAX_OVERLAP_AT_IMPACT = 0.25
"""Largest overlap, in <d>, that the tool accepts at a run's own V_in: beyond it the spring is too soft
for the contact to mean anything (grains pass through a quarter of each other)."""


def _settle_spring_problems(point: Point) -> list[str]:
    """A base bed's own spring (bed.settle_characteristic_velocity_m_s) must hold the drop's landings."""
    b, g = point.bed, point.grains
    v_settle = b.settle_characteristic_velocity_m_s
    if v_settle is None:
        return []
    if b.settle_youngs_modulus_pa is None:
        return ["bed.settle_characteristic_velocity_m_s: only a soft-settled bed has a spring of its own; set "
                "bed.settle_youngs_modulus_pa too, or null this (a bed dropped at the impact's E keeps its spring)"]
    landing = math.sqrt(2.0 * physics.G_M_S2 * loose_packing_height_m(point))
    dmin, _ = diameter_range_m(g)
    overlap = physics.max_overlap_m(grain_pair(point, dmin, dmin), b.settle_youngs_modulus_pa,
                                    point.material.poissons_ratio, v_settle, landing,
                                    point.numerics.contact_law) / g.diameter_mean_m
    if overlap > MAX_OVERLAP_AT_IMPACT:
        return [f"bed.settle_characteristic_velocity_m_s: {v_settle:g} m/s makes the base bed's spring so soft that "
                f"grains landing at {landing:.2g} m/s (a free fall from the loose packing's top) would overlap by "
                f"{overlap:.2f} <d> (more than {MAX_OVERLAP_AT_IMPACT:g}); raise it to at least the landing speed"]
    return []


DUMP_INTERVALS = ("full_dump_interval_s", "motion_dump_interval_s", "pair_dump_interval_s")
"""The output settings that are a dump's interval, s (pair_dump_interval_s may be None: no dump)."""


def _spring_problems(point: Point, num: DerivedNumerics) -> list[str]:
    """The simulated E within what LIGGGHTS takes, and the incident grain's spring stiff enough to mean
    something at its V_in."""
    imp, dmean = point.impact, point.grains.diameter_mean_m
    problems = _law_problems(point)
    if num.youngs_modulus_pa < physics.LIGGGHTS_MIN_YOUNGS_PA and num.contact_law == "hooke":
        problems.append(f"material.youngs_modulus_pa: the simulated E {num.youngs_modulus_pa:.3g} Pa is below "
                        f"LIGGGHTS' floor {physics.LIGGGHTS_MIN_YOUNGS_PA:g} Pa")
    overlap = physics.max_overlap_m(grain_pair(point, imp.incident_diameter_m, dmean), num.youngs_modulus_pa,
                                    point.material.poissons_ratio, num.characteristic_velocity_m_s,
                                    imp.incident_velocity_m_s, num.contact_law) / dmean
    if overlap > MAX_OVERLAP_AT_IMPACT:
        problems.append(
            f"numerics: at V_in = {imp.incident_velocity_m_s:g} m/s the incident grain would overlap a mean "
            f"grain by {overlap:.2f} <d> (more than {MAX_OVERLAP_AT_IMPACT:g}); raise the stiffness "
            "(max_overlap_fraction, reduced_youngs_modulus_pa) or characteristic_velocity_m_s")
    return problems


def _law_problems(point: Point) -> list[str]:
    """The paper's linear law is a spring per metre of thickness: it means something for disks only; and
    only its deck can be given a tangential dashpot of its own."""
    if point.numerics.contact_law == "linear_paper" and point.shortcuts.geometry != "disks":
        return ["numerics.contact_law: linear_paper is the paper's spring per metre of thickness of 2D disks; "
                f"use it with shortcuts.geometry: disks (this point is {point.shortcuts.geometry}), or "
                "contact_law: hooke"]
    if point.material.tangential_damping == "critical" and point.numerics.contact_law != "linear_paper":
        return ["material.tangential_damping: critical needs numerics.contact_law: linear_paper (LIGGGHTS hooke "
                "derives gamma_t from the restitution coefficient); with hooke use normal or off"]
    return []


def _sleep_problems(point: Point) -> list[str]:
    """The sleep settings that only grains falling asleep at all (sleep_after_impact_s) use."""
    sc = point.shortcuts
    return [f"shortcuts.{field}: only grains that fall asleep at all use it; set shortcuts.sleep_after_impact_s "
            "too, or null this" for field in ("sleep_again_every_s", "wet_sleep_after_impact_s", "wet_sleep_speed_m_s",
                                             "bury_sleepers_diameters")
            if getattr(sc, field) is not None and sc.sleep_after_impact_s is None]


def _fit_problems(point: Point, num: DerivedNumerics) -> list[str]:
    """The scene must fit: the incident grain above the bed and down before t_end, the impact window
    inside the bed, the bed two of its largest grains long and covered by its grains."""
    g, imp, b = point.grains, point.impact, point.bed
    dmean = g.diameter_mean_m
    problems = []
    if imp.launch_height_diameters * dmean <= imp.incident_diameter_m / 2 + num.diameter_max_m / 2:
        problems.append("impact.launch_height_diameters: the incident grain would start inside the bed's "
                        "top grains; launch it at least one grain above the surface")
    length = b.length_diameters * dmean
    if length < 2 * num.diameter_max_m:
        problems.append(f"bed.length_diameters: the bed ({length:.3g} m) is shorter than two of its largest grains")
    if (imp.target_window_diameters + point.analysis.surface_window_diameters) >= b.length_diameters:
        problems.append("impact.target_window_diameters: the impact points and their surface window must fit "
                        f"inside the bed ({b.length_diameters:g} <d>)")
    launch = physics.ballistic_launch(0.0, 0.0, imp.launch_height_diameters * dmean, imp.incident_diameter_m / 2,
                                      imp.incident_velocity_m_s, imp.incident_angle_deg)
    if imp.t_end_s <= launch.flight_time_s:
        problems.append(f"impact.t_end_s: {imp.t_end_s:g} s ends before the incident grain reaches the bed "
                        f"({launch.flight_time_s:.3g} s of flight)")
    if point.output.full_dump_interval_s > imp.t_end_s:
        problems.append("output.full_dump_interval_s: longer than impact.t_end_s; the last snapshot must be t_end")
    per_row = max(1, int(b.length_diameters * dmean // (dmean + g.diameter_std_m)))
    if g.count < per_row:
        problems.append(f"grains.count: {g.count} grains do not cover the bed floor once (a row of a bed "
                        f"{b.length_diameters:g} <d> long holds about {per_row}); give at least {per_row}")
    return problems


def _step_problems(point: Point, num: DerivedNumerics) -> list[str]:
    """Dumps and the cooling drag against the time step."""
    problems = []
    for name in DUMP_INTERVALS:
        interval = getattr(point.output, name)
        if interval is not None and interval < MIN_DUMP_STEPS * num.timestep_s:
            problems.append(f"output.{name}: {interval:g} s is under {MIN_DUMP_STEPS} time steps "
                            f"({MIN_DUMP_STEPS * num.timestep_s:.3g} s): writing the dump would cost more than "
                            "the physics; dump less often")
    if point.bed.cooling_time_s < 20 * num.timestep_s:
        problems.append(f"bed.cooling_time_s: {point.bed.cooling_time_s:g} s is under 20 time steps "
                        f"({20 * num.timestep_s:.3g} s): the explicit drag would overshoot")
    return problems


def _geometry_problems(point: Point) -> list[str]:
    """Settings that pass field by field but make a run that cannot work, said before anything runs."""
    num = derive_numerics(point)
    return (_spring_problems(point, num) + _settle_spring_problems(point) + _sleep_problems(point)
            + _fit_problems(point, num) + _step_problems(point, num) + _impact_step_problems(point, num))


def steps_for(duration_s: float, timestep_s: float) -> int:
    return max(1, math.ceil(duration_s / timestep_s - 1e-9))


def impact_steps(t_end_s: float, full_every: int, timestep_s: float) -> int:
    """The impact's last step: whole full-dump intervals (full_every steps), so the last snapshot is
    t_end (or just after it)."""
    return full_every * math.ceil(steps_for(t_end_s, timestep_s) / full_every)


def _count(n: float) -> str:
    return f"{n:.0f}" if n < 1e15 else f"{n:.3g}"


def _too_many(field: str, what: str, steps: float, limit: int = MAX_RUN_STEPS) -> str | None:
    """The message for a step count (a float: it may be past any int, or inf) above LIGGGHTS' limit."""
    if steps <= limit:
        return None
    source = ("INT_MAX, the largest number of steps LIGGGHTS 3.8.0 takes in `run`, a dump interval or a "
              "loop count (src/run.cpp, src/lmptype.h)" if limit == MAX_RUN_STEPS else
              "INT64_MAX, the largest step LIGGGHTS 3.8.0 counts to (MAXBIGINT, src/run.cpp)")
    return f"{field}: {what} is {_count(steps)} time steps, more than {limit} ({source})"


def _impact_step_problems(point: Point, num: DerivedNumerics) -> list[str]:
    """The impact deck's step counts: its `run ... upto` (t_end in whole full-dump intervals) and the
    intervals of its dumps and thermo output."""
    imp, out = point.impact, point.output
    dt = num.timestep_s
    problems = []
    for name in DUMP_INTERVALS:
        interval = getattr(out, name)
        if interval is not None and (line := _too_many(f"output.{name}", f"{interval:g} s at the time step "
                                                       f"{dt:.3g} s", interval / dt)):
            problems.append(line + "; dump more often")
    steps = imp.t_end_s / dt
    if not problems and steps <= 2 * MAX_RUN_STEPS:  # then the whole intervals can be counted exactly
        steps = impact_steps(imp.t_end_s, steps_for(out.full_dump_interval_s, dt), dt)
    if line := _too_many("impact.t_end_s", f"{imp.t_end_s:g} s at the time step {dt:.3g} s", steps):
        problems.append(line + "; shorten t_end_s or take a larger time step (numerics)")
    return problems


SETTLE_CHUNK_S = 1.0e-3
"""Simulated time between two checks of the settling criterion, s."""

STIFFNESS_STAGE_FACTOR = 10.0
"""Largest rise of E in one relaxation stage: the overlaps of a bed at rest under gravity hold elastic
energy that a sudden stiffening releases as motion (straight from 5e6 to 70e9 Pa, a bed's surface rose
0.7 mm); in steps of x10 each release is small and the drag takes it out."""


def stiffness_stages_pa(from_pa: float, to_pa: float) -> list[float]:
    """The intermediate stiffnesses from a parent bed's E to this bed's, geometric, each step <= x10."""
    if to_pa <= from_pa:
        return []
    n = math.ceil(math.log(to_pa / from_pa) / math.log(STIFFNESS_STAGE_FACTOR) - 1e-9)
    return [from_pa * (to_pa / from_pa) ** (k / n) for k in range(1, n)]


def stage_timesteps(point: PointLike, num: DerivedNumerics, parent_youngs_pa: float) -> list[tuple[float, float]]:
    """(E, time step) of each stiffness stage a bed relaxed from a parent at parent_youngs_pa goes through."""
    return [(youngs, num.timestep_fraction * smallest_contact_time_s(point, youngs))
            for youngs in stiffness_stages_pa(parent_youngs_pa, num.youngs_modulus_pa)]


def drop_time_s(point: PointLike) -> float:
    """The free drop's duration: bed.drop_time_factor free-fall times of the loose packing's top. The
    falling column's collisions delay its top rows, so the drop must outlast one free fall of the top
    from rest; grains still in flight when the cooling drag starts sink at their terminal velocity g*tau."""
    point = as_point(point)
    return point.bed.drop_time_factor * math.sqrt(2.0 * loose_packing_height_m(point) / physics.G_M_S2)


def bed_step_problems(point: PointLike, relaxed: bool, parent_point: PointLike | None = None) -> list[str]:
    """The bed deck's step counts against what LIGGGHTS takes (render.bed_context writes them): the free
    drop's `run` (a dropped bed), and in each cooling loop (the stiffness stages of a bed relaxed from a
    parent bed of parent_point, the cooling, the quiet check) the `run` between two checks and the
    `variable loop` count of checks within bed.settle_max_time_s; and what they add up to on the deck's
    step counter. Empty when a point's grains have no size range (numerics_problems says so)."""
    point = as_point(point)
    parent = None if parent_point is None else as_point(parent_point)
    if any(diameter_range_m(p.grains)[0] <= 0 for p in (point, parent) if p is not None):
        return []
    max_time_s = point.bed.settle_max_time_s
    num = derive_numerics(point, relaxed=relaxed)
    field = "relax_cooling_time_s" if relaxed else "cooling_time_s"
    cooling = getattr(point.bed, field)
    loops = [(num.timestep_s, min(SETTLE_CHUNK_S, cooling))] * 2
    if relaxed and parent is not None:
        parent_youngs_pa = derive_numerics(parent).youngs_modulus_pa
        loops = [(dt, cooling) for _, dt in stage_timesteps(point, num, parent_youngs_pa)] + loops
    problems: list[str | None] = []
    step_field = ("bed.relax_timestep_fraction" if relaxed and point.bed.relax_timestep_fraction is not None
                  else "bed.settle_timestep_fraction")
    problems += _damped_step_problems(point, step_field, num.timestep_fraction)
    total = 0.0
    if not relaxed:
        drop = drop_time_s(point)
        total = drop / num.timestep_s
        problems.append(_too_many("bed.drop_time_factor", f"the free drop ({drop:.3g} s at the time step "
                                  f"{num.timestep_s:.3g} s)", total))
    for dt, chunk in loops:
        chunk_steps, checks = chunk / dt, math.ceil(max_time_s / chunk)
        total += checks * math.ceil(chunk_steps)
        problems.append(_too_many(f"bed.{field}", f"a check of the settling every {chunk:g} s at the time step "
                                  f"{dt:.3g} s", chunk_steps))
        if checks > MAX_RUN_STEPS:
            problems.append(f"bed.settle_max_time_s: {max_time_s:g} s in checks every {chunk:g} s is a "
                            f"loop of {_count(checks)} checks, more than {MAX_RUN_STEPS} (INT_MAX: LIGGGHTS 3.8.0 "
                            "reads a `variable loop` count as a C int, src/variable.cpp); give a shorter time")
    problems.append(_too_many("bed.settle_max_time_s", f"the bed deck's step counter after {max_time_s:g} s "
                              "in each of its cooling loops", total, MAX_DECK_STEP))
    return list(dict.fromkeys(p for p in problems if p))


def relaxation_rest_speed_m_s(point: PointLike) -> float:
    """The speed below which a bed made from a parent bed is at rest, m/s: a wet bed's own
    (bed.wet_relax_velocity_m_s), else every relaxation's (bed.relax_velocity_m_s), else the dropped
    bed's (bed.settle_velocity_m_s)."""
    point = as_point(point)
    b = point.bed
    own = b.wet_relax_velocity_m_s if point.wet else None
    for speed in (own, b.relax_velocity_m_s):
        if speed is not None:
            return speed
    return b.settle_velocity_m_s


WET_SLEEP_FIELDS = {"sleep_after_impact_s": "wet_sleep_after_impact_s", "sleep_speed_m_s": "wet_sleep_speed_m_s"}
"""Each sleep setting and the field that overrides it on a wet bed."""


def sleep_settings(point: PointLike) -> dict[str, Any]:
    """The first look's time (s after the incident grain reaches the surface) and the speed at rest (m/s)
    this point's impact uses: a wet bed's own values where the sweep gives them (shortcuts.wet_sleep_*),
    else the shared ones. The time is None when no grain sleeps; both are None on a bed's point (no
    impact, so nothing to fall asleep after)."""
    point = as_point(point)
    if point.is_bed:
        return dict.fromkeys(WET_SLEEP_FIELDS)
    sc = point.shortcuts
    out = {}
    for field, wet_field in WET_SLEEP_FIELDS.items():
        own = getattr(sc, wet_field) if point.wet else None
        out[field] = getattr(sc, field) if own is None else own
    if sc.sleep_after_impact_s is None:
        out["sleep_after_impact_s"] = None
    return out
