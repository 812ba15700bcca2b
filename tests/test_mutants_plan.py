"""campaign.plan: which beds a plan makes and from which beds they are made (dry, wet, soft-settled)."""

from __future__ import annotations

import copy
import time

from campaign.identity import point_id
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


# ------------------------------------------------- tests written against the survivors of the second run


def test_the_dry_parent_of_a_wet_bed_is_the_same_record_with_or_without_dry_impacts(sweep_dict):
    """A bed id names one bed: the dry bed a wet bed is relaxed from has the same point (and no wet
    preparation, which is not how a dry bed is made) whether a dry impact or a wet one registered it."""
    both = _plan(sweep_dict)
    only_wet = copy.deepcopy(sweep_dict)
    only_wet["liquid"]["moisture"] = 0.03
    wet_only = _plan(only_wet)
    parent_both = next(b for b in both.beds if b.point["liquid"]["moisture"] > 0).parent
    parent_wet_only = next(b for b in wet_only.beds if b.point["liquid"]["moisture"] > 0).parent
    assert parent_both.id == parent_wet_only.id
    assert parent_both.point == parent_wet_only.point
    assert "wet_preparation" not in parent_wet_only.point["bed"]


def test_repeat_r_uses_bed_r_mod_count(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["bed"]["count"] = 2
    data["impact"]["repeats"] = 3
    plan = _plan(data)
    assert sorted({b.index for b in plan.beds}) == [0, 1]
    for impact in plan.impacts:
        assert impact.bed.index == impact.repeat % 2


def test_an_impact_names_its_case(sweep_dict):
    """case_id is the hash of the case identity the impact's id is made from; repeats share it."""
    data = copy.deepcopy(sweep_dict)
    data["impact"]["repeats"] = 2
    plan = _plan(data)
    for impact in plan.impacts:
        assert impact.case_id == point_id(impact.case_identity)
        assert impact.identity() == {"case": impact.case_identity, "repeat": impact.repeat}
        assert impact.case_identity["sweep_seed"] == data["seed"]
    by_case = {}
    for impact in plan.impacts:
        by_case.setdefault(impact.case_id, []).append(impact.repeat)
    assert len(by_case) == 4 and all(sorted(r) == [0, 1] for r in by_case.values())


def test_an_extra_case_with_more_repeats_of_a_case_adds_only_the_new_repeats(sweep_dict):
    """repeats do not change what an impact is: an extra case equal to the first case but with 3 repeats
    adds that case's repeats 1 and 2 (its repeat 0 is the one the axes already made)."""
    data = copy.deepcopy(sweep_dict)
    data["extra_cases"] = [{"impact.repeats": 3}]
    plan = _plan(data)
    assert len(plan.impacts) == 4 + 2
    first = plan.impacts[0]
    same_case = sorted(i.repeat for i in plan.impacts if i.case_id == first.case_id)
    assert same_case == [0, 1, 2]
    assert len({i.id for i in plan.impacts}) == len(plan.impacts)


def test_planning_time_is_the_time_make_plan_took(sweep_dict):
    sweep = parse_sweep(sweep_dict)
    before = time.monotonic()
    plan = make_plan(sweep)
    took = time.monotonic() - before
    assert 0.0 <= plan.planning_s <= took
