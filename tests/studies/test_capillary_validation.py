"""Two-grain pull-apart on the real LIGGGHTS binary: the capillary block every wet campaign run uses.

The bounds are pinned from measurements (docs/capillary_validation.md, `python -m studies.capillary_validation`)
with a little margin:
* force vs the coded law (+ coded viscous term): measured <= 1.5e-13 relative over all 16 cases of the
  table; pinned at 1e-10 (fix print writes 15 digits; one wrong constant or volume rule is >= 1e-7, e.g.
  forgetting LIGGGHTS' 7-digit rounding of surfaceLiquidContentInitial gives 8.6e-8);
* rupture: the bridge is present at the last record below S_c and gone at the first record at or above
  it (records are 0.06% of S_c apart);
* force vs Lian's toroidal bridge (intended volume, 0 <= S <= 0.95 S_c): easo, moisture w = 0.03,
  mean pair: max 17.5%, RMS 11.4%, signed mean +11.3%; easo, paper volume: max 41.2%, RMS 16.8%,
  mean +13.5%.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from campaign.derive import derive_numerics
from campaign.render import render
from studies import capillary_validation as val

CODED_BOUND = 1e-10


def _point(model="easo", bridge_volume="moisture", moisture=0.03):
    return val.wet_point(model=model, bridge_volume=bridge_volume, moisture=moisture)


@pytest.fixture(scope="module")
def easo_mean(tmp_path_factory):
    """easo, moisture mapping, w = 0.03, two mean grains: the campaign's default wet pair."""
    point = _point()
    r1, r2 = val.size_pairs(point)["mean"]
    frame = val.pull_apart(point, r1, r2, tmp_path_factory.mktemp("easo_mean"))
    return point, r1, r2, frame, val.compare(point, r1, r2, frame)


def _ruptures_at_sc(row):
    return row["last_bridge_m"] < row["sc_model_m"] <= row["rupture_m"]


# ---------------------------------------------------------------------------------------------
# without the binary: the deck and the bookkeeping
# ---------------------------------------------------------------------------------------------


def test_deck_reuses_the_campaign_partials():
    point = _point()
    r1, r2 = val.size_pairs(point)["mean"]
    ctx = val.deck_context(point, r1, r2, -1e-7, 1e-3, 1000, 10)
    deck = render("pullapart.in.j2", ctx)
    block = val.capillary_block(point)
    assert "cohesion easo/capillary/viscous" in deck
    assert "fix_modify liquidtransfer integrate stop" in deck
    assert f"surfaceLiquidContentInitial scalar {block.liquid_content:.10g}" in deck
    assert f"maxSeparationDistanceRatio scalar {block.max_separation_ratio:.10g}" in deck
    assert f"timestep {derive_numerics(point).timestep_s:.10g}" in deck
    assert "fix pull mover move linear 0.001 0.0 0.0" in deck
    washino = render("pullapart.in.j2", val.deck_context(_point("washino"), r1, r2, -1e-7, 1e-3, 1000, 10))
    assert "cohesion washino/capillary/viscous modifyLbVolume on" in washino


def test_rupture_detection_on_a_synthetic_record():
    frame = pd.DataFrame({"separation_m": [-1.0, 0.0, 1.0, 2.0, 3.0, 4.0],
                          "force_n": [-5.0, 2.0, 1.0, 0.5, 0.0, 0.0]})
    assert val.rupture_separation_m(frame) == (3.0, 2.0)
    never = pd.DataFrame({"separation_m": [0.0, 1.0], "force_n": [1.0, 1.0]})
    assert math.isnan(val.rupture_separation_m(never)[0])


def test_pull_speed_keeps_viscous_force_negligible():
    point = _point()
    r1, r2 = val.size_pairs(point)["mean"]
    v = val.pull_speed_m_s(point, r1, r2)
    sc = val.pair_volumes(point, r1, r2)["sc_model_m"]
    s = np.linspace(0.0, val.COMPARE_FRACTION * sc, 50)
    share = val.viscous_force_n(val.capillary_block(point), r1, r2, s, v) / val.model_static_force_n(point, r1, r2, s)
    assert share.max() <= val.VISCOUS_TOLERANCE * (1 + 1e-9)


# ---------------------------------------------------------------------------------------------
# with the binary
# ---------------------------------------------------------------------------------------------


@pytest.mark.liggghts
def test_easo_force_is_the_coded_law_and_ruptures_at_sc(easo_mean):
    """(i) easo, w = 0.03 (moisture mapping), equal mean grains."""
    point, r1, r2, frame, row = easo_mean
    assert row["coded_points"] > 1000
    assert row["coded_max_rel_err"] < CODED_BOUND
    # the static law alone is within the viscous share the pull speed allows
    s, f = frame["separation_m"].to_numpy(), frame["force_n"].to_numpy()
    win = (s >= 0) & (s <= val.COMPARE_FRACTION * row["sc_model_m"])
    static = val.model_static_force_n(point, r1, r2, s[win])
    assert np.max(np.abs(f[win] / static - 1)) <= 1.01 * val.VISCOUS_TOLERANCE
    # rupture exactly at S_c, to one record (0.06% of S_c)
    assert _ruptures_at_sc(row), row
    assert row["rupture_m"] / row["sc_model_m"] == pytest.approx(1.0, abs=1e-3)
    assert not row["cut_by_reach"]
    # Newton's third law and a purely axial force
    np.testing.assert_array_equal(np.asarray(frame.attrs["force_on_grain2_n"]), -f)
    assert frame.attrs["max_off_axis_force_n"] == 0.0


@pytest.mark.liggghts
@pytest.mark.parametrize("model,bridge_volume", [("easo", "moisture"), ("washino", "paper")])
def test_extreme_pair_is_not_cut_by_the_reach(tmp_path, model, bridge_volume):
    """(ii) smallest with largest grain: the bridge lives to its own S_c (the reach is not binding)."""
    point = _point(model, bridge_volume)
    r1, r2 = val.size_pairs(point)["extreme"]
    assert r1 == pytest.approx(0.075e-3) and r2 == pytest.approx(0.175e-3)
    row = val.compare(point, r1, r2, val.pull_apart(point, r1, r2, tmp_path))
    assert row["coded_max_rel_err"] < CODED_BOUND
    assert _ruptures_at_sc(row), row
    assert not row["cut_by_reach"]
    assert row["reach_m"] > row["sc_model_m"]


@pytest.mark.liggghts
def test_a_short_reach_does_cut_the_bridge(tmp_path):
    """Negative control for (ii): with maxSeparationDistanceRatio giving a reach of 0.5 S_c the bridge
    breaks at the reach, (ratio - 1)(R1 + R2), and the check reports it."""
    point = _point()
    r1, r2 = val.size_pairs(point)["mean"]
    sc = val.pair_volumes(point, r1, r2)["sc_model_m"]
    ratio = 1.0 + 0.5 * sc / (r1 + r2)
    frame = val.pull_apart(point, r1, r2, tmp_path, max_separation_ratio=ratio)
    row = val.compare(point, r1, r2, frame)
    assert row["cut_by_reach"]
    assert not _ruptures_at_sc(row)
    assert row["last_bridge_m"] < row["reach_m"] <= row["rupture_m"]


@pytest.mark.liggghts
def test_bridge_formation_on_approach(tmp_path):
    """(iii) grains placed at 0.5 S_c that never touched: easo has no bridge, washino has one."""
    out = {}
    for model in ("easo", "washino"):
        point = _point(model)
        r1, r2 = val.size_pairs(point)["mean"]
        gap = 0.5 * val.pair_volumes(point, r1, r2)["sc_model_m"]
        out[model] = val.approach_test(point, r1, r2, gap, tmp_path / model)
    assert out["easo"]["force_n"] == 0.0 and not out["easo"]["bridge_formed"]
    assert out["easo"]["coded_force_if_bridge_n"] > 0  # a bridge would have pulled
    w = out["washino"]
    assert w["bridge_formed"] and w["force_all_steps_equal"]
    assert w["force_n"] == pytest.approx(w["expected_n"], rel=CODED_BOUND)


@pytest.mark.liggghts
def test_easo_against_lian_default_pair(easo_mean):
    """(iv) easo, moisture w = 0.03, mean pair vs Lian's toroidal bridge: measured max 17.5%, RMS 11.4%,
    signed mean +11.3% (easo stronger) over 0 <= S <= 0.95 S_c."""
    *_, row = easo_mean
    assert row["lian_skipped"] == 0 and row["lian_points"] > 1000
    assert row["lian_max_rel_err"] < 0.19
    assert row["lian_rms_rel_err"] < 0.125
    assert 0.10 < row["lian_mean_rel_err"] < 0.125
    assert row["rupture_over_sc_intended"] == pytest.approx(1.0, abs=1e-3)


@pytest.mark.liggghts
def test_easo_against_lian_paper_volume(tmp_path):
    """(iv) easo with the paper's volume, mean pair: measured max 41.2%, RMS 16.8%, mean +13.5%."""
    point = _point("easo", "paper")
    r1, r2 = val.size_pairs(point)["mean"]
    row = val.compare(point, r1, r2, val.pull_apart(point, r1, r2, tmp_path))
    assert row["volume_ratio_model_intended"] == pytest.approx(1.0, rel=1e-6)
    assert row["lian_skipped"] == 0
    assert row["lian_max_rel_err"] < 0.44
    assert row["lian_rms_rel_err"] < 0.18
    assert 0.12 < row["lian_mean_rel_err"] < 0.15
