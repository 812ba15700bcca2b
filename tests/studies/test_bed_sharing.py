"""studies.bed_sharing: the variance components it reports are those a synthetic campaign was built with."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from studies import bed_sharing as bs


def synthetic_runs(s_bed: float, s_point: float, beds: int, points: int, seed: int = 3) -> pd.DataFrame:
    """A campaign whose N_ej is trend(V_in) + bed offset + point offset + per-impact noise, every point hit
    at each of 7 speeds, on dry and wet beds (independent offsets)."""
    rng = np.random.default_rng(seed)
    rows = []
    for w in (0.0, 0.03):
        for b in range(beds):
            bed_offset = rng.normal(0, s_bed)
            for p in range(points):
                point_offset = rng.normal(0, s_point)
                for v in range(1, 8):
                    rows.append({"incident_velocity": float(v), "moisture": w, "bed_id": f"w{w}-b{b}",
                                 "repeat": b + beds * p, "n_ej": 4.0 * v + bed_offset + point_offset
                                 + rng.normal(0, 0.1)})
    return pd.DataFrame(rows)


def test_point_effects_do_not_count_the_speed_trend():
    runs = synthetic_runs(0.0, 0.0, beds=3, points=2)
    eff = bs.point_effects(runs, "n_ej")
    assert len(eff) == 2 * 3 * 2 and (eff.impacts == 7).all()
    assert eff.effect.abs().max() < 0.2  # only the per-impact noise (sd 0.1) is left, averaged over 7


def test_components_recover_the_spread_they_were_built_with():
    runs = synthetic_runs(s_bed=2.0, s_point=1.0, beds=400, points=3)
    table = bs.sharing_table(runs)
    row = table[(table.observable == "N_ej") & (table.moisture == 0.0)].iloc[0]
    assert row.s_bed == pytest.approx(2.0, rel=0.1)
    assert row.s_point == pytest.approx(1.0, rel=0.1)  # the point sd, plus noise 0.1/sqrt(7) in quadrature
    assert row.p < 1e-6 and row.beds == 400 and row.points == 1200


def test_no_bed_effect_is_estimated_as_zero_and_is_not_significant_in_most_campaigns():
    p_values = []
    for seed in range(40):
        runs = synthetic_runs(s_bed=0.0, s_point=1.0, beds=5, points=2, seed=seed)
        row = bs.sharing_table(runs).iloc[0]
        p_values.append(row.p)
        assert row.s_bed >= 0.0
    # under no bed effect the p-value is uniform: about 5% of campaigns below 0.05
    assert 0 <= np.mean(np.array(p_values) < 0.05) <= 0.2
    assert 0.3 < np.median(p_values) < 0.7


def test_the_unequal_group_estimate_matches_the_textbook_formula():
    effects = pd.Series([1.0, 2.0, 3.0, 10.0, 12.0])
    beds = pd.Series(["a", "a", "a", "b", "b"])
    c = bs.variance_components(effects, beds)
    # group means 2 and 11, grand mean 5.6: MSB = (3*3.6^2 + 2*5.4^2)/1 = 97.2; MSW = (2 + 2)/3
    msb, msw = 97.2, 4.0 / 3.0
    n0 = (5 - (9 + 4) / 5) / 1
    assert c["s_point"] == pytest.approx(math.sqrt(msw))
    assert c["s_bed"] == pytest.approx(math.sqrt((msb - msw) / n0))
    assert c["F"] == pytest.approx(msb / msw)


def test_sharing_penalty():
    assert bs.sharing_penalty(1.0, 0.0, beds=5, points_per_bed=2) == pytest.approx(1.0)
    # no point spread: one bed's mean is off by a whole s_bed instead of s_bed/sqrt(5)
    assert bs.sharing_penalty(0.0, 1.0, beds=5, points_per_bed=2) == pytest.approx(math.sqrt(5))
    own = 1.0 / 5 + 1.0 / 10
    assert bs.sharing_penalty(1.0, 1.0, beds=5, points_per_bed=2) == pytest.approx(math.sqrt((1 + 0.1) / own))


def test_one_bed_cannot_be_split():
    with pytest.raises(ValueError, match="at least 2 beds"):
        bs.variance_components(pd.Series([1.0, 2.0]), pd.Series(["a", "a"]))


def test_markdown_names_the_workspace_and_every_row(tmp_path):
    runs = synthetic_runs(1.0, 1.0, beds=5, points=2)
    text = bs.markdown(bs.sharing_table(runs), tmp_path)
    assert str(tmp_path) in text and text.count("| N_ej |") == 2
