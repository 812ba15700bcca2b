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
