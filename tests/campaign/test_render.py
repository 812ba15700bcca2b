"""Decks: rendered from typed numbers only, shared partials, and the reference decks kept in sync."""

from __future__ import annotations

import dataclasses

import pytest

from campaign.liquid import capillary_block
from campaign.plan import make_plan
from campaign.render import bed_context, deck_safe, impact_context, render
from campaign.spec import load_sweep
from studies.reference_decks import reference_decks

from ..conftest import ROOT, SWEEPS


def test_reference_decks_match_the_templates():
    for name, text in reference_decks().items():
        committed = (ROOT / "liggghts_inputs" / name).read_text()
        assert committed == text, f"liggghts_inputs/{name} drifted from the templates: run `make inputs`"


def _plan():
    return make_plan(load_sweep(SWEEPS / "dun2022.yaml"))


def test_dry_deck_has_no_cohesion_and_wet_deck_has_the_paper_liquid():
    plan = _plan()
    dry = next(r for r in plan.impacts if r.moisture == 0)
    wet = next(r for r in plan.impacts if r.moisture == 0.03)
    dry_deck = render("impact.in.j2", impact_context(**dry.deck_inputs()))
    wet_deck = render("impact.in.j2", impact_context(**wet.deck_inputs()))
    assert "cohesion" not in dry_deck and "surfaceTension" not in dry_deck
    assert "cohesion easo/capillary/viscous" in wet_deck
    assert "surfaceTension scalar 0.025" in wet_deck
    assert "fluidViscosity scalar 0.01" in wet_deck
    assert "fix_modify liquidtransfer integrate stop" in wet_deck
    # the pair-force compute precedes the first run (LIGGGHTS refuses it later)
    assert wet_deck.index("compute pgl") < wet_deck.index("run 0")


def test_bed_and_impact_share_one_contact_block():
    plan = _plan()
    run = next(r for r in plan.impacts if r.moisture == 0.02)
    bed = render("bed.in.j2", bed_context(**run.bed.deck_inputs())).splitlines()
    imp = render("impact.in.j2", impact_context(**run.deck_inputs())).splitlines()
    for key in ("youngsModulus", "coefficientRestitution", "pair_style", "maxSeparationDistanceRatio",
                "surfaceLiquidContentInitial", "timestep"):
        line_bed = [ln for ln in bed if key in ln and not ln.startswith("#")]
        line_imp = [ln for ln in imp if key in ln and not ln.startswith("#")]
        if key == "timestep":  # the impact may add a smaller incident grain; here it is the mean one
            assert line_bed and line_imp
            continue
        assert line_bed == line_imp, key


def test_wet_bed_relaxes_from_its_dry_parent():
    plan = _plan()
    wet = next(b for b in plan.beds if b.point["liquid"]["moisture"] > 0)
    deck = render("bed.in.j2", bed_context(**wet.deck_inputs()))
    assert "read_data parent.data" in deck and "run 0" in deck
    assert "# 1. free drop" not in deck


def test_paper_stiffness_deck_declares_hard_particles():
    plan = _plan()
    run = plan.impacts[0]
    point = {s: dict(b) for s, b in run.point.items()}
    point["numerics"]["stiffness_policy"] = "paper"
    ctx = impact_context(**dataclasses.replace(run, point=point).deck_inputs())
    deck = render("impact.in.j2", ctx)
    assert "hard_particles yes" in deck and "youngsModulus peratomtype 7e+10" in deck


def test_deck_safe_refuses_free_text():
    deck_safe({"a": 1.0, "b": "easo", "c": [2, "moisture"]})
    with pytest.raises(ValueError, match="not allowed in a deck"):
        deck_safe({"x": "0.1\nshell rm -rf /"})


def test_reach_covers_the_largest_rupture_distance():
    plan = _plan()
    for w in (0.01, 0.03):
        run = next(r for r in plan.impacts if r.moisture == w)
        block = capillary_block(run.point)
        assert block.max_separation_ratio > 1 + block.rupture_distance_max_ratio
        assert block.bond_number == pytest.approx(79, rel=0.05)  # facts file: ~79 weights


def test_contact_angle_is_corrected_for_the_debian_bug():
    plan = _plan()
    run = next(r for r in plan.impacts if r.moisture == 0.03)
    point = {s: dict(b) for s, b in run.point.items()}
    point["liquid"]["contact_angle_deg"] = 30.0
    block = capillary_block(point)
    import math

    theta_in = math.radians(block.contact_angle_input_deg)
    assert 0.5 * theta_in * theta_in == pytest.approx(math.radians(30.0))


def test_the_drop_lasts_the_set_number_of_free_fall_times():
    """bed.drop_time_factor free-fall times of the loose packing's top, in steps of the bed's dt."""
    import copy
    import math
    import re

    from campaign import physics
    from campaign.bedgen import loose_packing_height_m
    from campaign.derive import derive_numerics

    soft = next(b for b in _plan().beds if b.parent is None)
    steps = {}
    for factor in (1.0, 2.0):
        point = copy.deepcopy(soft.point)
        point["bed"]["drop_time_factor"] = factor
        bed = dataclasses.replace(soft, point=point)
        deck = render("bed.in.j2", bed_context(**bed.deck_inputs()))
        steps[factor] = int(re.search(r"# 1\. free drop.*\nrun (\d+)", deck).group(1))
        t_ff = math.sqrt(2 * loose_packing_height_m(point) / physics.G_M_S2)
        assert steps[factor] * derive_numerics(point).timestep_s == pytest.approx(factor * t_ff, rel=1e-4)
    assert abs(steps[2.0] - 2 * steps[1.0]) <= 1
