"""Group-sequential stopping (analysis/sequential.py): boundaries against their definition and the
stopping rule's error rate by simulation on constructed outcome streams."""

import numpy as np
import pytest
from scipy import stats

from analysis import sequential as seq


def test_a_single_look_is_the_fixed_n_test():
    assert seq.critical_values([1.0])[0] == pytest.approx(1.959964, abs=1e-4)


def test_the_first_look_spends_exactly_the_spending_function():
    # alpha(t1) = 2 - 2 Phi(1.96 / sqrt(t1)): the first critical value is 1.96 / sqrt(t1)
    c = seq.critical_values([0.2, 0.4, 0.6, 0.8, 1.0])
    assert c[0] == pytest.approx(stats.norm.ppf(0.975) / np.sqrt(0.2), rel=1e-6)
    assert np.all(np.diff(c) < 0) and 1.96 < c[-1] < 2.2


def test_boundaries_spend_alpha_on_brownian_motion():
    t = np.array([0.25, 0.5, 0.75, 1.0])
    c = seq.critical_values(t)
    rng = np.random.default_rng(7)
    z = np.cumsum(rng.normal(0, 1, (400_000, 4)) * np.sqrt(np.diff(np.r_[0, t])), axis=1) / np.sqrt(t)
    crossed = (np.abs(z) >= c).any(axis=1).mean()
    assert crossed == pytest.approx(0.05, abs=0.002)  # MC sd 0.00034


def test_bad_fractions_are_refused():
    for bad in ([], [0.5, 0.5], [0.0, 1.0], [0.5, 1.2]):
        with pytest.raises(ValueError, match="information fractions"):
            seq.critical_values(bad)
    with pytest.raises(ValueError, match="rounds"):
        seq.SequentialRule(max_points=3, rounds=4)


def naive_error_rate(rule, streams=3000, seed=3):
    """Stop at the first round whose fixed-n 95% t interval excludes zero: the rule this module replaces."""
    rng = np.random.default_rng(seed)
    wrong = 0
    for _ in range(streams):
        x = rng.normal(0, 1, rule.max_points)
        for r in range(1, rule.rounds + 1):
            n = rule.points_after(r)
            half = stats.t.ppf(0.975, n - 1) * x[:n].std(ddof=1) / np.sqrt(n)
            if abs(x[:n].mean()) > half:
                wrong += 1
                break
    return wrong / streams


def test_stopping_early_keeps_the_error_rate_and_looking_naively_does_not():
    rule = seq.SequentialRule(max_points=40, rounds=5)
    rate, half = seq.simulated_error_rate(rule, effect=0.0, streams=3000)
    assert rate <= 0.05 + half
    assert naive_error_rate(rule) > 0.09  # five naive looks decide a null about twice as often


def test_a_real_effect_stops_early_and_an_undecided_one_runs_to_max_points():
    rule = seq.SequentialRule(max_points=40, rounds=5)
    rng = np.random.default_rng(11)
    strong = seq.run_stream(rng.normal(2.0, 1.0, 40), rule)
    assert strong.decision == seq.STOP_DECIDED and strong.n < 40 and strong.low > 0
    null = seq.run_stream(np.tile([-1.0, 1.0], 20), rule)
    assert null.decision == seq.STOP_MAX_POINTS and null.n == 40 and null.low < 0 < null.high


def test_a_case_mean_stops_on_its_half_width_not_on_a_sign():
    rule = seq.SequentialRule(max_points=40, rounds=4, target_relative_half_width=0.1)
    tight = 10.0 + np.tile([-0.2, 0.2], 5)  # se 0.067, c ~ 6 at the first of four looks: within 10% of 10
    assert seq.look(tight, rule, [10], null=None).decision == seq.STOP_PRECISE
    assert seq.look(tight, rule, [10], null=0.0).decision == seq.STOP_DECIDED
    loose = 10.0 + np.tile([-8.0, 8.0], 5)
    assert seq.look(loose, rule, [10], null=None).decision == seq.CONTINUE
    assert seq.run_stream(np.r_[loose, loose, loose, loose], rule, null=None).decision == seq.STOP_MAX_POINTS


def test_t_boundaries_spend_alpha_on_independent_t_streams():
    points = (10, 20, 30, 40, 50, 60, 70, 80)
    c = seq.t_boundaries(list(points), 80)
    t = seq._null_t_statistics(points, 100_000, seed=99)  # not the design's seed
    crossed = np.any(t > c, axis=1).mean()
    assert crossed == pytest.approx(0.05, abs=0.0025)  # MC sd 0.0007
    level_carried = np.array([seq.t_critical(z, n - 1) for z, n in zip(seq.critical_values(np.array(points) / 80), points)])
    assert np.any(t > level_carried, axis=1).mean() > crossed  # carried by level, the same looks spend more

