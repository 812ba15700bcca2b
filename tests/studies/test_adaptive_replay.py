"""studies/adaptive_replay.py on a constructed fixed campaign: a claim decided early, one never."""

from __future__ import annotations

import numpy as np
import pandas as pd

from campaign.spec import AdaptiveRule
from studies import adaptive_replay as R


def fixed_campaign(points: int = 8) -> pd.DataFrame:
    rng = np.random.default_rng(11)
    rows = []
    for p in range(points):
        for v in (1.0, 4.0, 7.0):
            dry = 10 + v + rng.normal(0, 1)
            for w, n in ((0.0, dry), (0.03, dry - 6 + rng.normal(0, 1))):
                rows.append({"case_id": f"{v}-{w}", "run_id": f"{v}-{w}-{p}", "incident_velocity": v, "moisture": w,
                             "repeat": p, "n_ej": n, "e_r": 0.5 + rng.normal(0, 0.05), "cpu_time_s": 2.0})
    return pd.DataFrame(rows)


def test_each_claim_s_first_decided_round_and_the_impacts_to_it():
    runs = fixed_campaign()
    rule = AdaptiveRule(max_points=8, rounds=4, stop_on="verdicts", claims=["n_ej_falls_with_w", "e_r_rises_with_v"])
    by_round = R.verdicts_by_round(runs, rule)
    assert list(by_round.groupby("round").points.first()) == [2, 4, 6, 8]
    assert by_round.groupby("round").coverage.first().is_monotonic_decreasing
    fixed = pd.DataFrame({"id": ["n_ej_falls_with_w", "e_r_rises_with_v"], "verdict": ["reproduced", "not shown"]})
    per = R.claim_rounds(by_round, fixed).set_index("claim")
    assert per.loc["n_ej_falls_with_w", "verdict_then"] == "reproduced"
    assert per.loc["n_ej_falls_with_w", "first_decided_round"] < 4
    assert per.loc["e_r_rises_with_v", "verdict_then"] == "undecided"  # e_r does not depend on V_in here
    first = R.first_round_all(by_round, ["n_ej_falls_with_w"])
    assert first == per.loc["n_ej_falls_with_w", "first_decided_round"]
    assert R.first_round_all(by_round, ["n_ej_falls_with_w", "e_r_rises_with_v"]) is None
    assert R.cpu_of(runs, {c: 4 for c in runs.case_id.unique()}) == (24, 48.0)


def test_the_precision_rule_stops_a_precise_case_before_a_noisy_one():
    runs = fixed_campaign()
    runs.loc[runs.moisture > 0, "n_ej"] = np.where(runs.repeat[runs.moisture > 0] % 2, 1.0, 30.0)
    used = R.precision_stops(runs, AdaptiveRule(max_points=8, rounds=4, target_relative_half_width=0.5,
                                                observables=["n_ej"]))
    assert max(used[c] for c in used if c.endswith("0.03")) == 8
    assert min(used[c] for c in used if c.endswith("0.0")) < 8


def test_round_points_stop_each_case_at_its_own_count():
    rule = AdaptiveRule(max_points=8, rounds=4, stop_on="verdicts")
    rounds = R.round_points(rule, {"a": 4, "b": 8})
    assert rounds == [{"a": 2, "b": 2}, {"a": 4, "b": 4}, {"a": 4, "b": 6}, {"a": 4, "b": 8}]
    assert R.round_points(rule, {"a": 4, "b": 4}) == rounds[:2]  # no round after every case has stopped
