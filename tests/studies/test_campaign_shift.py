"""studies/campaign_shift.py: two runs of a sweep on different packings, compared case by case."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from studies.campaign_shift import markdown, page_summary, pooled_shift, sem_from_interval, shift_table, welch

PAGE = """# Reproduction

### monolayer: spheres

| V_in (m/s) | w (g/g) | impacts | e_r (–) | N_ej (grains) | V_ej launch (m/s) | P (–) |
|---|---|---|---|---|---|---|
| 1 | 0 | 10 | 0.536 [0.387, 0.684] n=10 | 2.50 [1.47, 3.53] n=10 | 0.128 [0.0706, 0.186] n=9 | 6.74 [1.89, 11.6] n=10 |
| 1 | 0.01 | 10 | 0.520 [0.392, 0.647] n=9 | 0.100 [-0.126, 0.326] n=10 | 0.221, n/a (n=1) | 6440 [-3530, 16400] n=10 |

### disks: not this one

| 1 | 0 | 10 | 9 [8, 10] n=10 | 9 [8, 10] n=10 | 9 [8, 10] n=10 | 9 [8, 10] n=10 |
"""


def test_the_page_gives_each_cases_mean_standard_error_and_count(tmp_path):
    page = tmp_path / "reproduction.md"
    page.write_text(PAGE)
    frame = page_summary(page)
    assert len(frame) == 2 and list(frame.moisture) == [0.0, 0.01]
    first = frame.iloc[0]
    assert first.e_r_mean == 0.536 and first.e_r_count == 10
    assert first.e_r_sem == pytest.approx((0.684 - 0.387) / 2 / stats.t.ppf(0.975, 9))
    assert math.isnan(frame.iloc[1].v_ej_mean) and frame.iloc[1].v_ej_count == 0
    with pytest.raises(ValueError, match="no section"):
        page_summary(page, section="### bond")


def test_welch_interval_matches_scipy():
    a, b = np.array([1.0, 2.0, 4.0, 3.0, 5.0]), np.array([2.0, 5.0, 7.0, 4.0, 6.0, 8.0, 3.0])
    sem_a, sem_b = a.std(ddof=1) / math.sqrt(a.size), b.std(ddof=1) / math.sqrt(b.size)
    diff, half, _ = welch(a.mean(), sem_a, a.size, b.mean(), sem_b, b.size)
    ci = stats.ttest_ind(b, a, equal_var=False).confidence_interval(0.95)
    assert diff == pytest.approx(b.mean() - a.mean())
    assert diff - half == pytest.approx(ci.low) and diff + half == pytest.approx(ci.high)
    assert sem_from_interval(0.0, 2.0, 1) != sem_from_interval(0.0, 2.0, 1)  # NaN: no interval of one value


CASES = [(v, w) for v in range(1, 8) for w in (0.0, 0.01, 0.02, 0.03)]


def _campaign(rng, shift: float, spread: float = 0.05) -> pd.DataFrame:
    rows = []
    for v, w in CASES:
        x = rng.normal(0.6 + shift, spread, 10)
        rows.append({"incident_velocity": float(v), "moisture": w, "e_r_mean": x.mean(),
                     "e_r_sem": x.std(ddof=1) / math.sqrt(10), "e_r_count": 10})
    return pd.DataFrame(rows)


def test_the_pooled_shift_covers_no_shift_95_times_in_100_and_finds_a_small_one():
    rng = np.random.default_rng(7)
    covered = 0
    for _ in range(400):
        shift, half = pooled_shift(shift_table(_campaign(rng, 0.0, 0.2), _campaign(rng, 0.0, 0.2)))
        covered += abs(shift) <= half
    assert 0.92 <= covered / 400 <= 0.98
    # e_r's spread over impact points (0.2 on 0.6), 280 impacts a side: the interval is +-5.5% of the
    # mean, so an 8% shift stands out of it
    shift, half = pooled_shift(shift_table(_campaign(rng, 0.0, 0.2), _campaign(rng, 0.05, 0.2)))
    assert shift - half > 0 and shift == pytest.approx(0.05 / 0.6, abs=0.04) and 0.045 < half < 0.065


def test_a_real_shift_is_counted_with_its_sign_and_chance_is_not():
    rng = np.random.default_rng(2)
    cases = CASES

    def campaign(shift: float) -> pd.DataFrame:
        rows = []
        for v, w in cases:
            x = rng.normal(0.6 + shift, 0.05, 10)
            rows.append({"incident_velocity": float(v), "moisture": w, "e_r_mean": x.mean(),
                         "e_r_sem": x.std(ddof=1) / math.sqrt(10), "e_r_count": 10})
        return pd.DataFrame(rows)

    before = campaign(0.0)
    moved = shift_table(before, campaign(0.2))
    assert len(moved) == 28 and moved.excludes_zero.all() and (moved["diff"] > 0).all()
    same = shift_table(before, campaign(0.0))
    assert same.excludes_zero.sum() <= 4
    assert "| e_r | 28 | 28 (28 / 0) |" in markdown(moved)
