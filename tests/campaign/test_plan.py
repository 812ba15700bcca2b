"""The run matrix: axes from any numeric setting, stable ids, shared beds, paired impact points."""

from __future__ import annotations

import copy
import csv
import io
import time

import pytest

from campaign.cli import main
from campaign.plan import make_plan, point_id, settle_point
from campaign.spec import load_sweep, parse_sweep

from ..conftest import SWEEPS


def test_paper_sweep_has_280_impacts_on_25_beds():
    plan = make_plan(load_sweep(SWEEPS / "dun2022.yaml"))
    assert len(plan.impacts) == 280
    # 5 bed seeds, each dropped soft, relaxed to the impact's stiffness, and wetted from that at 3 w
    assert len(plan.beds) == 25
    soft = [b for b in plan.beds if b.parent is None]
    dry = [b for b in plan.beds if b.parent is not None and b.point["liquid"]["moisture"] == 0]
    wet = [b for b in plan.beds if b.point["liquid"]["moisture"] > 0]
    assert len(soft) == 5 and len(dry) == 5 and len(wet) == 15
    assert {b.parent.id for b in dry} == {b.id for b in soft}
    assert all(b.parent.id in {d.id for d in dry} for b in wet)
    assert {r.bed.id for r in plan.impacts if r.moisture == 0} == {b.id for b in dry}


def test_plan_csv_has_280_rows_and_named_columns(capsys):
    assert main(["plan", str(SWEEPS / "dun2022.yaml"), "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert len(rows) == 280
    assert list(rows[0])[:5] == ["case_id", "incident_velocity", "moisture", "repeat", "bed_id"]
    assert {float(r["incident_velocity"]) for r in rows} == {1, 2, 3, 4, 5, 6, 7}
    assert {float(r["moisture"]) for r in rows} == {0, 0.01, 0.02, 0.03}
    assert len({r["run_id"] for r in rows}) == 280


def test_one_and_one_point_zero_are_the_same_point():
    assert point_id({"a": {"v": 1}}) == point_id({"a": {"v": 1.0}})
    assert point_id({"a": {"v": 1}}) != point_id({"a": {"v": 1.5}})


def test_ids_are_stable_and_more_repeats_keep_finished_runs(sweep_dict):
    base = make_plan(parse_sweep(sweep_dict))
    again = make_plan(parse_sweep(copy.deepcopy(sweep_dict)))
    assert [r.id for r in base.impacts] == [r.id for r in again.impacts]
    more = copy.deepcopy(sweep_dict)
    more["impact"]["repeats"] = 3
    grown = make_plan(parse_sweep(more))
    assert {r.id for r in base.impacts} < {r.id for r in grown.impacts}


def test_changed_setting_is_a_new_run_but_analysis_settings_are_not(sweep_dict):
    base = {r.id for r in make_plan(parse_sweep(sweep_dict)).impacts}
    changed = copy.deepcopy(sweep_dict)
    changed["material"] = {"friction_coefficient": 0.5}
    assert base.isdisjoint(r.id for r in make_plan(parse_sweep(changed)).impacts)
    analysis_only = copy.deepcopy(sweep_dict)
    analysis_only["analysis"] = {"ejection_height_diameters": 2.0}
    assert base == {r.id for r in make_plan(parse_sweep(analysis_only)).impacts}


def test_any_numeric_setting_is_an_axis(sweep_dict):
    sweep_dict["impact"]["incident_angle_deg"] = [8, 11.5, 15]
    sweep_dict["liquid"]["surface_tension_n_m"] = [0.025, 0.072]
    plan = make_plan(parse_sweep(sweep_dict))
    # 2 speeds x 2 moistures x 3 angles x 2 surface tensions, but a dry point ignores the liquid's
    # properties: dry 2 x 3, wet 2 x 3 x 2
    assert len(plan.impacts) == 2 * 3 + 2 * 3 * 2
    assert set(plan.axes) == {"impact.incident_velocity_m_s", "impact.incident_angle_deg",
                              "liquid.moisture", "liquid.surface_tension_n_m"}


def test_extra_cases_add_points(sweep_dict):
    n = len(make_plan(parse_sweep(sweep_dict)).impacts)
    sweep_dict["extra_cases"] = [{"impact.incident_velocity_m_s": 9.0, "liquid.moisture": 0.01}]
    plan = make_plan(parse_sweep(sweep_dict))
    assert len(plan.impacts) == n + 1
    extra = [r for r in plan.impacts if r.incident_velocity == 9.0]
    assert extra and extra[0].moisture == 0.01
    # the characteristic velocity follows the largest V_in of the sweep
    assert extra[0].point["numerics"]["characteristic_velocity_m_s"] == 9.0


def test_beds_are_shared_and_impact_points_paired_across_cases():
    plan = make_plan(load_sweep(SWEEPS / "dun2022.yaml"))
    dry = [r for r in plan.impacts if r.moisture == 0]
    by_repeat = {}
    for r in dry:
        by_repeat.setdefault(r.repeat, set()).add((r.bed.id, r.seed))
    # every V_in of a repeat uses the same bed and the same impact-point seed
    assert all(len(v) == 1 for v in by_repeat.values())
    assert len({r.bed.id for r in dry}) == 5
    assert len(plan.impacts_on(dry[0].bed.id)) == 7 * 2


def test_summary_keeps_extra_cases_apart_and_dry_rows_when_a_liquid_setting_is_swept():
    import pandas as pd

    from analysis.tables import summary_table

    runs = pd.DataFrame({
        "case_id": ["a", "a", "b", "b", "c", "c"], "incident_velocity": [5.0] * 6,
        "moisture": [0, 0, 0.03, 0.03, 0.03, 0.03],
        "liquid.cohesion": [None, None, "physical", "physical", "bond_number", "bond_number"],
        "liquid.surface_tension_n_m": [float("nan"), float("nan"), 0.025, 0.025, 0.025, 0.025],
        "impact.repeats": [2] * 6,
        "e_r": [0.5, 0.6, 0.4, 0.5, 0.45, 0.55], "n_ej": [10, 12, 1, 2, 5, 7],
        "v_ej": [0.3] * 6, "energy_ratio": [2.0] * 6,
    })
    summary = summary_table(runs)
    assert len(summary) == 3 and list(summary.impacts) == [2, 2, 2]
    assert "liquid.cohesion" in summary.columns and "liquid.surface_tension_n_m" not in summary.columns
    assert sorted(summary.n_ej_mean) == [1.5, 6.0, 11.0]


def test_roles_declared_on_the_fields_give_the_planners_lists():
    """The lists plan.py and the rung checks use come from the roles on the schema's fields
    (campaign/roles.py); these were hand-kept lists before, and every run id depends on them."""
    from campaign import plan, spec

    assert set(plan.DRY_UNUSED_FIELDS) == {("bed", "wet_preparation"), ("bed", "wet_relax_velocity_m_s"),
                                          ("bed", "wet_rest_measure"),
                                          ("shortcuts", "wet_sleep_after_impact_s"), ("shortcuts", "wet_sleep_speed_m_s")}
    assert plan.BED_SECTIONS == ("grains", "material", "bed", "liquid", "numerics", "shortcuts")
    assert plan.BED_EXCLUDED_FIELDS == {
        ("bed", "count"), ("numerics", "timestep_fraction"), ("numerics", "neighbor_skin_diameters"),
        *(("shortcuts", f) for f in ("frozen_depth_diameters", "frozen_distance_diameters", "frozen_shell_diameters",
                                     "flight", "sleep_after_impact_s", "sleep_speed_m_s", "sleep_again_every_s",
                                     "wet_sleep_after_impact_s", "wet_sleep_speed_m_s", "bury_sleepers_diameters",
                                     "sleepers_spin"))}
    assert plan.SLEEPLESS_UNUSED_FIELDS == (("shortcuts", "sleepers_spin"),)
    assert plan.RUN_EXCLUDED_FIELDS == {("impact", "repeats")} and plan.RUN_EXCLUDED_SECTIONS == {"analysis"}
    assert set(plan.BASE_BED_UNUSED_FIELDS) == {"wet_preparation", "wet_relax_velocity_m_s", "wet_rest_measure",
                                                "relax_cooling_time_s", "relax_velocity_m_s", "relax_timestep_fraction"}
    assert set(spec.RUNG_PHYSICAL_AXES) == {"impact.incident_velocity_m_s", "liquid.moisture", "impact.repeats"}
    assert set(spec.RUNG_BED_FIELDS) == {
        "settle_youngs_modulus_pa", "settle_characteristic_velocity_m_s", "settle_timestep_fraction",
        "relax_timestep_fraction", "relax_cooling_time_s", "relax_velocity_m_s", "wet_relax_velocity_m_s",
        "cooling_time_s", "cooling_drag", "cooling_sleep_speed_m_s", "drop_height_diameters", "drop_time_factor",
        "settle_velocity_m_s"}
    assert spec.is_rung_setting("output.full_dump_interval_s") and not spec.is_rung_setting("bed.length_diameters")


def test_an_unknown_role_is_refused():
    from campaign.roles import roles

    with pytest.raises(ValueError, match="unknown role"):
        roles("shapes_the_moon")


# -------------------- folded in from tests/test_mutants_plan.py (before the tests mirrored the packages)
# campaign.plan: which beds a plan makes and from which beds they are made (dry, wet, soft-settled).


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
