"""studies/ladder_sizing.py: the points a paired rung comparison needs, on constructed ladders."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from analysis.stats import detectable_factor
from studies.ladder_sizing import detectable_at, points_for_effect, sizing_table


def ladder(diffs_by_point: dict[int, list[float]], ref_value: float = 1.0) -> pd.DataFrame:
    """A reference rung at `ref_value` everywhere and a rung off it by each pair's diff, per point."""
    rows = []
    for point, diffs in diffs_by_point.items():
        for k, d in enumerate(diffs):
            key = f"p{point}v{k}"
            rows += [{"rung": "ref", "reference": "ref", "pair_key": key, "point_key": f"p{point}", "x": ref_value},
                     {"rung": "stiff", "reference": "ref", "pair_key": key, "point_key": f"p{point}",
                      "x": ref_value + d}]
    return pd.DataFrame(rows)


def test_points_for_effect_is_the_smallest_n_that_detects_the_change():
    n = int(points_for_effect(0.1, 0.05))
    assert detectable_factor(n - 1) * 0.1 / math.sqrt(n) <= 0.05
    assert detectable_factor(n - 2) * 0.1 / math.sqrt(n - 1) > 0.05
    assert n > math.ceil((2.8016 * 0.1 / 0.05) ** 2)  # the t answer lies above the normal one
    assert points_for_effect(0.0, 0.05) == 3 and math.isnan(points_for_effect(math.nan, 0.05))


def test_detectable_at_falls_with_the_points():
    assert detectable_at(0.1, 32) < detectable_at(0.1, 8)
    assert detectable_at(0.1, int(points_for_effect(0.1, 0.05))) <= 0.05 < detectable_at(0.1, 8)


def test_point_spread_is_over_point_means_not_pairs():
    # each point's pairs cancel (+10%, -10%): the pairs scatter, the points do not
    cancelling = sizing_table(ladder({0: [0.1, -0.1], 1: [0.1, -0.1], 2: [0.2, -0.2]}), "stiff", None, ["x"], 0.05, 8)
    row = cancelling.iloc[0]
    assert (row.n_pairs, row.n_points) == (6, 3)
    assert row.sd_pair > 0.1 and row.sd_point == pytest.approx(0.0)
    assert row.points_needed == 3
    # a point that is off as a whole (+20% on every pair) makes the point spread
    shifted = sizing_table(ladder({0: [0.0, 0.0], 1: [0.0, 0.0], 2: [0.2, 0.2]}), "stiff", "ref", ["x"], 0.05, 8)
    row = shifted.iloc[0]
    assert row.sd_point == pytest.approx(pd.Series([0.0, 0.0, 0.2]).std())
    assert row.mean_diff == pytest.approx(0.2 / 3)
    assert row.points_needed == points_for_effect(row.sd_point, 0.05)


def test_differences_are_in_fractions_of_the_reference_mean_and_skip_undefined_pairs():
    rows = ladder({0: [1.0], 1: [3.0], 2: [2.0]}, ref_value=10.0)
    rows.loc[(rows.rung == "stiff") & (rows.pair_key == "p2v0"), "x"] = float("nan")
    row = sizing_table(rows, "stiff", None, ["x"], 0.05, 8).iloc[0]
    assert row.n_pairs == 2 and row.mean_diff == pytest.approx(0.2)
