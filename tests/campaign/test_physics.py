"""Contact mechanics against independent derivations: an integrated collision, Hertz, ballistics."""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from analysis.dumps import read_dump
from analysis.files import DUMP_FULL, DUMP_INCIDENT, STATEPOINT, STDOUT
from campaign import physics
from campaign.derive import derive_numerics, diameter_range_m, numerics_problems, steps_for
from campaign.plan import make_plan
from campaign.process import run_liggghts
from campaign.render import base_context, environment
from campaign.spec import load_sweep

from ..conftest import SWEEPS

PAIR = physics.Pair(1.25e-4, 1.0e-4, 2650.0)


def _collide(kn, meff, gamma_n, v0, dt):
    """Velocity-Verlet integration of a damped linear spring hit at v0; returns (t_c, e, max overlap)."""
    x, v, t, xmax = 0.0, v0, 0.0, 0.0
    a = -(kn * x + gamma_n * v) / meff
    while True:
        x += v * dt + 0.5 * a * dt * dt
        v_half = v + 0.5 * a * dt
        a_new = -(kn * x + gamma_n * v_half) / meff
        v = v_half + 0.5 * a_new * dt
        a = a_new
        t += dt
        xmax = max(xmax, x)
        if x <= 0:
            return t, -v / v0, xmax


@pytest.mark.parametrize("restitution", [0.5, 0.9])
def test_contact_time_and_restitution_match_an_integrated_collision(restitution):
    youngs, nu, vc = 2e8, 0.3, 5.0
    kn = physics.hooke_kn_n_m(PAIR, youngs, nu, vc)
    ln_e = math.log(restitution)
    gamma_n = math.sqrt(4 * PAIR.meff_kg * kn * ln_e**2 / (ln_e**2 + math.pi**2))
    t_c = physics.contact_time_s(PAIR, youngs, nu, vc, restitution)
    t_num, e_num, _ = _collide(kn, PAIR.meff_kg, gamma_n, 1.0, t_c / 2000)
    assert t_num == pytest.approx(t_c, rel=2e-3)
    assert e_num == pytest.approx(restitution, rel=2e-3)


def test_hooke_spring_gives_the_hertz_overlap_at_the_characteristic_velocity():
    youngs, nu, v = 7e10, 0.3, 5.0
    yeff = youngs / (2 * (1 - nu**2))
    hertz = (15 * PAIR.meff_kg * v**2 / (16 * math.sqrt(PAIR.reff_m) * yeff)) ** 0.4
    assert physics.max_overlap_m(PAIR, youngs, nu, v, v) == pytest.approx(hertz, rel=1e-12)
    kn = physics.hooke_kn_n_m(PAIR, youngs, nu, v)
    _, _, xmax = _collide(kn, PAIR.meff_kg, 0.0, v, 1e-10)
    assert xmax == pytest.approx(hertz, rel=1e-4)


def test_stiffness_for_a_target_overlap_inverts_the_overlap():
    youngs = physics.youngs_for_max_overlap_pa(PAIR, 0.3, 7.0, 7.0, 1.25e-5)
    assert physics.max_overlap_m(PAIR, youngs, 0.3, 7.0, 7.0) == pytest.approx(1.25e-5, rel=1e-10)


def test_ballistic_launch_lands_on_the_target():
    launch = physics.ballistic_launch(0.012, 0.003, 0.0025, 1.25e-4, 1.0, 11.5)
    t = np.linspace(0, launch.flight_time_s, 2001)
    x = launch.x_m + launch.vx_m_s * t
    z = launch.z_m + launch.vz_m_s * t - 0.5 * physics.G_M_S2 * t**2
    assert x[-1] == pytest.approx(0.012, abs=1e-12)
    assert z[-1] - 1.25e-4 == pytest.approx(0.003, abs=1e-12)
    vz_hit = launch.vz_m_s - physics.G_M_S2 * launch.flight_time_s
    assert launch.impact_speed_m_s == pytest.approx(math.hypot(launch.vx_m_s, vz_hit))
    assert launch.impact_angle_deg > 11.5  # gravity steepens a slow grain's path


def test_paper_sweep_numerics():
    plan = make_plan(load_sweep(SWEEPS / "dun2022.yaml"))
    num = derive_numerics(plan.impacts[0].point)
    assert num.max_overlap_fraction == pytest.approx(0.1, rel=1e-9)
    assert num.timestep_s == pytest.approx(0.2 * num.contact_time_min_s)
    assert not num.hard_particles and 5e6 < num.youngs_modulus_pa < 7e10


def test_paper_stiffness_needs_hard_particles():
    plan = make_plan(load_sweep(SWEEPS / "dun2022.yaml"))
    point = {s: dict(b) for s, b in plan.impacts[0].point.items()}
    point["numerics"]["stiffness_policy"] = "paper"
    num = derive_numerics(point)
    assert num.youngs_modulus_pa == 7e10 and num.hard_particles
    # the smallest pair's contact at 70 GPa lasts ~3e-7 s: dt ~ 3e-8 s at t_c/10
    assert 2e-8 < num.timestep_s * 0.1 / num.timestep_fraction < 5e-8


def test_timestep_limit():
    plan = make_plan(load_sweep(SWEEPS / "smoke.yaml"))
    point = {s: dict(b) for s, b in plan.impacts[0].point.items()}
    point["numerics"]["timestep_fraction"] = 0.25
    assert numerics_problems(point) == []
    point["numerics"]["timestep_fraction"] = 0.26
    (problem,) = numerics_problems(point)
    assert problem.startswith("numerics.timestep_fraction: 0.26")


def test_a_low_restitution_needs_the_shorter_step_its_tangential_dashpot_allows():
    from campaign.derive import bed_step_problems

    plan = make_plan(load_sweep(SWEEPS / "smoke.yaml"))
    point = {s: dict(b) for s, b in plan.impacts[0].point.items()}
    point["numerics"]["timestep_fraction"] = 0.2
    point["material"]["restitution_coefficient"] = 0.9
    assert numerics_problems(point) == []
    point["material"]["restitution_coefficient"] = 0.6
    (problem,) = numerics_problems(point)
    assert problem.startswith("numerics.timestep_fraction: 0.2 of t_c is too long at material.restitution_coefficient 0.6")
    assert "<= 0.1" in problem
    point["numerics"]["timestep_fraction"] = 0.1
    assert numerics_problems(point) == []
    point["numerics"]["timestep_fraction"] = 0.2
    point["material"]["tangential_damping"] = "off"  # no tangential dashpot, nothing to narrow the step
    assert numerics_problems(point) == []
    bed = {s: dict(b) if isinstance(b, dict) else b for s, b in plan.beds[-1].point.items()}
    bed["material"]["restitution_coefficient"] = 0.6
    bed["bed"]["relax_timestep_fraction"] = 0.2
    assert any(p.startswith("bed.relax_timestep_fraction: 0.2") for p in bed_step_problems(bed, relaxed=True))
    bed["bed"]["relax_timestep_fraction"] = 0.1
    assert not any("too long at" in p for p in bed_step_problems(bed, relaxed=True))


def test_negative_smallest_grain_is_refused():
    plan = make_plan(load_sweep(SWEEPS / "smoke.yaml"))
    point = {s: dict(b) for s, b in plan.impacts[0].point.items()}
    point["grains"] = dict(point["grains"], diameter_std_m=2e-4, truncation_sigma=2.0)
    assert numerics_problems(point)[0].startswith("grains.truncation_sigma")


# -------------------- folded in from tests/test_mutants_physics.py (before the tests mirrored the packages)
# campaign.physics where the mutation run found it unchecked: the Rayleigh time against the Rayleigh wave.


def _rayleigh_speed_ratio(poisson: float) -> float:
    """v_R / v_S from the Rayleigh equation xi^6 - 8 xi^4 + (24 - 16 k) xi^2 - 16 (1 - k) = 0, k = (v_S/v_P)^2."""
    k = (1.0 - 2.0 * poisson) / (2.0 * (1.0 - poisson))
    return brentq(lambda xi: xi**6 - 8 * xi**4 + (24 - 16 * k) * xi**2 - 16 * (1 - k), 0.5, 0.999)


@pytest.mark.parametrize("poisson", [0.0, 0.15, 0.25, 0.3, 0.45])
def test_rayleigh_time_is_half_a_circumference_at_the_rayleigh_wave_speed(poisson):
    """T_R = pi R / v_R with v_S = sqrt(G/rho), G = E/(2(1+nu)); LIGGGHTS' linear fit of v_R/v_S is within 0.5%."""
    radius, rho, youngs = 1.0e-4, 2650.0, 7.0e10
    shear = youngs / (2.0 * (1.0 + poisson))
    v_r = _rayleigh_speed_ratio(poisson) * math.sqrt(shear / rho)
    assert physics.rayleigh_time_s(radius, rho, youngs, poisson) == pytest.approx(math.pi * radius / v_r, rel=5e-3)


def test_rayleigh_time_scales_with_radius_density_and_stiffness():
    base = physics.rayleigh_time_s(1.0e-4, 2650.0, 7.0e10, 0.3)
    assert physics.rayleigh_time_s(2.0e-4, 2650.0, 7.0e10, 0.3) == pytest.approx(2 * base, rel=1e-12)
    assert physics.rayleigh_time_s(1.0e-4, 4 * 2650.0, 7.0e10, 0.3) == pytest.approx(2 * base, rel=1e-12)
    assert physics.rayleigh_time_s(1.0e-4, 2650.0, 4 * 7.0e10, 0.3) == pytest.approx(base / 2, rel=1e-12)


# -------------------- folded in from tests/test_binary_physics.py (before the tests mirrored the packages)
# Physics checked on the real binary, against the closed forms the tool relies on: small, fast scenes.
#
# Each test catches a wrong answer that every other test would let through: a rendered contact block,
# stiffness formula or time-step rule that disagrees with what LIGGGHTS computes (two-grain collisions at
# the dun2022 sweep's own numerics), a launch or a gravity that bends the incident grain's flight
# (the smoke campaign's dumps against the drag-free parabola), and liquid bridges that do not hold the
# grains back (the same smoke impacts, dry against wet). Where a physical value is known the assertion is
# two-sided: equal to the closed form within the error the numerics promise.


# --- two-grain head-on collisions at the dun2022 numerics -------------------------------------------

COLLISION_DECK = """{% include "partials/header.j2" %}
region box block 0.0 {{ box.length_m | num }} {{ -box.half_width_m }} {{ box.half_width_m | num }} 0.0 {{ box.height_m | num }} units box
create_box 1 box
{% include "partials/contact.j2" %}
create_atoms 1 single {{ xa_m | num }} 0.0 {{ box.z_m | num }} units box
create_atoms 1 single {{ xb_m | num }} 0.0 {{ box.z_m | num }} units box
set atom 1 diameter {{ da_m | num }} density {{ density_kg_m3 | num }} vx {{ speed_m_s | num }}
set atom 2 diameter {{ db_m | num }} density {{ density_kg_m3 | num }} vx {{ -speed_m_s }}
unfix gravi
fix integr all nve/sphere
variable s equal step
variable xa equal x[1]
variable xb equal x[2]
variable va equal vx[1]
variable vb equal vx[2]
fix track all print 1 "${s} ${xa} ${xb} ${va} ${vb}" file track.txt screen no
thermo_style custom step atoms
thermo {{ steps }}
run {{ steps }}
"""
"""templates/collision.in.j2 (the deck `make bench` measures restitution with) with every step's
positions and velocities printed: the same header and contact partials as every bed and impact deck,
so the hooke block and the time step under test are the ones the campaign renders."""

APPROACH_SPEEDS_M_S = (0.5, 0.5165, 0.533)
"""Each grain's speed towards the other: the contact onset falls at other phases within a step
(relative speed 1.1% apart per 0.0055 m/s, as in make bench), so the worst phase is sampled."""

RESTITUTION_TOL = physics.RESTITUTION_TOLERANCE_AT_TENTH
"""What dt = t_c/10 promises for e over every onset phase; the same relative error bounds t_c."""


@pytest.fixture(scope="module")
def dun2022_point() -> dict:
    """A dun2022 impact point (its stiffness policy, characteristic velocity and time-step rule) at
    dt = t_c/10, where the tolerance was measured; the campaign's own fraction is costed by the study."""
    point = make_plan(load_sweep(SWEEPS / "dun2022.yaml")).impacts[0].point
    return {**point, "numerics": {**point["numerics"], "timestep_fraction": 0.1}}


@dataclass(frozen=True)
class Collision:
    approach_speed_m_s: float
    restitution: float
    contact_time_s: float
    """First touch to separation, each found sub-step from the free flight on its side."""
    steps_in_contact: int
    """Steps at which the grains overlap."""
    momentum_change_rel: float
    timestep_s: float


def collide(workdir: Path, point: dict, d_a_m: float, d_b_m: float, speed_m_s: float) -> Collision:
    """One head-on collision of grains of these diameters, each moving at speed_m_s towards the other."""
    num = derive_numerics(point)
    m, rho_kg_m3 = point["material"], point["grains"]["density_kg_m3"]
    pair = physics.Pair(d_a_m / 2, d_b_m / 2, rho_kg_m3)
    t_c_s = physics.contact_time_s(pair, num.youngs_modulus_pa, m["poissons_ratio"],
                                   num.characteristic_velocity_m_s, m["restitution_coefficient"])
    contact_m = (d_a_m + d_b_m) / 2
    gap_m = 0.2 * contact_m
    length_m = 20 * d_b_m
    ctx = base_context(point, num, "binary-physics")
    ctx["capillary"] = None
    ctx.update(box={"length_m": length_m, "half_width_m": d_b_m, "height_m": 10 * d_b_m, "z_m": 5 * d_b_m},
               xa_m=length_m / 2 - contact_m / 2 - gap_m / 2, xb_m=length_m / 2 + contact_m / 2 + gap_m / 2,
               da_m=d_a_m, db_m=d_b_m, density_kg_m3=rho_kg_m3, speed_m_s=speed_m_s,
               steps=steps_for(gap_m / (2 * speed_m_s) + 3 * t_c_s, num.timestep_s))
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.collision").write_text(environment().from_string(COLLISION_DECK).render(**ctx))
    result = run_liggghts(workdir, "in.collision")
    assert result.error is None, result.error
    step, xa_m, xb_m, va_m_s, vb_m_s = np.loadtxt(workdir / "track.txt", comments="#").T
    t_s = step * num.timestep_s
    separation_m = xb_m - xa_m
    touching = separation_m < contact_m
    assert touching.any() and not touching[0] and not touching[-1], "no complete collision in the run"
    k_on = int(np.argmax(touching))
    k_off = k_on + int(np.argmax(~touching[k_on:]))
    u_in_m_s, u_out_m_s = vb_m_s[0] - va_m_s[0], vb_m_s[-1] - va_m_s[-1]
    # before the first touch and after the last the grains fly free: the touch and the separation lie
    # on those straight lines, so both are found to a fraction of a step
    t_on_s = t_s[k_on - 1] + (separation_m[k_on - 1] - contact_m) / -u_in_m_s
    t_off_s = t_s[k_off] - (separation_m[k_off] - contact_m) / u_out_m_s
    ma_kg, mb_kg = physics.sphere_mass_kg(d_a_m, rho_kg_m3), physics.sphere_mass_kg(d_b_m, rho_kg_m3)
    p_in, p_out = ma_kg * va_m_s[0] + mb_kg * vb_m_s[0], ma_kg * va_m_s[-1] + mb_kg * vb_m_s[-1]
    return Collision(approach_speed_m_s=-u_in_m_s, restitution=u_out_m_s / -u_in_m_s,
                     contact_time_s=t_off_s - t_on_s, steps_in_contact=k_off - k_on,
                     momentum_change_rel=abs(p_out - p_in) / (ma_kg * speed_m_s + mb_kg * speed_m_s),
                     timestep_s=num.timestep_s)


def predicted_contact_time_s(point: dict, d_a_m: float, d_b_m: float) -> float:
    num, m = derive_numerics(point), point["material"]
    pair = physics.Pair(d_a_m / 2, d_b_m / 2, point["grains"]["density_kg_m3"])
    return physics.contact_time_s(pair, num.youngs_modulus_pa, m["poissons_ratio"],
                                  num.characteristic_velocity_m_s, m["restitution_coefficient"])


def pair_diameters_m(point: dict, which: str) -> tuple[float, float]:
    dmin_m, dmax_m = diameter_range_m(point["grains"])
    dmean_m = point["grains"]["diameter_mean_m"]
    return {"mean pair": (dmean_m, dmean_m), "extreme pair": (dmin_m, dmax_m),
            "smallest pair": (dmin_m, dmin_m)}[which]


@pytest.fixture(scope="module", params=["mean pair", "extreme pair"])
def collisions(request, dun2022_point, tmp_path_factory) -> tuple[str, tuple[float, float], list[Collision]]:
    """The pair's head-on collisions at each approach speed (onset phase) on the binary."""
    d_m = pair_diameters_m(dun2022_point, request.param)
    root = tmp_path_factory.mktemp(request.param.replace(" ", "_"))
    runs = [collide(root / f"v{k}", dun2022_point, *d_m, v) for k, v in enumerate(APPROACH_SPEEDS_M_S)]
    return request.param, d_m, runs


@pytest.mark.liggghts
def test_head_on_restitution_is_the_set_one(collisions, dun2022_point):
    # catches a rendered coefficientRestitution / damping that is not the sweep's e, and a time step
    # too coarse for the contact (the error grows with dt: 0.882-0.918 at t_c/10, make bench)
    label, _, runs = collisions
    e_set = dun2022_point["material"]["restitution_coefficient"]
    for c in runs:
        assert c.restitution == pytest.approx(e_set, rel=RESTITUTION_TOL), (label, c)
        # equal and opposite contact forces on the masses the tool computes (a wrong density or
        # diameter in one grain would break this)
        assert c.momentum_change_rel < 1e-9, (label, c)


@pytest.mark.liggghts
def test_head_on_contact_time_is_the_spring_dashpot_one(collisions, dun2022_point):
    # catches a stiffness (the rendered hooke block, or physics.hooke_kn_n_m) that is not what LIGGGHTS
    # computes: a factor 2 in kn changes t_c by sqrt(2), 41%, against a tolerance of about 3%
    label, d_m, runs = collisions
    t_c_s = predicted_contact_time_s(dun2022_point, *d_m)
    for c in runs:
        dt_s = c.timestep_s
        # the touch and the separation found to a fraction of a step (measured within 1% of t_c)
        assert c.contact_time_s == pytest.approx(t_c_s, rel=RESTITUTION_TOL), (label, c, t_c_s)
        # the steps at which the grains overlap: t_c within one step plus the same relative error
        assert abs(c.steps_in_contact * dt_s - t_c_s) <= dt_s + RESTITUTION_TOL * t_c_s, (label, c, t_c_s)
        # that bound is under half of what a factor 2 in kn would do (t_c x 1/sqrt(2): -29%)
        assert dt_s + RESTITUTION_TOL * t_c_s < 0.5 * (1 - 1 / math.sqrt(2)) * t_c_s


@pytest.mark.liggghts
def test_the_time_step_resolves_the_fastest_contact_in_ten_steps(dun2022_point, tmp_path):
    # catches a time-step rule that is not timestep_fraction of the fastest pair's contact as LIGGGHTS
    # makes it (a rule on the mean pair would give about 6 steps per contact of the smallest grains)
    num = derive_numerics(dun2022_point)
    d_m = pair_diameters_m(dun2022_point, "smallest pair")
    c = collide(tmp_path, dun2022_point, *d_m, APPROACH_SPEEDS_M_S[0])
    assert num.timestep_fraction == 0.1
    assert c.contact_time_s / num.timestep_s == pytest.approx(1 / num.timestep_fraction, rel=RESTITUTION_TOL)
    assert c.steps_in_contact in (9, 10, 11)
    assert c.restitution == pytest.approx(dun2022_point["material"]["restitution_coefficient"], rel=RESTITUTION_TOL)


# --- the smoke campaign: flight, impact, dry against wet --------------------------------------------

FLIGHT_TOL = 1e-3
"""Relative error of the dumped flight against the parabola: of the launch speed for velocities, of the
distance flown for positions (velocity Verlet integrates a constant force exactly; the dumps keep 10
digits)."""


@pytest.fixture
def smoke_ws(smoke_campaign) -> Path:
    """sweeps/smoke.yaml run once per session (conftest): 2 V_in x dry/wet on one bed."""
    return smoke_campaign[0]


@dataclass(frozen=True)
class Flight:
    """The incident grain's launch, its dumped samples, and when the closed-form parabola first touches
    a bed grain (the bed as it lies at t = 0, at rest until the impact)."""

    sp: dict
    launch_x_m: float
    launch_z_m: float
    track: pd.DataFrame
    touch_time_s: float
    interval_s: float

    @property
    def before_touch(self) -> pd.DataFrame:
        return self.track[self.track.time_s < self.touch_time_s]

    @property
    def after_touch(self) -> pd.DataFrame:
        return self.track[self.track.time_s >= self.touch_time_s]

    def free(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """x, z, vx, vz of the gravity-only flight from the launch state (x not wrapped)."""
        la = self.sp["derived"]["launch"]
        return (self.launch_x_m + la["vx_m_s"] * t_s,
                self.launch_z_m + la["vz_m_s"] * t_s - 0.5 * physics.G_M_S2 * t_s**2,
                np.full_like(t_s, la["vx_m_s"]), la["vz_m_s"] - physics.G_M_S2 * t_s)


def incident_flight(run_dir: Path) -> Flight:
    sp = json.loads((run_dir / STATEPOINT).read_text())
    dt_s, length_m, inc = sp["numerics"]["timestep_s"], sp["derived"]["bed_length_m"], sp["incident"]
    # the launch height is found by the deck on the bed it reads (surface + launch height), and printed
    launch_z_m = float(re.search(r"CAMPAIGN_LAUNCH surface_m \S+ launch_z_m (\S+)",
                                 (run_dir / STDOUT).read_text()).group(1))
    track = pd.concat([s.atoms.assign(time_s=s.timestep * dt_s) for s in read_dump(run_dir / DUMP_INCIDENT)],
                      ignore_index=True)
    interval_s = float(track.time_s.iloc[1] - track.time_s.iloc[0])
    bed = read_dump(run_dir / DUMP_FULL)[0].atoms
    bed = bed[bed.id != inc["id"]]
    flight = Flight(sp, inc["x_m"], launch_z_m, track, math.nan, interval_s)

    def gap_m(t_s: np.ndarray) -> np.ndarray:
        """Distance from the parabola's grain to the nearest bed grain's surface, x periodic."""
        x_m, z_m, _, _ = flight.free(np.atleast_1d(t_s))
        dx = x_m[:, None] - bed.x.to_numpy()[None, :]
        dx -= length_m * np.round(dx / length_m)
        dz = z_m[:, None] - bed.z.to_numpy()[None, :]
        return (np.hypot(dx, dz) - inc["diameter_m"] / 2 - bed.radius.to_numpy()[None, :]).min(axis=1)

    # the contact lasts less than a dump interval, so no sample need show an overlap: find the touch on
    # the closed form instead, on a grid 1/50 of a sample, then by bisection
    grid_s = np.arange(0.0, track.time_s.iloc[-1], interval_s / 50)
    touching = gap_m(grid_s) <= 0
    assert touching.any(), "the closed-form flight never reaches the bed"
    lo_s, hi_s = grid_s[int(np.argmax(touching)) - 1], grid_s[int(np.argmax(touching))]
    for _ in range(50):
        mid_s = 0.5 * (lo_s + hi_s)
        lo_s, hi_s = (lo_s, mid_s) if gap_m(mid_s)[0] <= 0 else (mid_s, hi_s)
    return Flight(sp, inc["x_m"], launch_z_m, track, float(hi_s), interval_s)


@pytest.mark.liggghts
def test_incident_grain_flies_the_gravity_parabola_until_it_touches_the_bed(smoke_ws):
    # catches a launch rendered wrong (angle, speed, height, x), a gravity in the deck other than the
    # analysis' g, and a dump time axis (timestep_s, reset_timestep) that is not the launch clock
    for run_dir in sorted((smoke_ws / "impacts").iterdir()):
        f = incident_flight(run_dir)
        launch, inc = f.sp["derived"]["launch"], f.sp["incident"]
        length_m, v_in_m_s = f.sp["derived"]["bed_length_m"], inc["speed_m_s"]
        assert math.hypot(launch["vx_m_s"], launch["vz_m_s"]) == pytest.approx(v_in_m_s, rel=1e-12)
        assert math.degrees(math.atan2(-launch["vz_m_s"], launch["vx_m_s"])) == pytest.approx(inc["angle_deg"])
        free = f.before_touch
        assert len(free) >= 3 and free.time_s.iloc[0] == 0.0, run_dir.name
        assert free.time_s.iloc[-1] > f.touch_time_s - f.interval_s  # the last sample just before contact
        t_s = free.time_s.to_numpy()
        x_m, z_m, vx_m_s, vz_m_s = f.free(t_s)
        flown_m = np.hypot(x_m - f.launch_x_m, z_m - f.launch_z_m)
        dx_m = free.x.to_numpy() - x_m
        dx_m -= length_m * np.round(dx_m / length_m)  # the dump wraps x into the periodic bed
        position_error_m = np.hypot(dx_m, free.z.to_numpy() - z_m)
        velocity_error_m_s = np.hypot(free.vx.to_numpy() - vx_m_s, free.vz.to_numpy() - vz_m_s)
        assert position_error_m[0] <= 1e-9 * f.launch_z_m, run_dir.name  # the launch state as set
        assert (position_error_m[1:] <= FLIGHT_TOL * flown_m[1:]).all(), (run_dir.name, position_error_m / flown_m)
        assert (velocity_error_m_s <= FLIGHT_TOL * v_in_m_s).all(), (run_dir.name, velocity_error_m_s / v_in_m_s)
        # the bed is where the flight ends: after the touch the grain leaves the parabola
        after = f.after_touch
        _, _, vx_after_m_s, vz_after_m_s = f.free(after.time_s.to_numpy())
        assert np.hypot(after.vx - vx_after_m_s, after.vz - vz_after_m_s).max() > 0.1 * v_in_m_s, run_dir.name
        # and it touches where the launch was aimed: at the surface, to within a grain's passage
        d_mean_m = f.sp["point"]["grains"]["diameter_mean_m"]
        assert f.touch_time_s == pytest.approx(launch["flight_time_s"], abs=d_mean_m / v_in_m_s), run_dir.name


@pytest.mark.liggghts
def test_impact_speed_and_angle_are_the_closed_form_ones(smoke_ws):
    # catches an analysis that takes the impact sample late or early (a speed already changed by the
    # bed, or one from high in the flight), or a table column that is not what splash.py measured
    runs = pd.read_csv(smoke_ws / "tables" / "runs.csv").set_index("run_id")
    assert len(runs) == 4
    for run_id, row in runs.iterrows():
        f = incident_flight(smoke_ws / "impacts" / run_id)
        launch, point = f.sp["derived"]["launch"], f.sp["point"]
        num = derive_numerics(point)
        # the longest contact the incident grain can have: with the largest bed grain
        t_c_max_s = predicted_contact_time_s(point, point["impact"]["incident_diameter_m"], num.diameter_max_m)
        # contact is noticed at the first sample after the touch, or the next if it had only just begun
        first_after_s = float(f.after_touch.time_s.iloc[0])
        assert f.touch_time_s < row.impact_time_s, run_id
        assert row.impact_time_s == pytest.approx(first_after_s, abs=1e-12) or (
            first_after_s - f.touch_time_s < t_c_max_s
            and row.impact_time_s == pytest.approx(first_after_s + f.interval_s, abs=1e-12)), run_id
        t_before_s = row.impact_time_s - f.interval_s  # the impact velocity is the sample before it
        vz_m_s = launch["vz_m_s"] - physics.G_M_S2 * t_before_s
        assert row.impact_speed_m_s == pytest.approx(math.hypot(launch["vx_m_s"], vz_m_s), rel=FLIGHT_TOL)
        assert row.impact_angle_deg == pytest.approx(math.degrees(math.atan2(-vz_m_s, launch["vx_m_s"])),
                                                     rel=FLIGHT_TOL)
        # so within two samples' fall of the closed-form speed at the surface, and above V_in
        speed_gain_per_sample_m_s = physics.G_M_S2 * f.interval_s
        assert row.impact_speed_m_s == pytest.approx(launch["impact_speed_m_s"], abs=2 * speed_gain_per_sample_m_s)
        assert row.impact_speed_m_s > row.incident_velocity


@pytest.mark.liggghts
def test_wet_impacts_eject_fewer_grains_than_dry_on_the_same_bed_and_points(smoke_ws):
    # catches liquid bridges that do not act in the impact (capillary block not rendered, bridges that
    # never form, a moisture mapped to no liquid), which leave N_ej at its dry value
    runs = pd.read_csv(smoke_ws / "tables" / "runs.csv")
    ejecta = pd.read_csv(smoke_ws / "tables" / "ejecta.csv")
    counted = ejecta[ejecta.ejected.astype(bool)].groupby("run_id").size()
    assert (runs.set_index("run_id").n_ej == counted.reindex(runs.run_id, fill_value=0)).all()
    dry = runs[runs.moisture == 0].set_index(["incident_velocity", "repeat"])
    wet = runs[runs.moisture > 0].set_index(["incident_velocity", "repeat"])
    assert len(dry) == len(wet) == 2 and sorted(dry.index) == sorted(wet.index)
    for key in dry.index:
        sp_dry = json.loads((smoke_ws / "impacts" / dry.loc[key, "run_id"] / STATEPOINT).read_text())
        sp_wet = json.loads((smoke_ws / "impacts" / wet.loc[key, "run_id"] / STATEPOINT).read_text())
        # a pair: the same impact point, and the wet bed is the dry packing wetted
        assert sp_wet["derived"]["target_x_m"] == sp_dry["derived"]["target_x_m"]
        assert sp_wet["derived"]["launch"] == sp_dry["derived"]["launch"]
        wet_bed = json.loads((smoke_ws / "beds" / sp_wet["bed_id"] / STATEPOINT).read_text())
        assert wet_bed["parent_bed_id"] == sp_dry["bed_id"]
        assert sp_wet["capillary"]["bond_number"] > 1 and sp_dry["capillary"] is None
    n_ej_dry, n_ej_wet = int(dry.n_ej.sum()), int(wet.n_ej.sum())
    assert n_ej_wet < n_ej_dry, (f"wet impacts ejected {n_ej_wet} grains, dry {n_ej_dry}: the bridges did not "
                                 "hold the bed together")
