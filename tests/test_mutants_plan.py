"""campaign.plan: which beds a plan makes and from which beds they are made (dry, wet, soft-settled)."""

from __future__ import annotations

import copy

from campaign.plan import make_plan, settle_point
from campaign.spec import parse_sweep


def _plan(data):
    return make_plan(parse_sweep(data))


def test_dry_runs_do_not_depend_on_how_wet_beds_are_made(sweep_dict):
    relax = _plan(sweep_dict)
    drop = copy.deepcopy(sweep_dict)
    drop["bed"]["wet_preparation"] = "drop_wet"
    dropped = _plan(drop)

    def dry_ids(plan):
        return sorted((i.id, i.bed.id) for i in plan.impacts if i.point["liquid"]["moisture"] == 0)

    assert dry_ids(relax) == dry_ids(dropped)
    wet = [i for i in relax.impacts if i.point["liquid"]["moisture"] > 0]
    assert all(i.id not in {j.id for j in dropped.impacts} for i in wet)
    assert all("wet_preparation" not in i.point["bed"] for i in relax.impacts if i.point["liquid"]["moisture"] == 0)


def test_a_wet_bed_is_relaxed_from_the_dry_bed_of_its_seed(sweep_dict):
    plan = _plan(sweep_dict)
    assert len(plan.beds) == 2
    dry = next(b for b in plan.beds if b.point["liquid"]["moisture"] == 0)
    wet = next(b for b in plan.beds if b.point["liquid"]["moisture"] > 0)
    assert wet.parent is dry and dry.parent is None
    assert {i.bed.id for i in plan.impacts if i.point["liquid"]["moisture"] == 0} == {dry.id}


def test_a_bed_dropped_wet_has_no_parent(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["bed"]["wet_preparation"] = "drop_wet"
    plan = _plan(data)
    assert len(plan.beds) == 2 and all(b.parent is None for b in plan.beds)


def _settled(sweep_dict, settle_e, impact_e):
    data = copy.deepcopy(sweep_dict)
    data["bed"]["settle_youngs_modulus_pa"] = settle_e
    data["numerics"]["reduced_youngs_modulus_pa"] = impact_e
    return _plan(data)


def test_soft_settled_beds(sweep_dict):
    """Impacts at another E: the dry bed is relaxed from the soft base bed, the wet one from the dry one."""
    plan = _settled(sweep_dict, 5.0e6, 5.0e7)
    base = next(b for b in plan.beds if b.parent is None)
    dry = next(b for b in plan.beds if b.parent is base)
    wet = next(b for b in plan.beds if b.parent is dry)
    assert len(plan.beds) == 3
    assert base.point["numerics"]["reduced_youngs_modulus_pa"] == 5.0e6
    assert wet.point["liquid"]["moisture"] > 0 and dry.point["liquid"]["moisture"] == 0
    for impact in plan.impacts:
        assert impact.bed is (wet if impact.point["liquid"]["moisture"] > 0 else dry)


def test_impacts_at_the_settle_stiffness_use_the_base_bed_dry_and_their_own_wet(sweep_dict):
    plan = _settled(sweep_dict, 5.0e6, 5.0e6)
    for impact in plan.impacts:
        wet = impact.point["liquid"]["moisture"] > 0
        assert (impact.bed.point["liquid"]["moisture"] > 0) is wet
        assert (impact.bed.parent is not None) is wet


def test_settle_point_is_dry_and_soft():
    point = {"grains": {"diameter_mean_m": 2.5e-4},
             "bed": {"settle_youngs_modulus_pa": 5.0e6, "wet_preparation": "relax_dry", "count": 2},
             "liquid": {"moisture": 0.03, "model": "easo"},
             "numerics": {"stiffness_policy": "paper", "characteristic_velocity_m_s": 5.0, "timestep_fraction": 0.1}}
    base = settle_point(point)
    assert base["liquid"] == {"moisture": 0.0}
    assert base["bed"] == {"settle_youngs_modulus_pa": 5.0e6, "count": 2}
    assert base["numerics"] == {"stiffness_policy": "reduced", "reduced_youngs_modulus_pa": 5.0e6,
                                "characteristic_velocity_m_s": 5.0}
    assert base["grains"] == point["grains"] and point["liquid"]["moisture"] == 0.03  # the point is not changed
