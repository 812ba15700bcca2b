"""The cohesion taken apart: the viscosity scaled with the surface tension (a constant capillary number),
bridges without viscosity, min_separation_ratio down to 0.01 and the time step its drag needs."""

from __future__ import annotations

import copy
import math

import pytest

from campaign.executors.base import preflight
from campaign.liquid import capillary_block
from campaign.lubrication import (
    TANGENTIAL_MASS_SHARE,
    VISCOUS_STEP_LIMIT,
    drag_coefficients_kg_s,
    smallest_stable_ratio,
    stable_timestep_s,
    viscous_timestep_problems,
)
from campaign.plan import make_plan
from campaign.spec import SpecError, load_sweep, parse_sweep
from campaign.sweepfile import read_sweep_file

from ..conftest import SWEEPS


def _smoke(**liquid):
    data = read_sweep_file(SWEEPS / "smoke.yaml")
    data["liquid"] = {"moisture": [0, 0.03], **liquid}
    return data


def _wet_points(data):
    return [r.point for r in make_plan(parse_sweep(data)).impacts if r.point["liquid"]["moisture"] > 0]


def test_with_surface_tension_keeps_the_capillary_number_and_none_keeps_the_viscosity():
    scaled = _smoke(cohesion="bond_number", target_bond_number=[0.1, 10], viscosity_scaling="with_surface_tension")
    kept = _smoke(cohesion="bond_number", target_bond_number=[0.1, 10])
    blocks = [capillary_block(p) for p in _wet_points(scaled)]
    assert {round(b.bond_number, 6) for b in blocks} == {0.1, 10.0}
    for b in blocks:  # Ca = eta v / gamma: eta / gamma is the physical liquid's
        assert b.viscosity_pa_s / b.surface_tension_n_m == pytest.approx(0.01 / 0.025)
        assert b.viscosity_scaling == "with_surface_tension" and b.physical_viscosity_pa_s == 0.01
    assert {b.viscosity_pa_s for b in map(capillary_block, _wet_points(kept))} == {0.01}


def test_a_constant_capillary_number_needs_the_scaled_surface_tension():
    with pytest.raises(SpecError) as exc:
        parse_sweep(_smoke(viscosity_scaling="with_surface_tension"))
    assert any("liquid.viscosity_scaling" in m and "bond_number" in m for m in exc.value.messages)


def test_min_separation_ratio_goes_down_to_a_hundredth_and_no_lower():
    assert _wet_points(_smoke(min_separation_ratio=0.01))
    with pytest.raises(SpecError) as exc:
        parse_sweep(_smoke(min_separation_ratio=0.005))
    assert any("min_separation_ratio" in m for m in exc.value.messages)


def test_no_viscosity_needs_no_step_and_reaches_the_deck_as_zero():
    (point, *_) = _wet_points(_smoke(viscosity_pa_s=0, min_separation_ratio=0.01))
    assert capillary_block(point).viscosity_pa_s == 0 and viscous_timestep_problems(point) == []
    assert stable_timestep_s(0.0, 1e-4, 1e-8, 0.01, "monolayer") == math.inf


def test_the_stable_step_is_the_dashpots_mass_over_its_coefficient():
    eta, r, m, s = 0.01, 1e-4, 1e-8, 0.01
    c_n, c_t = drag_coefficients_kg_s(eta, r / 2, s)
    assert c_n == pytest.approx(6 * math.pi * eta * (r / 2) / s)
    assert c_t == pytest.approx(6 * math.pi * eta * (r / 2) * (8 / 15 * math.log(100) + 0.9588))
    # at s = 0.01 the normal drag dominates: dt = limit * (m/2) / c_n
    assert stable_timestep_s(eta, r, m, s, "monolayer") == pytest.approx(VISCOUS_STEP_LIMIT * (m / 2) / c_n)
    # at s = 1.01 sliding (its mass 2/7 of the pair's, rotation included) decides
    c_n, c_t = drag_coefficients_kg_s(eta, r / 2, 1.01)
    share = TANGENTIAL_MASS_SHARE["monolayer"]
    assert stable_timestep_s(eta, r, m, 1.01, "monolayer") == pytest.approx(share * (m / 2) / c_t)
    dt = stable_timestep_s(eta, r, m, 0.05, "monolayer")
    assert smallest_stable_ratio(eta, r, m, dt, "monolayer") == pytest.approx(0.05, rel=1e-6)


def test_validate_refuses_a_lubrication_drag_the_step_cannot_hold_and_says_the_numbers():
    stiff = _smoke(min_separation_ratio=0.01, viscosity_pa_s=1.0)
    with pytest.raises(SpecError) as exc:
        preflight(make_plan(parse_sweep(stiff)))
    line = next(m for m in exc.value.messages if m.startswith("liquid.min_separation_ratio"))
    assert "needs a time step <=" in line and "raise liquid.min_separation_ratio to at least" in line
    held = copy.deepcopy(stiff)
    held["liquid"]["min_separation_ratio"] = float(line.split("at least ")[1].split(",")[0]) * 1.01
    preflight(make_plan(parse_sweep(held)))  # the ratio the message names holds


def test_the_variant_sweeps_pair_on_the_bond_scans_dry_impacts():
    base = make_plan(load_sweep(SWEEPS / "bond_scan.yaml"))
    dry_ids = {r.id for r in base.impacts if r.point["liquid"]["moisture"] == 0}
    for name in ("bond_scan_constant_ca", "bond_scan_inviscid", "bond_scan_washino_paper"):
        plan = make_plan(load_sweep(SWEEPS / f"{name}.yaml"))
        dry = {r.id for r in plan.impacts if r.point["liquid"]["moisture"] == 0}
        assert len(dry) == 15 and dry <= dry_ids, name
        speeds = {r.point["impact"]["incident_velocity_m_s"] for r in plan.impacts}
        assert speeds == {1, 5, 7}
