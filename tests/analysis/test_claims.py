"""The paper's statements as checks, on constructed runs tables whose trends are known."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.claims import (
    CLAIMS,
    CONTRADICTED,
    LINEAR_MARGIN,
    NOT_REPRODUCED,
    NOT_SHOWN,
    NOT_TESTABLE,
    REPRODUCED,
    VERDICTS,
    Estimate,
    claims_table,
    claims_text,
    curvature_share,
    mean_estimate,
    median_estimate,
    min_detectable_effect,
    paired_differences,
    points_needed,
    points_of,
    polyfit_estimate,
    spread_trend,
    verdict_range,
    verdict_sign,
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
    assert got["n_ej_falls_with_w"] == CONTRADICTED
    assert got["crater_depth_rises_with_w"] == NOT_TESTABLE
    row = table.set_index("id").loc["n_ej_falls_with_w"]
    assert row.measured == pytest.approx(5.0, abs=0.6) and row.ci95_low > 0 and row.n == 70
    assert "other side of zero" in row.why
    assert "crater_depth_m" in table.set_index("id").loc["crater_depth_rises_with_w"].why


def test_every_claim_has_a_row_and_the_required_columns():
    table = claims_table(constructed())
    assert list(table.id) == [c.id for c in CLAIMS]
    assert {"statement", "observable", "test", "measured", "ci95_low", "ci95_high", "n", "paper", "verdict",
            "why", "se", "df", "min_detectable_effect", "points_needed"} <= set(table.columns)
    assert set(table.verdict) <= set(VERDICTS) and NOT_REPRODUCED not in VERDICTS
    assert table.id.is_unique


def test_flat_and_range_verdicts_follow_the_interval():
    got = verdicts(claims_table(constructed()))
    assert got["v_ej_dry_03_launch"] == REPRODUCED  # 0.3 +- 0.02 per impact
    assert got["v_ej_flat_launch"] == REPRODUCED
    assert got["v_ej_wet_range_launch"] == CONTRADICTED  # 0.3 is outside 0.1-0.15
    assert got["v_ej_wet_drop_launch"] == NOT_SHOWN  # no detectable drop: undecided, not against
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
    assert low.verdict == CONTRADICTED and low.ci95_high < 0.5 and "below one half" in low.why
    even = claims_table(_energies(0.5, seed=9)).set_index("id").loc["incident_carries_most_energy"]
    assert even.verdict == NOT_SHOWN and even.ci95_low < 0.5 < even.ci95_high
    assert verdicts(claims_table(constructed()))["incident_carries_most_energy"] == NOT_TESTABLE


# --------------------------------------------------------------------------- three-way verdicts


def test_a_direction_and_a_range_have_three_verdicts():
    def est(low, high):
        return Estimate((low + high) / 2, low, high, 30, 10)

    assert verdict_sign(est(0.1, 0.3), +1)[0] == REPRODUCED
    assert verdict_sign(est(0.1, 0.3), -1)[0] == CONTRADICTED
    assert verdict_sign(est(-0.1, 0.3), +1)[0] == NOT_SHOWN and verdict_sign(est(-0.1, 0.3), -1)[0] == NOT_SHOWN
    assert verdict_range(est(0.52, 0.58), 0.5, 0.6)[0] == REPRODUCED
    assert verdict_range(est(0.62, 0.7), 0.5, 0.6)[0] == CONTRADICTED
    assert verdict_range(est(0.55, 0.65), 0.5, 0.6)[0] == NOT_SHOWN  # holds 0.58 and 0.63
    assert verdict_sign(Estimate(0.2, math.nan, math.nan, 2), +1)[0] == NOT_TESTABLE


def _dry_v_ej(level, slope, noise, seed=1, points=10):
    """Dry impacts at V_in 1..7 on `points` points: V_ej = level + slope (V_in - 4) + noise."""
    rng = np.random.default_rng(seed)
    rows = [{"incident_velocity": float(v), "moisture": 0.0, "repeat": r,
             "v_ej_launch": level + slope * (v - 4) + rng.normal(0, noise)} for v in range(1, 8) for r in range(points)]
    return pd.DataFrame(rows)


def test_flatness_is_reproduced_contradicted_or_not_shown():
    def flat(runs):
        return claims_table(runs).set_index("id").loc["v_ej_flat_launch"]

    assert flat(_dry_v_ej(0.3, 0.0, 0.01)).verdict == REPRODUCED
    assert flat(_dry_v_ej(0.3, 0.03, 0.01)).verdict == CONTRADICTED  # 0.18 over 6 m/s against +-0.06
    undecided = flat(_dry_v_ej(0.3, 0.01, 0.1, points=4))
    assert undecided.verdict == NOT_SHOWN and undecided.ci95_low < 0.06 < undecided.ci95_high


def test_detectable_effect_and_points_needed_follow_their_formula():
    from scipy import stats

    runs = _dry_v_ej(0.3, 0.0, 0.05, seed=3)
    runs["e_r"] = 0.55 + 0.001 * runs.incident_velocity + np.random.default_rng(4).normal(0, 0.05, len(runs))
    row = claims_table(runs).set_index("id").loc["e_r_rises_with_v"]
    assert row.df == 9 and row.n_points == 10
    factor = stats.t.ppf(0.975, 9) + stats.t.ppf(0.8, 9)
    assert row.min_detectable_effect == pytest.approx(factor * row.se)
    assert row.ci95_high - row.measured == pytest.approx(stats.t.ppf(0.975, 9) * row.se)
    if row.verdict == NOT_SHOWN:  # the points at which the observed slope is the detectable one
        need = int(row.points_needed)
        est = Estimate(row.measured, row.ci95_low, row.ci95_high, int(row.n), 10, row.se, 9.0, (0.0,))
        at = (stats.t.ppf(0.975, need - 1) + stats.t.ppf(0.8, need - 1)) * row.se * math.sqrt(10 / need)
        before = (stats.t.ppf(0.975, need - 2) + stats.t.ppf(0.8, need - 2)) * row.se * math.sqrt(10 / (need - 1))
        assert at <= abs(row.measured) < before and points_needed(est) == need
    assert row.verdict == NOT_SHOWN and row.points_needed > 10
    assert math.isnan(min_detectable_effect(None)) and math.isnan(points_needed(Estimate(0.0, -1, 1, 30, 10, 0.5, 9)))


def test_claims_text_says_what_would_decide_an_undecided_row():
    text = claims_text(claims_table(_dry_v_ej(0.3, 0.01, 0.1, points=4)))
    assert "Detectable at this n:" in text and "points would decide it" in text


# --------------------------------------------------------------------------- statistics fitted to their data


def _energy_pairs(wet_over_dry, seed=2, outlier=False, points=10):
    """Dry and wet impacts at V_in 1, 2, 6, 7: E_end lognormal per pair, wet = dry * `wet_over_dry` at
    the two lowest V_in (1 at the others) times lognormal noise; P = E_in / E_end. `outlier`: one wet
    impact at 1 m/s nearly at rest (E_end 2.7e-14 J, P ~ 4e5), the faithful study's tail."""
    rng = np.random.default_rng(seed)
    rows = []
    for v in (1.0, 2.0, 6.0, 7.0):
        e_in = 1e-8 * v * v
        for r in range(points):
            dry = e_in / 3 * math.exp(rng.normal(0, 0.3))
            factor = wet_over_dry if v < 3 else 1.0
            for w, e_end in ((0.0, dry), (0.03, dry * factor * math.exp(rng.normal(0, 0.2)))):
                if outlier and w and v == 1.0 and r == 0:
                    e_end = 2.7e-14
                rows.append({"incident_velocity": v, "moisture": w, "repeat": r, "ke_end_j": e_end,
                             "energy_ratio": e_in / e_end})
    return pd.DataFrame(rows)


def test_p_and_e_end_as_log_ratios_and_sign_tests():
    def rows(runs):
        return claims_table(runs).set_index("id")

    true = rows(_energy_pairs(0.5, outlier=True))  # moisture halves E_end at low V_in: P rises
    for cid in ("p_low_v_rises_with_w", "e_end_low_v_falls_with_w"):
        assert true.loc[f"{cid}_log", "verdict"] == REPRODUCED and true.loc[f"{cid}_sign", "verdict"] == REPRODUCED
    clean = rows(_energy_pairs(0.5)).loc["p_low_v_rises_with_w_log"]
    assert clean.measured == pytest.approx(math.log(2), abs=0.2) and clean.n == 20 and clean.n_points == 10
    assert "of 10 points above zero" in true.loc["p_low_v_rises_with_w_sign", "why"]
    false = rows(_energy_pairs(2.0))  # moisture doubles E_end: P falls, against the paper
    for cid in ("p_low_v_rises_with_w", "e_end_low_v_falls_with_w"):
        assert false.loc[f"{cid}_log", "verdict"] == CONTRADICTED and false.loc[f"{cid}_sign", "verdict"] == CONTRADICTED
    none = rows(_energy_pairs(1.0, seed=5))  # no effect
    for cid in ("p_low_v_rises_with_w", "e_end_low_v_falls_with_w", "p_high_v_falls_with_w"):
        assert none.loc[f"{cid}_log", "verdict"] == NOT_SHOWN and none.loc[f"{cid}_sign", "verdict"] == NOT_SHOWN
    # the raw difference of P is decided by the one bed nearly at rest; the log ratio and the sign test are not
    raw = rows(_energy_pairs(1.0, seed=5, outlier=True))
    assert raw.loc["p_low_v_rises_with_w", "measured"] > 1e4
    assert raw.loc["p_low_v_rises_with_w_sign", "verdict"] == NOT_SHOWN
    assert math.isnan(raw.loc["p_low_v_rises_with_w_sign", "min_detectable_effect"])  # order statistics: no se


def test_the_sign_tests_interval_is_the_order_statistics():
    values = pd.Series(np.arange(10.0), index=pd.Index(range(10), name="repeat"))
    est = median_estimate(values, points_of(values))
    assert (est.value, est.low, est.high, est.points) == (4.5, 1.0, 8.0, 10)  # x_(2), x_(9): coverage 97.9%
    assert not median_estimate(values[:5], points_of(values[:5])).estimable  # 5 points: at best 93.75%


def _spread_runs(sd_of_v, mean_of_v, seed=3, points=10):
    rng = np.random.default_rng(seed)
    rows = [{"incident_velocity": float(v), "moisture": 0.0, "repeat": r,
             "n_ej": mean_of_v(v) + sd_of_v(v) * rng.normal()} for v in range(1, 8) for r in range(points)]
    return pd.DataFrame(rows)


def test_spread_as_cv_has_its_own_rows_and_three_verdicts():
    def rows(runs):
        t = claims_table(runs).set_index("id")
        return t.loc["spread_falls_with_v_n_ej", "verdict"], t.loc["spread_cv_falls_with_v_n_ej", "verdict"]

    # a count: SD grows with the mean (sqrt), CV falls: SD contradicted, CV reproduced
    assert rows(_spread_runs(lambda v: 2 * math.sqrt(3 * v), lambda v: 3.0 * v)) == (CONTRADICTED, REPRODUCED)
    # SD constant while the mean falls: the CV rises, against the paper
    assert rows(_spread_runs(lambda v: 1.0, lambda v: 20.0 - 2 * v))[1] == CONTRADICTED
    # CV constant, few points: undecided
    assert rows(_spread_runs(lambda v: 0.3 * 3 * v, lambda v: 3.0 * v, points=4))[1] == NOT_SHOWN


def test_v_ej_about_03_also_over_the_higher_speeds():
    runs = _dry_v_ej(0.3, 0.0, 0.01)
    runs.loc[runs.incident_velocity < 3, "v_ej_launch"] = 0.1
    got = verdicts(claims_table(runs))
    assert got["v_ej_dry_03_launch_v3"] == REPRODUCED and got["v_ej_dry_03_launch"] == CONTRADICTED
    assert verdicts(claims_table(_dry_v_ej(0.2, 0.0, 0.01)))["v_ej_dry_03_launch_v3"] == CONTRADICTED
    assert verdicts(claims_table(_dry_v_ej(0.25, 0.0, 0.05, points=3)))["v_ej_dry_03_launch_v3"] == NOT_SHOWN


def _n_ej_runs(curve, noise, w=0.0, points=10, seed=6):
    rng = np.random.default_rng(seed)
    rows = [{"incident_velocity": float(v), "moisture": w, "repeat": r, "n_ej": curve(v) + rng.normal(0, noise)}
            for v in range(1, 8) for r in range(points)]
    return pd.DataFrame(rows)


def test_curvature_share_is_the_midpoint_departure_over_the_rise():
    x = np.repeat(np.arange(1.0, 8.0), 3)
    assert curvature_share(x, x ** 2).value == pytest.approx(9 / 48)  # sag (7-1)^2/4 = 9 over a rise of 48
    assert curvature_share(x, 2 + 3 * x).value == pytest.approx(0.0, abs=1e-9)


def test_linearity_by_a_margin_three_ways_dry_and_wet():
    def dry(runs):
        return verdicts(claims_table(runs))["n_ej_dry_linear_margin"]

    def wet(runs):
        both = pd.concat([runs.assign(moisture=0.0), runs.assign(moisture=0.03)])
        return verdicts(claims_table(both))["n_ej_wet_nonlinear_margin"]

    linear, curved = (lambda v: 3.0 * v), (lambda v: 0.8 * v * v)
    assert dry(_n_ej_runs(linear, 1.0)) == REPRODUCED and wet(_n_ej_runs(linear, 1.0)) == CONTRADICTED
    assert dry(_n_ej_runs(curved, 1.0)) == CONTRADICTED and wet(_n_ej_runs(curved, 1.0)) == REPRODUCED
    noisy = _n_ej_runs(lambda v: 3.0 * v + 0.1 * v * v, 6.0, points=4)
    assert dry(noisy) == NOT_SHOWN and wet(noisy) == NOT_SHOWN
    assert LINEAR_MARGIN == 0.1 and "+-0.1" in CLAIMS[[c.id for c in CLAIMS].index("n_ej_dry_linear_margin")].paper


def test_returned_fraction_row_is_a_paired_difference():
    runs = constructed()
    runs["returned_fraction"] = 0.1 + np.where(runs.moisture > 0, 0.1, 0.0)
    runs["returned_fraction"] += np.random.default_rng(1).normal(0, 0.01, len(runs))
    assert verdicts(claims_table(runs))["returned_fraction_rises_with_w"] == REPRODUCED
    runs["returned_fraction"] = 0.2 - np.where(runs.moisture > 0, 0.1, 0.0)
    assert verdicts(claims_table(runs))["returned_fraction_rises_with_w"] == CONTRADICTED


def test_the_pulled_back_fraction_within_a_bridges_reach_has_three_verdicts():
    runs = constructed()
    noise = np.random.default_rng(2).normal(0, 0.02, len(runs))
    for effect, verdict in ((0.2, REPRODUCED), (-0.2, CONTRADICTED), (0.0, NOT_SHOWN)):
        runs["rose_pulled_back_fraction"] = 0.3 + np.where(runs.moisture > 0, effect, 0.0) + noise
        assert verdicts(claims_table(runs))["rose_pulled_back_fraction_rises_with_w"] == verdict, effect


def test_crater_depth_given_a_crater_and_the_largest_fall_decide_what_a_zero_depth_cannot():
    """Dry impacts all leave a crater; wet ones a deeper crater in a third of the points and, in the
    rest, a hole under the threshold (depth 0). The depth's paired difference mixes the two and falls;
    the depth given a crater and the largest fall both rise; with no wet crater at all, the depth given
    a crater has no pair and is not testable."""
    rng = np.random.default_rng(4)
    rows = []
    for v in (1.0, 3.0, 5.0, 7.0):
        for r in range(9):
            dry = 0.5e-3 + rng.normal(0, 2e-5)
            wet = dry * 1.2 + rng.normal(0, 2e-5)
            found = r % 3 == 0
            rows += [{"incident_velocity": v, "moisture": 0.0, "repeat": r, "crater_depth_m": dry,
                      "crater_depth_given_m": dry, "largest_fall_m": dry},
                     {"incident_velocity": v, "moisture": 0.03, "repeat": r, "crater_depth_m": wet if found else 0.0,
                      "crater_depth_given_m": wet if found else math.nan, "largest_fall_m": wet}]
    runs = pd.DataFrame(rows)
    got = verdicts(claims_table(runs))
    assert got["crater_depth_rises_with_w"] == CONTRADICTED
    assert got["crater_depth_given_rises_with_w"] == REPRODUCED
    assert got["largest_fall_rises_with_w"] == REPRODUCED
    runs.loc[runs.moisture > 0, "crater_depth_given_m"] = math.nan
    runs.loc[runs.moisture > 0, "largest_fall_m"] = runs.loc[runs.moisture == 0, "largest_fall_m"].to_numpy() \
        + rng.normal(0, 5e-5, int((runs.moisture > 0).sum()))
    got = verdicts(claims_table(runs))
    assert got["crater_depth_given_rises_with_w"] == NOT_TESTABLE
    assert got["largest_fall_rises_with_w"] == NOT_SHOWN


# --------------------------------------------------------------------------- pairing on every axis


def _two_axis(column, dry_carries, effects, points=6, seed=8):
    """Dry and wet impacts at V_in 2, 5 on `points` points at two values of a setting `column`, wet
    N_ej = dry N_ej (of the same point, V_in and, when the dry runs carry it, the same setting) +
    effects[value]. `dry_carries`: the dry runs are run at each value (an angle); else once, with the
    setting empty (a Bond number only wet runs have)."""
    rng = np.random.default_rng(seed)
    rows = []
    for v in (2.0, 5.0):
        for r in range(points):
            dry_n = {k: 10 * v + 3 * r + 20 * i + rng.normal(0, 0.3) for i, k in enumerate(effects)}
            for i, (k, effect) in enumerate(effects.items()):
                if dry_carries or i == 0:
                    rows.append({"incident_velocity": v, "moisture": 0.0, "repeat": r,
                                 column: k if dry_carries else math.nan,
                                 "n_ej": dry_n[k] if dry_carries else dry_n[next(iter(effects))]})
                base = dry_n[k] if dry_carries else dry_n[next(iter(effects))]
                rows.append({"incident_velocity": v, "moisture": 0.03, "repeat": r, column: k,
                             "n_ej": base + effect + rng.normal(0, 0.3)})
    return pd.DataFrame(rows)


@pytest.mark.parametrize("column,dry_carries", [("impact.angle_deg", True), ("liquid.target_bond_number", False)])
def test_pairs_match_every_other_axis_and_claims_equal_the_subsets(column, dry_carries):
    effects = {30.0: -10.0, 60.0: 2.0} if dry_carries else {1.0: -10.0, 10.0: 2.0}
    runs = _two_axis(column, dry_carries, effects)
    diff = paired_differences(runs, "n_ej", 0.03)
    assert len(diff) == 2 * 2 * 6 and column in diff.index.names
    for value, effect in effects.items():
        mine = diff[diff.index.get_level_values(column) == value]
        assert mine.mean() == pytest.approx(effect, abs=0.3)  # each wet run met its own dry run
        subset = runs[(runs[column] == value) | ((runs.moisture == 0) & runs[column].isna())]
        alone = paired_differences(subset, "n_ej", 0.03)
        assert sorted(alone.to_numpy()) == pytest.approx(sorted(mine.to_numpy()))
        sub_row = claims_table(subset).set_index("id").loc["n_ej_falls_with_w"]
        assert sub_row.measured == pytest.approx(mean_estimate(alone, points_of(alone)).value)
        assert sub_row.verdict == (REPRODUCED if effect < 0 else CONTRADICTED)
    whole = claims_table(runs).set_index("id").loc["n_ej_falls_with_w"]
    pooled = mean_estimate(diff, points_of(diff))
    assert whole.measured == pytest.approx(pooled.value) and whole.n == 24
    assert whole.measured == pytest.approx(np.mean(list(effects.values())), abs=0.3)  # both axes' pairs, not one


def test_a_dry_partner_that_no_shared_axis_tells_apart_is_left_unpaired():
    runs = _two_axis("impact.angle_deg", True, {30.0: -10.0, 60.0: 2.0})
    runs.loc[runs.moisture > 0, "impact.angle_deg"] = 45.0  # wet at an angle no dry run has
    with pytest.warns(RuntimeWarning, match="ambiguous"):
        assert len(paired_differences(runs, "n_ej", 0.03)) == 0


def test_wet_nonlinearity_by_lack_of_fit_three_ways_and_a_threshold_counts():
    """A threshold (nothing ejected below 4 m/s, then a steady rise) is nonlinear though its best
    quadratic is nearly straight at the ends; a line is shown linear; four noisy points decide nothing."""
    def wet(runs):
        both = pd.concat([runs.assign(moisture=0.0), runs.assign(moisture=0.03)])
        row = claims_table(both).set_index("id").loc["n_ej_wet_nonlinear_lack_of_fit"]
        return row.verdict, row

    threshold = _n_ej_runs(lambda v: 4.0 * max(v - 4.0, 0.0), 0.5)
    verdict, row = wet(threshold)
    assert verdict == REPRODUCED and (row.ci95_low > LINEAR_MARGIN or row.ci95_high < -LINEAR_MARGIN)
    assert "Hotelling p" in row.why and row.n_points == 10
    assert wet(_n_ej_runs(lambda v: 3.0 * v, 0.5))[0] == CONTRADICTED
    assert wet(_n_ej_runs(lambda v: 3.0 * v + 0.1 * v * v, 6.0, points=4))[0] == NOT_SHOWN
    assert wet(_n_ej_runs(lambda v: 3.0 * v, 0.5).query("incident_velocity < 3"))[0] == NOT_TESTABLE


def test_lack_of_fit_departures_are_shares_of_the_rise_and_its_test_sees_them():
    from analysis.lack_of_fit import lack_of_fit

    x = np.repeat([1.0, 5.0, 7.0], 6)
    points = np.tile(np.arange(6), 3)
    bump = np.where(x == 5.0, 3.0, 0.0)  # the middle level 3 above an otherwise straight 2 x
    offsets = np.random.default_rng(4).normal(0, 0.1, 18)
    fit = lack_of_fit(x, 2 * x + bump + offsets, points)
    line = lack_of_fit(x, 2 * x + offsets, points)
    # the line through (1, 2), (5, 13), (7, 14) and its departures, by hand
    design = np.column_stack([np.ones(3), [1.0, 5.0, 7.0]])
    means = np.array([2.0, 13.0, 14.0])
    coef = np.linalg.lstsq(design, means, rcond=None)[0]
    assert fit.share == pytest.approx((means - design @ coef) / (coef[1] * 6), abs=0.03)
    assert fit.p_value < 0.01 < line.p_value and np.abs(line.share).max() < 0.05
    assert lack_of_fit(x[x < 6], (2 * x)[x < 6], points[x < 6]) is None
