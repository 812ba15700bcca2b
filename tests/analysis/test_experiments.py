"""The dry splash numbers against laboratory measurements, on constructed impact tables whose case
means and intervals are known by hand."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis import report as R
from analysis.experiments import (
    LABEL,
    LAWS,
    MEASUREMENTS,
    Measurement,
    RestitutionLaw,
    at_speed,
    dry_cases,
    experiments_table,
    experiments_text,
)
from analysis.tables import write_frame

SPREAD = 0.03
"""Each dry case holds mean - SPREAD, mean, mean + SPREAD: standard deviation SPREAD exactly."""
HALF = stats.t.ppf(0.975, 2) * SPREAD / math.sqrt(3)  # the 95% half-width of every dry case


def e_r(v: float) -> float:
    return 0.40 + 0.05 * v


def n_ej(v: float) -> float:
    return 2.0 * v


def constructed(velocities=(1, 2, 3, 4, 5), angle: float | None = 11.5) -> pd.DataFrame:
    """Dry cases with e_r = 0.4 + 0.05 V, N_ej = 2 V, V_ej = 0.3 (+- SPREAD over three repeats),
    and wet cases whose numbers are absurd, so that any wet row reaching a mean shows."""
    rows = []
    for v in velocities:
        for rep, dev in enumerate((-SPREAD, 0.0, SPREAD)):
            rows.append({"incident_velocity": float(v), "moisture": 0.0, "repeat": rep,
                         "e_r": e_r(v) + dev, "n_ej": n_ej(v) + dev, "v_ej": 0.3 + dev})
            rows.append({"incident_velocity": float(v), "moisture": 0.02, "repeat": rep,
                         "e_r": 9.0, "n_ej": 900.0, "v_ej": 9.0})
    runs = pd.DataFrame(rows)
    if angle is not None:
        runs["impact.incident_angle_deg"] = angle
    return runs


def row(table: pd.DataFrame, source: str, observable: str, speed: float | None = None) -> pd.Series:
    sel = (table.source == source) & (table.observable == observable)
    if speed is not None:
        sel &= np.isclose(table.incident_speed_m_s, speed)
    assert sel.sum() == 1, (source, observable, speed)
    return table[sel].iloc[0]


def test_interpolation_is_exact_between_the_bracketing_cases():
    """Rice et al. medium sand at 3.3 m/s: 0.7 of the 3 m/s case and 0.3 of the 4 m/s one, the
    interval bounds interpolated alike."""
    table = experiments_table(constructed())
    r = row(table, "rice1995_medium", "e_r")
    expect = 0.7 * e_r(3) + 0.3 * e_r(4)
    assert expect == pytest.approx(0.565)
    assert r.campaign_mean == pytest.approx(expect)
    assert r.campaign_ci95_low == pytest.approx(expect - HALF)
    assert r.campaign_ci95_high == pytest.approx(expect + HALF)
    assert r.campaign_n == 6
    assert r.experiment_value == 0.56 and r.difference == pytest.approx(expect - 0.56)
    assert "interpolated between V_in = 3 and 4 m/s" in r.note
    n = row(table, "rice1995_medium", "n_ej")
    assert n.campaign_mean == pytest.approx(6.6) and n.experiment_value == 2.88
    assert row(table, "rice1995_fine", "v_ej").campaign_mean == pytest.approx(0.3)


def test_at_a_campaign_speed_the_case_itself():
    cases = dry_cases(constructed(), "e_r")
    est, how = at_speed(cases, 3.0, "e_r")
    assert est.value == pytest.approx(e_r(3)) and est.n == 3
    assert (est.low, est.high) == (pytest.approx(e_r(3) - HALF), pytest.approx(e_r(3) + HALF))
    assert how == "campaign at V_in = 3 m/s"


def test_interpolated_interval_is_conservative_for_unequal_spreads():
    """The interpolated half-width is the interpolation of the two half-widths, never narrower
    than the half-width of the interpolated mean of independent estimates."""
    runs = constructed(velocities=(3, 4))
    wide = (runs.incident_velocity == 4) & (runs.moisture == 0)
    runs.loc[wide, "e_r"] = e_r(4) + np.array([-3, 0, 3]) * SPREAD
    est, _ = at_speed(dry_cases(runs, "e_r"), 3.5, "e_r")
    half = (est.high - est.low) / 2
    assert half == pytest.approx(0.5 * HALF + 0.5 * 3 * HALF)
    assert half >= math.hypot(0.5 * HALF, 0.5 * 3 * HALF)


def test_outside_the_campaign_range_nothing_is_extrapolated():
    table = experiments_table(constructed(velocities=(3, 4, 5)))
    for source, obs in (("beladjine2007", "e_r"), ("rice1995_coarse", "n_ej")):  # 26 m/s; 2.73 m/s < 3
        r = row(table, source, obs)
        assert math.isnan(r.campaign_mean) and math.isnan(r.campaign_ci95_low) and math.isnan(r.difference)
        assert r.campaign_n == 0
        assert "outside the campaign's V_in range (3-5 m/s)" in r.note
    assert row(table, "rice1995_fine", "e_r").campaign_mean == pytest.approx(0.21 * e_r(3) + 0.79 * e_r(4))


def test_only_dry_rows_enter():
    runs = constructed()
    table = experiments_table(runs)
    assert table.campaign_mean.max() < 9  # the wet rows hold 9 and 900
    dry_only = experiments_table(runs[runs.moisture == 0])
    pd.testing.assert_frame_equal(table, dry_only)
    assert dry_cases(runs, "n_ej")[2.0].value == pytest.approx(4.0)


def test_every_row_labelled_and_every_experiment_present():
    table = experiments_table(constructed())
    assert (table.label == LABEL).all()
    assert LABEL == "as tabulated in public splash-model code, not read in the primary source"
    measured = {(m.source, obs) for m in MEASUREMENTS for obs in m.values()}
    assert measured == {(s, o) for s, o in zip(table.source, table.observable) if not s.endswith("_law")}
    assert len(measured) == 3 * 3 + 1 + 1  # Rice x3 (e_r, N_ej, V_ej), Willetts & Rice e_r, Beladjine e_r
    for law in LAWS:
        assert (table.source == law.source).sum() == 5  # one row per campaign V_in
    assert table.citation.str.contains("Rice, Willetts & McEwan 1995, Sedimentology 42").any()
    assert table.citation.str.contains("Phys. Rev. E 75, 061305").any()
    assert {"source", "label", "condition", "experiment_value", "campaign_mean", "campaign_ci95_low",
            "campaign_ci95_high", "difference", "note"} <= set(table.columns)
    w = row(table, "willetts_rice1989", "e_r")
    assert (w.experiment_value, w.experiment_sd, w.incident_speed_m_s, w.incident_angle_deg) == (0.61, 0.14, 3.56, 11.7)
    assert row(table, "rice1995_medium", "v_ej").quantity == "V_ej (m/s)"
    assert LABEL in experiments_text(table)


def test_notes_name_the_angle_mismatch_and_the_bead_bed():
    table = experiments_table(constructed())
    assert "angle mismatch: measured at 14.6 deg, campaign at 11.5 deg" in row(table, "rice1995_coarse", "e_r").note
    assert "angle" not in row(table, "rice1995_medium", "e_r").note.replace("interpolated", "")
    assert "bead bed" in row(table, "beladjine2007", "e_r").note
    law = row(table, "beladjine2007_law", "e_r", 2.0)
    assert "bead bed" in law.note and "law evaluated at the campaign's angle 11.5 deg" in law.note


def test_laws_evaluated_at_the_campaign_angle_and_each_speed():
    table = experiments_table(constructed())
    # by hand: sin(11.5 deg) = 0.199368
    chen = row(table, "chen2019_law", "e_r", 3.0)
    assert chen.experiment_value == pytest.approx(0.62 + 0.0084 * 3 - 0.63 * 0.199368, abs=1e-6)
    assert chen.experiment_value == pytest.approx(0.519598, abs=1e-6)
    assert chen.campaign_mean == pytest.approx(e_r(3)) and chen.incident_angle_deg == 11.5
    assert chen.difference == pytest.approx(e_r(3) - 0.519598, abs=1e-6)
    bel = row(table, "beladjine2007_law", "e_r", 5.0)
    assert bel.experiment_value == pytest.approx(0.87 - 0.72 * 0.199368, abs=1e-6)  # 0.726455
    # the campaign's own angle, not 11.5, when it ran another
    steep = row(experiments_table(constructed(angle=30.0)), "chen2019_law", "e_r", 1.0)
    assert steep.experiment_value == pytest.approx(0.62 + 0.0084 - 0.63 * 0.5) and steep.incident_angle_deg == 30
    law = RestitutionLaw("x", "X 2000", "sand", 1.0, 0.1, 0.5)
    assert law.e_r(2.0, 30.0) == pytest.approx(1.0 + 0.2 - 0.25) and law.formula == "e = 1 + 0.1 U - 0.5 sin(theta)"


def test_several_angles_keep_the_papers_and_no_angle_assumes_it():
    runs = pd.concat([constructed(angle=11.5), constructed(angle=20.0).assign(e_r=5.0)])
    r = row(experiments_table(runs), "rice1995_medium", "e_r")
    assert r.campaign_mean == pytest.approx(0.565) and "11.5 deg only" in r.note
    r = row(experiments_table(constructed(angle=None)), "rice1995_medium", "e_r")
    assert r.campaign_mean == pytest.approx(0.565) and "angle not recorded" in r.note


def test_missing_values_and_too_few_values_are_said():
    runs = constructed()
    runs.loc[(runs.incident_velocity == 4) & (runs.moisture == 0) & (runs.repeat > 0), "e_r"] = np.nan
    r = row(experiments_table(runs), "rice1995_medium", "e_r")
    assert r.campaign_mean == pytest.approx(0.7 * e_r(3) + 0.3 * (e_r(4) - SPREAD))
    assert math.isnan(r.campaign_ci95_low) and "no interval at 4 m/s" in r.note
    r = row(experiments_table(runs.drop(columns="v_ej")), "rice1995_medium", "v_ej")
    assert math.isnan(r.campaign_mean) and "no v_ej at 3, 4 m/s" in r.note
    empty = experiments_table(pd.DataFrame(columns=["incident_velocity", "moisture", "e_r"]))
    assert len(empty) == 11 + len(LAWS) and empty.campaign_mean.isna().all()
    assert (empty.note.str.contains("no finished dry impacts")).all()
    assert row(empty, "beladjine2007_law", "e_r").experiment_value == pytest.approx(0.726455, abs=1e-6)


def test_custom_measurement_and_table_round_trip(tmp_path):
    m = Measurement("mine", "Me 2024", "medium sand", 11.5, 2.5, n_ej=4.0)
    table = experiments_table(constructed(), measurements=(m,), laws=())
    assert list(table.observable) == ["n_ej"] and row(table, "mine", "n_ej").campaign_mean == pytest.approx(5.0)
    write_frame(experiments_table(constructed()), tmp_path, "experiments")
    back = pd.read_csv(tmp_path / "experiments.csv")
    assert len(back) == 11 + 5 * len(LAWS) and (back.label == LABEL).all()


def test_report_section_shows_the_table_and_the_label(tmp_path):
    ws = tmp_path / "ws"
    write_frame(experiments_table(constructed()), ws / "tables", "experiments")
    text = R.render_report(ws)
    section = text[text.index("<h2>Against experiments"):text.index("<h2>Figures")]
    assert LABEL in section
    assert section.count("<tr>") == 1 + 11 + 5 * len(LAWS)
    assert "0.565 [" in section and "n = 6" in section and "outside the campaign&#39;s V_in range" in section
    assert "Rice, Willetts &amp; McEwan 1995" in section and "0.610 ± 0.14" in section
    assert "tables/experiments.csv" in text.split("<h2>Tables")[1]
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "No experiments table yet" in R.render_report(empty)
