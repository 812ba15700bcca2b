"""The cost cuts as they reach the decks and the plan: each a named setting with a checked meaning."""

from __future__ import annotations

import copy
import math

import pytest

from analysis.logfile import run_cost
from campaign.derive import derive_numerics, smallest_contact_time_s
from campaign.plan import make_plan, point_id
from campaign.render import bed_context, frozen_context, impact_context, render, stiffness_stages_pa
from campaign.spec import parse_sweep, schema_defaults


def _plan(sweep_dict, **changes):
    data = copy.deepcopy(sweep_dict)
    for key, value in changes.items():
        section, _, field = key.partition(".")
        data.setdefault(section, {})[field] = value
    return make_plan(parse_sweep(data))


def test_stiffness_stages_rise_at_most_tenfold_and_stop_short_of_the_target():
    stages = stiffness_stages_pa(5.0e6, 7.0e10)
    assert len(stages) == 4  # 5e6 -> 7e10 is x14000: five steps of x6.7, the last one to the target
    ratios = [b / a for a, b in zip([5.0e6] + stages, stages + [7.0e10])]
    assert all(r <= 10.0 + 1e-9 for r in ratios) and max(ratios) / min(ratios) == pytest.approx(1.0)
    assert stiffness_stages_pa(5.0e6, 2.0e8) == [pytest.approx(math.sqrt(5.0e6 * 2.0e8))]
    assert stiffness_stages_pa(5.0e6, 5.0e7) == [] and stiffness_stages_pa(5.0e7, 5.0e6) == []


def test_soft_settle_makes_one_base_bed_and_relaxes_each_stiffness_from_it(sweep_dict):
    plan = _plan(sweep_dict, **{"bed.settle_youngs_modulus_pa": 5.0e6, "numerics.stiffness_policy": "max_overlap",
                                "numerics.max_overlap_fraction": [0.05, 0.1]})
    dry = [b for b in plan.beds if b.point["liquid"]["moisture"] == 0]
    base = [b for b in dry if b.parent is None]
    assert len(base) == 1 and derive_numerics(base[0].point).youngs_modulus_pa == 5.0e6
    relaxed = [b for b in dry if b.parent is not None]
    assert len(relaxed) == 2 and {b.parent.id for b in relaxed} == {base[0].id}
    wet = [b for b in plan.beds if b.point["liquid"]["moisture"] > 0]
    assert {b.parent.id for b in wet} == {b.id for b in relaxed}
    deck = render("bed.in.j2", bed_context(**max(relaxed, key=lambda b: derive_numerics(b.point).youngs_modulus_pa).deck_inputs()))
    assert "read_data parent.data" in deck and "stiffness stage" in deck and "run 0" not in deck
    assert deck.index("fix m1 all property/global youngsModulus peratomtype 1") < deck.index("# 2. grain cooling")


def test_a_bed_at_the_settle_stiffness_is_the_base_bed_itself(sweep_dict):
    plan = _plan(sweep_dict, **{"bed.settle_youngs_modulus_pa": 5.0e6})  # smoke: reduced 5e6
    dry = [b for b in plan.beds if b.point["liquid"]["moisture"] == 0]
    assert len(dry) == 1 and dry[0].parent is None


def test_a_settle_spring_of_its_own_drops_the_base_bed_softer_and_relaxes_to_the_impact_spring(sweep_dict):
    soft = {"bed.settle_youngs_modulus_pa": 5.0e6, "numerics.stiffness_policy": "max_overlap",
            "numerics.max_overlap_fraction": 0.1}
    same = _plan(sweep_dict, **soft)
    own = _plan(sweep_dict, **soft, **{"bed.settle_characteristic_velocity_m_s": 1.0})
    base_same, base_own = ([b for b in p.beds if b.parent is None][0] for p in (same, own))
    v_impact = same.impacts[0].point["numerics"]["characteristic_velocity_m_s"]
    assert v_impact > 1.0 and derive_numerics(base_own.point).characteristic_velocity_m_s == 1.0
    assert derive_numerics(base_same.point).characteristic_velocity_m_s == v_impact
    # the drop's step grows as the spring softens: kn ~ v^(2/5), so t_c ~ v^(-1/5)
    ratio = derive_numerics(base_own.point).timestep_s / derive_numerics(base_same.point).timestep_s
    assert ratio == pytest.approx(v_impact ** 0.2, rel=1e-6)
    drop = render("bed.in.j2", bed_context(**base_own.deck_inputs()))
    assert "characteristicVelocity scalar 1\n" in drop
    relaxed = [b for b in own.beds if b.parent is not None and b.point["liquid"]["moisture"] == 0]
    assert relaxed and {b.parent.id for b in relaxed} == {base_own.id}
    relax = render("bed.in.j2", bed_context(**relaxed[0].deck_inputs()))
    assert f"characteristicVelocity scalar {v_impact:g}\n" in relax and "read_data parent.data" in relax
    # a new base packing: every bed and impact is new, and the record names the spring
    assert not {b.id for b in own.beds} & {b.id for b in same.beds}
    assert not {r.id for r in own.impacts} & {r.id for r in same.impacts}


def test_a_settle_spring_needs_a_soft_settle_and_must_hold_the_landings(sweep_dict):
    from campaign.derive import numerics_problems
    point = _plan(sweep_dict).impacts[0].point
    alone = copy.deepcopy(point)
    alone["bed"].update(settle_youngs_modulus_pa=None, settle_characteristic_velocity_m_s=1.0)
    assert any(p.startswith("bed.settle_characteristic_velocity_m_s: only a soft-settled bed")
               for p in numerics_problems(alone))
    tall = copy.deepcopy(point)  # 1e5 grains on a short strip: a loose column 6 m/s of free fall tall
    tall["grains"]["count"] = 100_000
    tall["bed"].update(settle_youngs_modulus_pa=5.0e6, settle_characteristic_velocity_m_s=0.01)
    problems = [p for p in numerics_problems(tall) if p.startswith("bed.settle_characteristic_velocity_m_s")]
    assert problems and "would overlap by" in problems[0]
    tall["bed"]["settle_characteristic_velocity_m_s"] = 7.0
    assert not [p for p in numerics_problems(tall) if p.startswith("bed.settle_characteristic_velocity_m_s")]


def test_relaxation_drags_share_one_base_bed(sweep_dict):
    soft = {"bed.settle_youngs_modulus_pa": 5.0e6, "numerics.stiffness_policy": "max_overlap",
            "numerics.max_overlap_fraction": 0.1}
    plans = [_plan(sweep_dict, **soft, **{"bed.relax_cooling_time_s": tau}) for tau in (5.0e-4, 2.0e-3)]
    bases = [{b.id for b in p.beds if b.parent is None} for p in plans]
    relaxed = [{b.id for b in p.beds if b.parent is not None} for p in plans]
    assert bases[0] == bases[1] and len(bases[0]) == 1
    assert relaxed[0] and not relaxed[0] & relaxed[1]


def test_a_relaxation_rests_at_its_own_speed_and_the_dropped_bed_at_the_papers(sweep_dict):
    soft = {"bed.settle_youngs_modulus_pa": 5.0e6, "numerics.stiffness_policy": "max_overlap",
            "numerics.max_overlap_fraction": 0.1, "bed.settle_velocity_m_s": 1.0e-5}
    paper, loose = _plan(sweep_dict, **soft), _plan(sweep_dict, **soft, **{"bed.relax_velocity_m_s": 3.0e-4})
    bases = [{b.id for b in p.beds if b.parent is None} for p in (paper, loose)]
    assert bases[0] == bases[1]  # one drop, shared: the base bed does not relax
    assert not {b.id for b in paper.beds if b.parent} & {b.id for b in loose.beds if b.parent}
    for bed in loose.beds:
        ctx = bed_context(**bed.deck_inputs())
        speed = 3.0e-4 if bed.parent is not None else 1.0e-5
        assert ctx["settle"]["velocity_m_s"] == speed, bed.id
        deck = render("bed.in.j2", ctx)
        assert deck.count(f'if "${{vmax}} < {speed:g}"') == 2 + len(ctx["settle"]["stiffness_stages"])
    assert {b.point["liquid"]["moisture"] > 0 for b in loose.beds if b.parent is not None} == {False, True}
    # unset, the relaxations rest where the drop does, and no id changes
    unset = _plan(sweep_dict, **soft, **{"bed.relax_velocity_m_s": None})
    assert [b.id for b in unset.beds] == [b.id for b in paper.beds]
    assert all(bed_context(**b.deck_inputs())["settle"]["velocity_m_s"] == 1.0e-5 for b in unset.beds)


def test_a_wet_bed_may_rest_at_its_own_speed_and_no_dry_run_is_rekeyed(sweep_dict):
    soft = {"bed.settle_youngs_modulus_pa": 5.0e6, "numerics.stiffness_policy": "max_overlap",
            "numerics.max_overlap_fraction": 0.1, "bed.settle_velocity_m_s": 1.0e-5}
    paper, wet_own = _plan(sweep_dict, **soft), _plan(sweep_dict, **soft, **{"bed.wet_relax_velocity_m_s": 3.0e-4})
    dry = [({b.id for b in p.beds if b.point["liquid"]["moisture"] == 0},
            {r.id for r in p.impacts if r.moisture == 0}) for p in (paper, wet_own)]
    assert dry[0] == dry[1]  # the drop and the dry relaxation, and every dry impact, are shared
    for bed in wet_own.beds:
        wet = bed.point["liquid"]["moisture"] > 0
        assert bed_context(**bed.deck_inputs())["settle"]["velocity_m_s"] == (3.0e-4 if wet else 1.0e-5), bed.id
    assert {r.id for r in wet_own.impacts if r.moisture > 0}.isdisjoint({r.id for r in paper.impacts})
    # a wet bed's own speed wins over every relaxation's; without it, the shared one holds
    both = _plan(sweep_dict, **soft, **{"bed.relax_velocity_m_s": 1.0e-3, "bed.wet_relax_velocity_m_s": 3.0e-4})
    speeds = {(b.parent is None, b.point["liquid"]["moisture"] > 0): bed_context(**b.deck_inputs())["settle"]["velocity_m_s"]
              for b in both.beds}
    assert speeds == {(True, False): 1.0e-5, (False, False): 1.0e-3, (False, True): 3.0e-4}


def test_a_relaxation_may_take_its_own_time_step_and_the_drop_keeps_its_own(sweep_dict):
    soft = {"bed.settle_youngs_modulus_pa": 5.0e6, "numerics.stiffness_policy": "max_overlap",
            "numerics.max_overlap_fraction": 0.1, "bed.settle_timestep_fraction": 0.1}
    paper, coarse = _plan(sweep_dict, **soft), _plan(sweep_dict, **soft, **{"bed.relax_timestep_fraction": 0.2})
    bases = [{b.id for b in p.beds if b.parent is None} for p in (paper, coarse)]
    assert bases[0] == bases[1] and bases[0]  # one drop, shared
    assert not {b.id for b in paper.beds if b.parent} & {b.id for b in coarse.beds if b.parent}
    by_key = {(b.point["liquid"]["moisture"], b.parent is None): b for b in paper.beds}
    for bed in coarse.beds:
        ctx = bed_context(**bed.deck_inputs())
        twin = by_key[(bed.point["liquid"]["moisture"], bed.parent is None)]
        ratio = ctx["numerics"]["timestep_s"] / bed_context(**twin.deck_inputs())["numerics"]["timestep_s"]
        assert ratio == pytest.approx(1.0 if bed.parent is None else 2.0, rel=1e-12), bed.id
        deck = render("bed.in.j2", ctx)
        steps = [float(line.split()[1]) for line in deck.splitlines() if line.startswith("timestep ")]
        assert steps[-1] == pytest.approx(ctx["numerics"]["timestep_s"], rel=1e-9)
        for stage in ctx["settle"]["stiffness_stages"]:
            assert stage["timestep_s"] == pytest.approx(0.2 * smallest_contact_time_s(bed.point, stage["youngs_modulus_pa"]))
    assert {b.parent is None for b in coarse.beds} == {True, False}
    # unset, no id changes
    unset = _plan(sweep_dict, **soft, **{"bed.relax_timestep_fraction": None})
    assert [b.id for b in unset.beds] == [b.id for b in paper.beds]


def test_time_step_skin_freezing_and_flight_share_the_beds(sweep_dict):
    base = {b.id for b in _plan(sweep_dict).beds}
    for key, value in [("numerics.timestep_fraction", 0.2), ("numerics.neighbor_skin_diameters", 1.0),
                       ("shortcuts.frozen_depth_diameters", 5), ("shortcuts.frozen_distance_diameters", 5),
                       ("shortcuts.flight", "closed_form")]:
        plan = _plan(sweep_dict, **{key: value})
        assert {b.id for b in plan.beds} == base, key
        assert not {r.id for r in plan.impacts} & {r.id for r in _plan(sweep_dict).impacts}, key


def test_a_setting_at_its_default_is_left_out_of_the_id(sweep_dict):
    plain = _plan(sweep_dict)
    explicit = _plan(sweep_dict, **{"shortcuts.flight": "simulated", "shortcuts.frozen_distance_diameters": None,
                                    "bed.settle_timestep_fraction": 0.1})
    assert [r.id for r in plain.impacts] == [r.id for r in explicit.impacts]
    assert schema_defaults()["shortcuts"]["flight"] == "simulated"
    assert point_id({"shortcuts": {"flight": "simulated"}}) == point_id({"shortcuts": {}})


def test_frozen_stretch_wraps_around_the_periodic_bed(sweep_dict):
    run = _plan(sweep_dict, **{"shortcuts.frozen_distance_diameters": 4}).impacts[0]
    d = run.point["grains"]["diameter_mean_m"]
    length = 20 * d
    inside = frozen_context(run.point, 10 * d, length)["mobile_x_m"]
    assert inside == [[pytest.approx(6 * d), pytest.approx(14 * d)]]
    edge = frozen_context(run.point, 1 * d, length)["mobile_x_m"]
    assert edge == [[0.0, pytest.approx(5 * d)], [pytest.approx(17 * d), pytest.approx(length)]]
    whole = frozen_context(run.point, 1 * d, 6 * d)  # the window covers the bed: nothing frozen by distance
    assert whole["mobile_x_m"] == [] and not whole["freezes"]


def test_impact_deck_freezes_and_starts_after_the_closed_form_flight(sweep_dict):
    run = _plan(sweep_dict, **{"shortcuts.frozen_depth_diameters": 3, "shortcuts.frozen_distance_diameters": 5,
                               "shortcuts.flight": "closed_form"}).impacts[0]
    ctx = impact_context(**run.deck_inputs())
    deck = render("impact.in.j2", ctx)
    assert "group frozen union deep far" in deck and "neigh_modify exclude group frozen frozen" in deck
    assert "fix integr mobile nve/sphere" in deck
    assert "reset_timestep ${sstart}" in deck and f"run {ctx['impact']['steps']} upto" in deck
    # the flight ends half a grain above the highest grain top (dry: no bridge reach to add)
    assert ctx["impact"]["flight"]["clearance_m"] == pytest.approx(0.5 * run.point["grains"]["diameter_mean_m"])
    plain = render("impact.in.j2", impact_context(**(_plan(sweep_dict).impacts[0]).deck_inputs()))
    assert "frozen" not in plain.replace("liquidtransfer", "") and "reset_timestep 0" in plain


def test_wet_flight_clearance_adds_the_bridge_reach(sweep_dict):
    plan = _plan(sweep_dict, **{"shortcuts.flight": "closed_form"})
    wet = next(r for r in plan.impacts if r.moisture > 0)
    ctx = impact_context(**wet.deck_inputs())
    reach = ctx["capillary"]["max_separation_ratio"] - 1
    d_max = derive_numerics(wet.point).diameter_max_m
    assert ctx["impact"]["flight"]["clearance_m"] == pytest.approx(
        0.5 * wet.point["grains"]["diameter_mean_m"] + reach * (wet.point["impact"]["incident_diameter_m"] + d_max) / 2)


def test_run_cost_sums_every_run_of_a_log(tmp_path):
    log = tmp_path / "log.liggghts"
    log.write_text("\n".join([
        "CAMPAIGN_FROZEN grains 80",
        "CAMPAIGN_FLIGHT start_step 1200 start_time_s 0.001",
        "Loop time of 0.5 on 1 procs for 0 steps with 100 atoms, finish time x",
        "Loop time of 2.5 on 1 procs for 1000 steps with 101 atoms, finish time x",
    ]))
    cost = run_cost(log)
    assert cost.steps == 1000 and cost.particle_steps == 101_000 and cost.integrated_particle_steps == 21_000
    assert cost.loop_time_s == 3.0 and cost.frozen_grains == 80 and cost.start_step == 1200
    assert run_cost(tmp_path / "none") is None
