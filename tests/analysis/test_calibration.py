"""The calibration's pure parts on constructed functions: the emulator interpolates, the likelihood reads
an interval, a point and a bound as stated, and rounds drawn from the posterior find a known answer."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from analysis.calibration import Statement, fit_emulator, log_likelihood, posterior, sobol_unit


def test_the_emulator_interpolates_a_smooth_function_and_knows_where_it_has_data():
    f = lambda u: np.sin(3 * u[:, 0]) + u[:, 1] ** 2  # noqa: E731
    x = sobol_unit(24, 2, seed=3)
    em = fit_emulator(x, f(x), np.full(len(x), 1e-8))
    held = sobol_unit(64, 2, seed=11)
    mu, sd = em.predict(held)
    assert np.sqrt(np.mean((mu - f(held)) ** 2)) < 0.05
    at_data = em.predict(x)[1]
    assert at_data.max() < 0.2 * sd.mean() + 1e-3  # little doubt where it was fitted
    far = em.predict(np.array([[3.0, 3.0]]))[1][0]
    assert far > 5 * sd.mean()  # and much more far from every set
    with pytest.raises(ValueError, match="at least 2"):
        fit_emulator(x[:1], f(x[:1]), np.zeros(1))


def test_the_likelihood_reads_an_interval_a_point_and_a_bound():
    mu = np.array([0.55, 0.70, 0.30])
    ll = log_likelihood(mu, np.zeros(3), 0.5, 0.6, 0.05)
    assert ll[0] > ll[1] and ll[0] > ll[2]  # inside the interval beats outside
    expected = np.log(stats.norm.cdf(-0.1 / 0.05) - stats.norm.cdf(-0.2 / 0.05))
    assert ll[1] == pytest.approx(expected)  # 0.70 read to 0.05 against [0.5, 0.6]
    point = log_likelihood(mu, np.full(3, 0.03), 0.3, 0.3, 0.04)
    assert point == pytest.approx(stats.norm.logpdf(0.3, mu, 0.05))  # sd^2 + precision^2 = 0.05^2
    bound = log_likelihood(np.array([-2.0, 2.0]), np.zeros(2), 0.0, None, 1.0)
    assert bound[1] == pytest.approx(np.log(stats.norm.cdf(2.0))) and bound[0] < np.log(0.05)


def test_rounds_drawn_from_the_posterior_find_the_known_settings():
    """Two quantities over a 2-d box: a = 0.2 + 0.6 u0 stated as the point 0.38 (u0 = 0.3), b = u1 stated
    in [0.65, 0.75]; noise 0.01 per set. Three rounds of 8 sets, each after the first from the posterior."""
    rng = np.random.default_rng(5)
    truth_u0 = 0.3
    statements = {"a": Statement(0.38, 0.38, 0.02), "b": Statement(0.65, 0.75, 0.02)}
    cloud = sobol_unit(4096, 2, seed=1)
    x = sobol_unit(8, 2, seed=0)
    sds = []
    for round_index in range(3):
        values = {"a": 0.2 + 0.6 * x[:, 0] + rng.normal(0, 0.01, len(x)), "b": x[:, 1] + rng.normal(0, 0.01, len(x))}
        noise = {k: np.full(len(x), 1e-4) for k in values}
        post, emulators = posterior(x, values, noise, statements, cloud)
        sds.append(post.sd()[0])
        if round_index < 2:
            x = np.vstack([x, post.draw(8, seed=round_index)])
    assert abs(post.mean()[0] - truth_u0) < 0.03
    low, high = post.quantile(0.025), post.quantile(0.975)
    assert low[0] < truth_u0 < high[0] and high[0] - low[0] < 0.2  # about 4 x 0.02 / 0.6 wide
    assert 0.55 < low[1] and high[1] < 0.85  # b's interval, widened by its precision
    assert max(sds) < 1.6 * 0.02 / 0.6  # the stated precision, not the emulator, sets the width
    assert post.effective_size > 20
    drawn = post.draw(8, seed=9)
    assert len(np.unique(drawn, axis=0)) == 8
