"""The paper's statements as checks, on constructed runs tables whose trends are known."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.claims import (
    CLAIMS,
    NOT_REPRODUCED,
    NOT_TESTABLE,
    REPRODUCED,
    claims_table,
    claims_text,
    mean_estimate,
    paired_differences,
    points_of,
    polyfit_estimate,
    spread_trend,
)


def constructed(seed: int = 3) -> pd.DataFrame:
    """V_in 1..7, w 0 and 0.03, 10 repeats. Built so that: e_r rises with V_in (true, as the paper
    says); N_ej rises with moisture (false: the paper says it falls); crater depth is not recorded
    (untestable)."""
    rng = np.random.default_rng(seed)
    rows = []
    for v in range(1, 8):
        for w in (0.0, 0.03):
            for rep in range(10):
                rows.append({"incident_velocity": float(v), "moisture": w, "repeat": rep,
                             "e_r": 0.45 + 0.02 * v + rng.normal(0, 0.02),
                             "n_ej": 3.0 * v + (5.0 if w else 0.0) + rng.normal(0, 1.0),
                             "v_ej_launch": 0.3 + rng.normal(0, 0.02)})
    return pd.DataFrame(rows)


def verdicts(table: pd.DataFrame) -> dict[str, str]:
    return dict(zip(table.id, table.verdict))


def test_one_true_one_false_one_untestable_statement():
    table = claims_table(constructed())
    got = verdicts(table)
    assert got["e_r_rises_with_v"] == REPRODUCED
    assert got["n_ej_falls_with_w"] == NOT_REPRODUCED
    assert got["crater_depth_rises_with_w"] == NOT_TESTABLE
    row = table.set_index("id").loc["n_ej_falls_with_w"]
    assert row.measured == pytest.approx(5.0, abs=0.6) and row.ci95_low > 0 and row.n == 70
    assert "other side of zero" in row.why
    assert "crater_depth_m" in table.set_index("id").loc["crater_depth_rises_with_w"].why


def test_every_claim_has_a_row_and_the_required_columns():
    table = claims_table(constructed())
    assert list(table.id) == [c.id for c in CLAIMS]
    assert {"statement", "observable", "test", "measured", "ci95_low", "ci95_high", "n", "paper", "verdict",
            "why"} <= set(table.columns)
    assert set(table.verdict) <= {REPRODUCED, NOT_REPRODUCED, NOT_TESTABLE}
    assert table.id.is_unique


def test_flat_and_range_verdicts_follow_the_interval():
    got = verdicts(claims_table(constructed()))
    assert got["v_ej_dry_03_launch"] == REPRODUCED  # 0.3 +- 0.02 per impact
    assert got["v_ej_flat_launch"] == REPRODUCED
    assert got["v_ej_wet_range_launch"] == NOT_REPRODUCED  # 0.3 is outside 0.1-0.15
    assert got["v_ej_wet_drop_launch"] == NOT_REPRODUCED  # no detectable drop
    assert got["v_ej_dry_03_t_end"] == NOT_TESTABLE  # not in this table


def test_pairs_are_by_speed_and_repeat():
    runs = constructed()
    diff = paired_differences(runs, "n_ej", 0.03)
    assert len(diff) == 70
    one = runs[(runs.incident_velocity == 2) & (runs.repeat == 4)]
    expect = one[one.moisture == 0.03].n_ej.iloc[0] - one[one.moisture == 0].n_ej.iloc[0]
    assert diff.loc[(2.0, 4)] == pytest.approx(expect)


def test_fit_interval_covers_a_known_slope_and_spread_trend_sees_a_falling_spread():
    rng = np.random.default_rng(1)
    x = np.repeat(np.arange(1.0, 8.0), 20)
    est = polyfit_estimate(x, 2.0 + 0.5 * x + rng.normal(0, 0.3, x.size), 1, 1)
    assert est.low < 0.5 < est.high and est.high - est.low < 0.1
    runs = pd.DataFrame({"incident_velocity": x, "moisture": 0.0,
                         "e_r": 0.5 + rng.normal(0, 1.0, x.size) * 0.1 / x})
    trend = spread_trend(runs, "e_r")
    assert trend.high < 0


def campaign_with_point_effects(rng, points: int = 10, noise: float = 0.02) -> pd.DataFrame:
    """Dry and wet impacts at V_in 1..7 on `points` impact points, each point with its own offset and
    its own slope in V_in (a rough point raises e_r at every speed, more at the higher ones): the
    impacts of a point move together, as on a real bed."""
    rows = []
    for rep in range(points):
        offset, slope = rng.normal(0, 0.05), rng.normal(0, 0.03)
        for v in range(1, 8):
            for w in (0.0, 0.03):
                rows.append({"incident_velocity": float(v), "moisture": w, "repeat": rep,
                             "e_r": 0.5 + offset + 0.02 * v + slope * (v - 4) + (0.05 if w else 0.0)
                             + rng.normal(0, noise)})
    return pd.DataFrame(rows)


def test_intervals_are_over_impact_points_and_cover_the_truth():
    """95% intervals over the points cover the true mean, slope and wet-dry difference in about 95% of
    campaigns; intervals that took the 70 dry impacts as independent would cover far less often."""
    rng = np.random.default_rng(7)
    covered = {"mean": 0, "slope": 0, "naive_mean": 0, "naive_slope": 0, "paired": 0}
    trials = 300
    for _ in range(trials):
        runs = campaign_with_point_effects(rng)
        dry = runs[runs.moisture == 0]
        mean = mean_estimate(dry.e_r, points_of(dry))
        naive = mean_estimate(dry.e_r)
        covered["mean"] += mean.low < 0.58 < mean.high
        covered["naive_mean"] += naive.low < 0.58 < naive.high
        slope = polyfit_estimate(dry.incident_velocity.to_numpy(), dry.e_r.to_numpy(), 1, 1, points_of(dry))
        naive_slope = polyfit_estimate(dry.incident_velocity.to_numpy(), dry.e_r.to_numpy(), 1, 1)
        covered["slope"] += slope.low < 0.02 < slope.high
        covered["naive_slope"] += naive_slope.low < 0.02 < naive_slope.high
        diff = paired_differences(runs, "e_r", 0.03)
        paired = mean_estimate(diff, points_of(diff))
        covered["paired"] += paired.low < 0.05 < paired.high
        assert (mean.n, mean.points, slope.points, paired.points) == (70, 10, 10, 10)
    rate = {k: v / trials for k, v in covered.items()}
    assert 0.90 <= rate["mean"] <= 0.99 and 0.90 <= rate["slope"] <= 0.99 and 0.90 <= rate["paired"]
    assert rate["naive_mean"] < 0.85 and rate["naive_slope"] < 0.85, rate


def test_point_interval_is_the_t_interval_of_the_point_means():
    runs = campaign_with_point_effects(np.random.default_rng(2), points=6)
    dry = runs[runs.moisture == 0]
    est = mean_estimate(dry.e_r, points_of(dry))
    means = dry.groupby("repeat").e_r.mean()
    half = 2.5706 * means.std(ddof=1) / np.sqrt(6)  # t_{0.975, 5}
    assert est.value == pytest.approx(means.mean()) and est.high - est.value == pytest.approx(half, rel=1e-4)
    # one point: a mean but no interval; a table without points: the values taken as independent
    one = dry[dry.repeat == 0]
    assert not mean_estimate(one.e_r, points_of(one)).estimable
    assert mean_estimate(dry.e_r).points is None and mean_estimate(dry.e_r).estimable


def test_claims_table_reports_the_points_and_the_spread_trend_resamples_them():
    runs = campaign_with_point_effects(np.random.default_rng(4))
    table = claims_table(runs).set_index("id")
    assert table.loc["e_r_rises_with_v", "n"] == 70 and table.loc["e_r_rises_with_v", "n_points"] == 10
    assert "on 10 points" in claims_text(table.reset_index())
    trend = spread_trend(runs, "e_r")
    assert trend.points == 10 and trend.low <= trend.value <= trend.high
    # the centre is the least-squares slope of the per-case standard deviations on V_in
    stds = runs.groupby(["incident_velocity", "moisture"]).e_r.std()
    x = stds.index.get_level_values(0).to_numpy(float)
    assert trend.value == pytest.approx(np.polyfit(x, stds.to_numpy(), 1)[0])
    no_points = spread_trend(runs.drop(columns="repeat"), "e_r")
    assert no_points.points is None and no_points.value == pytest.approx(trend.value)


def test_reproduction_page_says_what_points_an_interval_is_over():
    from studies.reproduction import claim_cell

    row = pd.Series({"measured": 0.55, "ci95_low": 0.5, "ci95_high": 0.6, "n": 70, "n_points": 10.0,
                     "verdict": REPRODUCED, "why": ""})
    assert claim_cell(row, "-").startswith("0.550 [0.500, 0.600] n=70 on 10 points")
    assert "points" not in claim_cell(row.drop("n_points"), "-")  # a claims.csv from before the points


def test_fits_on_too_few_points_give_no_interval_and_no_error():
    """A damaged or tiny campaign: a fit over impacts on one or two points has no cluster interval."""
    x = np.array([1.0, 2.0, 3.0, 1.0, 2.0, 3.0])
    y = np.array([0.5, 0.6, 0.7, 0.55, 0.61, 0.72])
    for points in (np.zeros(6), np.array([0, 0, 0, 1, 1, 1])):
        est = polyfit_estimate(x, y, 2, 2, points)
        assert math.isfinite(est.value) and not est.estimable
    exact = polyfit_estimate(x[:3], np.array([0.5, 0.6, 0.7]), 1, 1, np.array([0, 1, 2]))
    assert exact.value == pytest.approx(0.1) and exact.low <= 0.1 <= exact.high  # no residual: zero width


def _energies(share: float, seed: int = 5) -> pd.DataFrame:
    """Impacts whose incident grain holds `share` (+- 0.05) of E_end, plus, at 1 m/s, beds at rest at
    t_end (P undefined) whose few 1e-20 J are all the bed's."""
    rng = np.random.default_rng(seed)
    runs = constructed()
    total = 1e-7 * runs.incident_velocity
    runs["ke_end_j"] = total
    runs["ke_end_incident_j"] = total * np.clip(share + rng.normal(0, 0.05, len(runs)), 0, 1)
    runs["energy_ratio"] = 5.0
    rest = runs.incident_velocity == 1
    runs.loc[rest, ["ke_end_j", "ke_end_incident_j", "energy_ratio"]] = [1e-20, 0.0, math.nan]
    return runs


def test_the_incident_grains_share_of_e_end_is_read_where_p_is_defined():
    row = claims_table(_energies(0.8)).set_index("id").loc["incident_carries_most_energy"]
    assert row.verdict == REPRODUCED
    assert row.measured == pytest.approx(0.8, abs=0.02) and row.n == 120  # the 20 beds at rest left out
    assert row.ci95_low > 0.5
    low = claims_table(_energies(0.3)).set_index("id").loc["incident_carries_most_energy"]
    assert low.verdict == NOT_REPRODUCED and low.ci95_high < 0.5 and "below one half" in low.why
    even = claims_table(_energies(0.5, seed=9)).set_index("id").loc["incident_carries_most_energy"]
    assert even.verdict == NOT_REPRODUCED and even.ci95_low < 0.5 < even.ci95_high
    assert verdicts(claims_table(constructed()))["incident_carries_most_energy"] == NOT_TESTABLE
