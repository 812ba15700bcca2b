"""Adaptive impact points (campaign/adaptive.py, the plan's rounds): the pure parts on constructed data."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from analysis.sequential import CONTINUE, STOP_MAX_POINTS, STOP_PRECISE
from campaign import adaptive as A
from campaign.errors import SpecError
from campaign.plan import bed_index_of, make_plan
from campaign.spec import parse_sweep, read_yaml

from ..conftest import SWEEPS

RULE = {"max_points": 6, "rounds": 3, "target_relative_half_width": 0.2, "observables": ["n_ej"]}


def adaptive_sweep(**rule):
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["impact"]["repeats"] = {"adaptive": {**RULE, **rule}}
    data["bed"]["count"] = 2
    return parse_sweep(data)


@pytest.mark.parametrize("rule, field", [
    ({"rounds": 7}, "impact.repeats.adaptive: Value error, rounds (7) must not exceed max_points (6)"),
    ({"observables": ["crater_depth"]}, "impact.repeats.adaptive.observables.0"),
    ({"max_points": 1}, "impact.repeats.adaptive.max_points"),
    ({"target_relative_half_width": 0}, "impact.repeats.adaptive.target_relative_half_width"),
    ({"stop": "soon"}, "impact.repeats.adaptive.stop: unknown setting"),
])
def test_a_bad_rule_names_its_field(rule, field):
    with pytest.raises(SpecError) as err:
        adaptive_sweep(**rule)
    assert any(line.startswith(field.split(":")[0]) for line in err.value.messages), err.value.messages
    assert all("fixed-count" not in line and "adaptive-rule" not in line for line in err.value.messages)


def test_a_count_and_a_rule_are_each_checked_as_themselves():
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["impact"]["repeats"] = 0
    with pytest.raises(SpecError) as err:
        parse_sweep(data)
    assert err.value.messages == ["impact.repeats: Input should be greater than or equal to 1"]


def test_round_one_then_new_points_on_new_beds_with_the_old_ids_kept():
    sweep = adaptive_sweep()
    first = make_plan(sweep)
    assert {i.case_id for i in first.impacts} and all(
        sum(1 for i in first.impacts if i.case_id == c) == 2 for c in {i.case_id for i in first.impacts})
    case = first.impacts[0].case_id
    later = make_plan(sweep, {case: 4})
    mine = [i for i in later.impacts if i.case_id == case]
    assert [i.repeat for i in mine] == [0, 1, 2, 3]
    assert {i.id for i in first.impacts} <= {i.id for i in later.impacts}
    round1_beds = {i.bed.id for i in mine[:2]}
    assert not round1_beds & {i.bed.id for i in mine[2:]}  # round 2's points on beds of their own
    assert [bed_index_of(r, 2, sweep.impact.repeats) for r in range(6)] == [0, 1, 2, 3, 4, 5]
    assert [bed_index_of(r, 2, 5) for r in range(4)] == [0, 1, 0, 1]  # a fixed count: as before


def runs_table(case_values: dict[str, list[float]]) -> pd.DataFrame:
    return pd.DataFrame([{"case_id": c, "run_id": f"{c}-{i}", "n_ej": v} for c, vs in case_values.items()
                         for i, v in enumerate(vs)])


def test_a_precise_case_stops_and_a_noisy_one_gets_the_next_round():
    sweep = adaptive_sweep(max_points=30, rounds=3, target_relative_half_width=0.5)
    rule = A.rule_of(sweep)
    state = A.AdaptiveState(rule.model_dump())
    tight = list(20 + np.tile([-0.5, 0.5], 5))
    noisy = [0, 40, 1, 39, 2, 38, 0, 40, 3, 37]
    entry = A.judge_round(state, rule, runs_table({"tight": tight, "noisy": noisy}))
    assert entry["cases"]["tight"]["decision"] == STOP_PRECISE
    assert entry["cases"]["noisy"]["decision"] == CONTINUE
    assert A.planned_points(state, rule) == {"tight": 10, "noisy": 20}
    assert not A.finished(state, rule)
    A.judge_round(state, rule, runs_table({"tight": tight, "noisy": noisy * 2}))
    assert state.history("noisy") == [10, 20] and state.history("tight") == [10]
    last = A.judge_round(state, rule, runs_table({"tight": tight, "noisy": noisy * 3}))
    assert last["cases"]["noisy"]["decision"] == STOP_MAX_POINTS and A.finished(state, rule)
    table = A.state_table(state)
    assert set(table.case_decision) == {STOP_PRECISE, CONTINUE, STOP_MAX_POINTS}
    assert (table["rule.max_points"] == 30).all() and "critical_z" in table
    lines = A.status_lines(state, rule)
    assert lines[0].startswith("adaptive: 3 of 3 rounds judged") and "every case has stopped" in lines[-1]


def test_a_state_written_under_another_rule_is_refused(tmp_path):
    rule = A.rule_of(adaptive_sweep())
    state = A.AdaptiveState(rule.model_dump())
    A.judge_round(state, rule, runs_table({"a": [1.0, 2.0]}))
    A.save_state(tmp_path, state)
    assert A.load_state(tmp_path, rule).rounds == state.rounds
    other = A.rule_of(adaptive_sweep(max_points=8))
    with pytest.raises(ValueError, match="fixed before the first run"):
        A.load_state(tmp_path, other)
    assert copy.deepcopy(state.rule) == rule.model_dump()


def claims_runs(points: int, wet_shift: float, seed: int = 7) -> pd.DataFrame:
    """A dry and a wet run per (V_in, point): e_r rises with V_in, wet N_ej = dry + wet_shift + noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for p in range(points):
        offset = rng.normal(0, 0.02)
        for v in (1.0, 4.0, 7.0):
            dry_n = 10 + v + rng.normal(0, 1)
            for w, n in ((0.0, dry_n), (0.03, dry_n + wet_shift + rng.normal(0, 1))):
                rows.append({"case_id": f"v{v}-w{w}", "run_id": f"v{v}-w{w}-{p}", "incident_velocity": v,
                             "moisture": w, "repeat": p, "e_r": 0.3 + 0.05 * v + offset, "n_ej": n})
    return pd.DataFrame(rows)


WATCHED = ["e_r_rises_with_v", "n_ej_falls_with_w"]


def verdict_rule(**rule):
    return A.rule_of(adaptive_sweep(max_points=12, rounds=3, stop_on="verdicts", claims=WATCHED, **rule))


def test_a_verdict_rule_stops_every_case_once_each_watched_claim_is_decided():
    rule = verdict_rule()
    state = A.AdaptiveState(rule.model_dump())
    entry = A.judge_round(state, rule, claims_runs(4, wet_shift=-6.0))
    assert {c["verdict"] for c in entry["claims"].values()} == {"reproduced"}
    assert {c["decision"] for c in entry["cases"].values()} == {"decided"} and A.finished(state, rule)
    assert entry["coverage"] > 0.999


def test_a_verdict_rule_goes_on_while_a_claim_is_open_and_names_it():
    rule = verdict_rule()
    state = A.AdaptiveState(rule.model_dump())
    entry = A.judge_round(state, rule, claims_runs(4, wet_shift=0.0))
    assert entry["claims"]["n_ej_falls_with_w"]["verdict"] == "not shown"
    assert entry["claims"]["e_r_rises_with_v"]["verdict"] == "reproduced"
    assert {c["decision"] for c in entry["cases"].values()} == {CONTINUE} and not A.finished(state, rule)
    assert "open: n_ej_falls_with_w" in A.status_lines(state, rule)[-1]


def test_a_look_early_in_the_campaign_is_read_at_a_wider_coverage():
    rule = verdict_rule()
    first, last = A.look_coverage(rule, 1), A.look_coverage(rule, 3)
    assert first > 0.999 and 0.95 < last < 0.96
    # a rise decided at the last look's coverage is not yet decided at the first look's
    runs = claims_runs(4, wet_shift=-1.8, seed=3)
    assert A.read_claims(rule, runs, 3)["claims"]["n_ej_falls_with_w"]["verdict"] == "reproduced"
    assert A.read_claims(rule, runs, 1)["claims"]["n_ej_falls_with_w"]["verdict"] == "not shown"


@pytest.mark.parametrize("rule, message", [
    ({"stop_on": "verdicts", "claims": ["e_r_is_nice"]}, "claims ['e_r_is_nice'] are not claim ids"),
    ({"claims": ["e_r_rises_with_v"]}, "claims is read only with stop_on: verdicts"),
    ({"stop_on": "soon"}, "impact.repeats.adaptive.stop_on"),
])
def test_a_bad_verdict_rule_names_its_field(rule, message):
    with pytest.raises(SpecError) as err:
        adaptive_sweep(**rule)
    assert any(message in line for line in err.value.messages), err.value.messages


def test_a_state_written_before_the_verdict_settings_loads_under_their_defaults(tmp_path):
    import json

    rule = A.rule_of(adaptive_sweep())
    A.save_state(tmp_path, A.AdaptiveState(rule.model_dump()))
    data = json.loads((tmp_path / A.STATE).read_text())
    data["rule"] = {k: v for k, v in data["rule"].items() if k not in ("stop_on", "claims")}
    (tmp_path / A.STATE).write_text(json.dumps(data))
    assert A.load_state(tmp_path, rule).rule == rule.model_dump()
    with pytest.raises(ValueError, match="fixed before the first run"):
        A.load_state(tmp_path, verdict_rule())


def test_without_a_claims_list_the_rule_waits_for_every_row_more_points_can_decide():
    rule = A.rule_of(adaptive_sweep(max_points=12, rounds=3, stop_on="verdicts"))
    watched = A.read_claims(rule, claims_runs(4, wet_shift=-6.0), 1)["claims"]
    assert {"e_r_rises_with_v", "n_ej_falls_with_w"} <= set(watched)
    assert "crater_edge_closed_structure" not in watched  # a visual statement: never decided by points
    assert "crater_area_falls_with_w" not in watched  # the table has no crater column: never decided here
    assert A.undecided("not testable here", "too few values for an interval (n = 2)")
    assert not A.undecided("not testable here", "no wet impacts")
