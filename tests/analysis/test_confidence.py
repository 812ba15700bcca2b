"""The coverage claim intervals are drawn at (analysis/confidence.py): 95% unless a look sets another."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis import confidence
from analysis.claims import mean_estimate, verdict_sign


def test_the_fixed_n_level_outside_a_look_and_the_look_s_inside():
    assert confidence.coverage() == 0.95 and confidence.label() == "95%"
    with confidence.at_coverage(0.9997):
        assert confidence.label() == "99.97%" and confidence.upper_probability() == pytest.approx(0.99985)
        assert confidence.tail_percentiles() == pytest.approx((0.015, 99.985))
    assert confidence.coverage() == 0.95


@pytest.mark.parametrize("level", [0.0, 1.0, 1.5])
def test_a_coverage_outside_zero_to_one_is_refused(level):
    with pytest.raises(ValueError, match="coverage must lie in"):
        with confidence.at_coverage(level):
            pass


def test_a_wider_coverage_widens_the_interval_and_can_undecide_a_verdict():
    values = pd.Series(np.array([0.9, 1.4, 0.7, 1.2, 1.1, 0.8]) - 0.35)
    fixed = mean_estimate(values)
    with confidence.at_coverage(0.9999):
        wide = mean_estimate(values)
        verdict, why = verdict_sign(wide, +1)
    assert wide.low < fixed.low and wide.high > fixed.high and wide.value == fixed.value
    assert verdict_sign(fixed, +1)[0] == "reproduced"
    assert verdict == "not shown" and "99.99% interval" in why
