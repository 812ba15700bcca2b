"""Splash-function fits recover parameters of synthetic data made with known values."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis.transport import (
    ejection_fit,
    linear_fit,
    restitution_fit,
    speed_distribution_fit,
    splash_functions,
    write_splash_functions,
)


def test_linear_fit_exact_line():
    fit = linear_fit(np.array([1, 2, 3, 4.0]), np.array([3, 5, 7, 9.0]))
    assert fit["slope"] == pytest.approx(2) and fit["intercept"] == pytest.approx(1)
    assert fit["slope_se"] == pytest.approx(0, abs=1e-12)


def test_threshold_of_a_known_splash_law():
    rng = np.random.default_rng(1)
    v = np.repeat([2.0, 3, 4, 5, 6, 7], 200)
    n = 4.0 * (v - 1.5) + rng.normal(0, 1.0, v.size)
    fit = ejection_fit(pd.DataFrame({"incident_velocity": v, "n_ej": n}))
    assert fit["n_ej_slope_per_m_s"] == pytest.approx(4.0, abs=3 * fit["n_ej_slope_se"])
    assert fit["threshold_velocity_m_s"] == pytest.approx(1.5, abs=3 * fit["threshold_velocity_se_m_s"])
    assert 0 < fit["threshold_velocity_se_m_s"] < 0.1


def test_lognormal_parameters_recovered_and_preferred():
    rng = np.random.default_rng(2)
    v = rng.lognormal(mean=math.log(0.25), sigma=0.6, size=4000)
    fit = speed_distribution_fit(v)
    assert fit["lognormal_mu"] == pytest.approx(math.log(0.25), abs=3 * fit["lognormal_mu_se"])
    assert fit["lognormal_sigma"] == pytest.approx(0.6, abs=3 * fit["lognormal_sigma_se"])
    assert fit["lognormal_loglik"] > fit["exponential_loglik"]


def test_exponential_preferred_for_exponential_speeds():
    v = np.random.default_rng(3).exponential(0.3, 4000)
    fit = speed_distribution_fit(v)
    assert fit["exponential_mean_m_s"] == pytest.approx(0.3, abs=3 * fit["exponential_mean_se_m_s"])
    assert fit["exponential_loglik"] > fit["lognormal_loglik"]


def test_written_json_per_moisture(tmp_path):
    runs = pd.DataFrame({"incident_velocity": [1, 2, 3, 1, 2, 3.0], "moisture": [0, 0, 0, 0.03, 0.03, 0.03],
                         "n_ej": [2, 6, 10, 0, 1, 2.0], "e_r": [0.5, 0.55, 0.6, 0.4, np.nan, 0.5]})
    ejecta = pd.DataFrame({"moisture": [0, 0, 0.03, 0.03], "ejection_speed_m_s": [0.2, 0.3, 0.5, 0.6],
                           "ejected": [True, True, True, True]})
    frame = write_splash_functions(runs, ejecta, tmp_path)
    assert list(frame.moisture) == [0.0, 0.03]
    data = json.loads((tmp_path / "splash_functions.json").read_text())
    assert data["fits"][0]["n_ej_slope_per_m_s"] == pytest.approx(4.0)
    assert data["fits"][0]["threshold_velocity_m_s"] == pytest.approx(0.5)
    assert (tmp_path / "splash_functions.csv").exists()


# -------------------- folded in from tests/test_mutants_transport.py (before the tests mirrored the packages)
# analysis.transport against independent references (scipy's regression and distributions) and on the
# edge cases of the fits: too few points, a flat law, non-finite data, grouping with dry cases.


X = np.array([10.0, 10.2, 10.5, 10.7, 11.0, 11.3, 11.4, 11.8])
Y = np.array([21.3, 22.1, 22.4, 23.9, 24.2, 25.6, 25.2, 27.0])


def test_linear_fit_matches_scipy_linregress():
    fit = linear_fit(X, Y)
    ref = stats.linregress(X, Y)
    assert fit["slope"] == pytest.approx(ref.slope, rel=1e-10)
    assert fit["intercept"] == pytest.approx(ref.intercept, rel=1e-10)
    assert fit["slope_se"] == pytest.approx(ref.stderr, rel=1e-10)
    assert fit["intercept_se"] == pytest.approx(ref.intercept_stderr, rel=1e-10)
    assert fit["cov"] == pytest.approx(-X.mean() * ref.stderr**2, rel=1e-10)  # cov(a, b) = -mean(x) se_a^2
    assert fit["n"] == X.size


def test_linear_fit_drops_points_missing_either_coordinate():
    x = np.append(X, [12.0, np.nan, np.inf])
    y = np.append(Y, [np.nan, 30.0, 31.0])
    fit = linear_fit(x, y)
    assert fit["n"] == X.size
    assert fit["slope"] == pytest.approx(stats.linregress(X, Y).slope, rel=1e-10)


def test_two_distinct_x_values_are_enough_but_one_is_not():
    fit = linear_fit(np.array([1.0, 1.0, 2.0]), np.array([1.0, 1.2, 3.0]))
    assert fit["slope"] == pytest.approx(1.9) and fit["intercept"] == pytest.approx(-0.8)
    flat = linear_fit(np.array([1.0, 1.0, 1.0]), np.array([1.0, 2.0, 3.0]))
    assert math.isnan(flat["slope"]) and flat["n"] == 3
    few = linear_fit(np.array([1.0, 2.0]), np.array([1.0, 2.0]))
    assert math.isnan(few["slope"]) and math.isnan(few["cov"]) and few["n"] == 2


def test_threshold_error_by_the_delta_method():
    """V_th = -b/a; its variance from scipy's se of a and b and cov(a, b) = -mean(x) se_a^2."""
    runs = pd.DataFrame({"incident_velocity": X, "n_ej": Y})
    fit = ejection_fit(runs)
    ref = stats.linregress(X, Y)
    a, b, se_a, se_b = ref.slope, ref.intercept, ref.stderr, ref.intercept_stderr
    cov = -X.mean() * se_a**2
    var = se_b**2 / a**2 + b**2 * se_a**2 / a**4 + 2 * (-1 / a) * (b / a**2) * cov
    assert fit["threshold_velocity_m_s"] == pytest.approx(-b / a, rel=1e-10)
    assert fit["threshold_velocity_se_m_s"] == pytest.approx(math.sqrt(var), rel=1e-8)
    assert fit["n_fit_impacts"] == X.size
    assert fit["n_ej_slope_se"] == pytest.approx(se_a, rel=1e-10)


def test_no_ejecta_at_any_speed_has_no_threshold():
    flat = ejection_fit(pd.DataFrame({"incident_velocity": [1.0, 2.0, 3.0, 4.0], "n_ej": [0.0, 0.0, 0.0, 0.0]}))
    assert flat["n_ej_slope_per_m_s"] == 0.0
    assert math.isnan(flat["threshold_velocity_m_s"]) and math.isnan(flat["threshold_velocity_se_m_s"])
    unit = ejection_fit(pd.DataFrame({"incident_velocity": [1.0, 2.0, 3.0, 4.0], "n_ej": [1.0, 2.0, 3.0, 4.0]}))
    assert unit["threshold_velocity_m_s"] == pytest.approx(0.0, abs=1e-12)  # slope 1 is a slope like any other
    few = ejection_fit(pd.DataFrame({"incident_velocity": [1.0, 2.0], "n_ej": [1.0, 3.0]}))
    assert math.isnan(few["threshold_velocity_m_s"]) and math.isnan(few["threshold_velocity_se_m_s"])


def test_a_constant_nonzero_splash_law_has_no_threshold():
    fit = ejection_fit(pd.DataFrame({"incident_velocity": [1.0, 1.0, 3.0, 3.0, 5.0, 5.0], "n_ej": [2.0] * 6}))
    assert math.isnan(fit["threshold_velocity_m_s"])


def test_restitution_fit_over_rebounded_impacts():
    runs = pd.DataFrame({"incident_velocity": [1.0, 2.0, 3.0, 4.0, 5.0], "e_r": [0.6, 0.55, np.nan, 0.45, 0.4]})
    fit = restitution_fit(runs)
    ref = stats.linregress([1.0, 2.0, 4.0, 5.0], [0.6, 0.55, 0.45, 0.4])
    assert fit["e_r_intercept"] == pytest.approx(ref.intercept)
    assert fit["e_r_slope_per_m_s"] == pytest.approx(ref.slope)
    assert fit["e_r_intercept_se"] == pytest.approx(ref.intercept_stderr, abs=1e-12)
    assert fit["e_r_slope_se"] == pytest.approx(ref.stderr, abs=1e-12)


SPEEDS = np.array([0.12, 0.2, 0.25, 0.31, 0.4, 0.55, 0.8])


def test_speed_fits_are_maximum_likelihood():
    fit = speed_distribution_fit(np.append(SPEEDS, [0.0, -0.1, np.inf, np.nan]))
    n = SPEEDS.size
    assert fit["n_ejecta"] == n
    shape, _, scale = stats.lognorm.fit(SPEEDS, floc=0)
    assert fit["lognormal_sigma"] == pytest.approx(shape, rel=1e-6)
    assert fit["lognormal_mu"] == pytest.approx(math.log(scale), rel=1e-6)
    assert fit["lognormal_median_m_s"] == pytest.approx(scale, rel=1e-6)
    assert fit["lognormal_loglik"] == pytest.approx(stats.lognorm.logpdf(SPEEDS, shape, 0, scale).sum(), rel=1e-9)
    assert fit["exponential_mean_m_s"] == pytest.approx(SPEEDS.mean())
    assert fit["exponential_loglik"] == pytest.approx(stats.expon.logpdf(SPEEDS, 0, SPEEDS.mean()).sum(), rel=1e-9)
    # standard errors of the MLE: sigma/sqrt(n), sigma/sqrt(2(n-1)), mean/sqrt(n)
    assert fit["lognormal_mu_se"] == pytest.approx(shape / math.sqrt(n), rel=1e-6)
    assert fit["lognormal_sigma_se"] == pytest.approx(shape / math.sqrt(2 * (n - 1)), rel=1e-6)
    assert fit["exponential_mean_se_m_s"] == pytest.approx(SPEEDS.mean() / math.sqrt(n))


SPEED_KEYS = ("lognormal_mu", "lognormal_mu_se", "lognormal_sigma", "lognormal_sigma_se", "lognormal_median_m_s",
              "lognormal_loglik", "exponential_mean_m_s", "exponential_mean_se_m_s", "exponential_loglik")


def test_two_speeds_are_fitted_one_is_not():
    two = speed_distribution_fit([0.2, 0.4])
    assert two["n_ejecta"] == 2 and two["lognormal_median_m_s"] == pytest.approx(math.sqrt(0.08))
    one = speed_distribution_fit([0.2])
    assert one["n_ejecta"] == 1
    assert all(math.isnan(one[k]) for k in SPEED_KEYS)


def _runs():
    """Two wet levels listed before the dry one, three V_in each; the wet ones differ in contact angle too,
    which the dry one does not have (NaN): a grouping key with a NaN."""
    rows = []
    for w, offset, angle in ((0.03, 0.0, 20.0), (0.01, 1.0, 0.0), (0.0, 2.0, np.nan)):
        for k, v in enumerate((2.0, 4.0, 6.0)):
            rows.append({"run_id": f"w{w}v{v}", "incident_velocity": v, "moisture": w,
                         "liquid.contact_angle_deg": angle,
                         "n_ej": 3.0 * (v - 1.0) + offset + 0.1 * k * k, "e_r": 0.6 - 0.02 * v})
    return pd.DataFrame(rows)


def _ejecta():
    return pd.DataFrame({"run_id": ["w0.0v2.0", "w0.0v4.0", "w0.0v6.0", "w0.03v2.0", "w0.03v4.0"],
                         "ejection_speed_m_s": [0.2, 0.3, 0.4, 0.5, 0.9],
                         "ejected": pd.Series([True, True, True, True, False], dtype=object)})


def test_splash_functions_per_level_sorted_dry_kept():
    frame = splash_functions(_runs(), _ejecta())
    assert list(frame.moisture) == [0.0, 0.01, 0.03]
    assert list(frame["liquid.contact_angle_deg"].fillna(-1)) == [-1, 0.0, 20.0]
    assert list(frame.impacts) == [3, 3, 3]
    dry, wet = frame.iloc[0], frame.iloc[2]
    assert dry.n_ejecta == 3 and dry.lognormal_median_m_s == pytest.approx(math.exp(np.log([0.2, 0.3, 0.4]).mean()))
    assert wet.n_ejecta == 1  # its second ejectum did not clear h_ej
    assert frame.iloc[1].n_ejecta == 0
    assert frame.iloc[0].n_ej_slope_per_m_s == pytest.approx(stats.linregress([2, 4, 6.0], [5.0, 11.1, 17.4]).slope)


def test_written_tables(tmp_path):
    out = tmp_path / "a" / "tables"
    frame = write_splash_functions(_runs(), _ejecta(), out)
    csv = pd.read_csv(out / "splash_functions.csv")
    assert list(csv.columns) == list(frame.columns) and len(csv) == 3
    data = json.loads((out / "splash_functions.json").read_text())
    assert "per moisture level" in data["description"]
    assert [f["moisture"] for f in data["fits"]] == [0.0, 0.01, 0.03]


def test_no_runs_writes_empty_tables(tmp_path):
    frame = write_splash_functions(pd.DataFrame(), pd.DataFrame(), tmp_path)
    assert frame.empty
    assert json.loads((tmp_path / "splash_functions.json").read_text())["fits"] == []


# ------------------------------------------------- tests written against the survivors of the second run


@pytest.mark.parametrize("n_ej", [3.0, 1.0e3, 1.0e7])
def test_a_constant_splash_law_has_no_threshold_at_any_size(n_ej):
    """The fitted slope of a constant N_ej is rounding that grows with N_ej (~1e-16 N_ej per m/s); it is no
    threshold whatever the number of ejecta."""
    runs = pd.DataFrame({"incident_velocity": [0.3, 0.7, 1.9, 2.2, 4.1], "n_ej": [n_ej] * 5})
    fit = ejection_fit(runs)
    assert abs(fit["n_ej_slope_per_m_s"]) < 1e-12 * n_ej
    assert math.isnan(fit["threshold_velocity_m_s"]) and math.isnan(fit["threshold_velocity_se_m_s"])


def test_a_constant_splash_law_over_a_narrow_speed_range_has_no_threshold():
    """Three impacts within 2e-5 m/s with the same N_ej: the rounding slope is ~1e-11 per m/s, its rise over
    the sampled range ~1e-16 ejecta: no threshold."""
    runs = pd.DataFrame({"incident_velocity": [1.0, 1.0 + 1e-5, 1.0 + 2e-5], "n_ej": [3.0, 3.0, 3.0]})
    assert math.isnan(ejection_fit(runs)["threshold_velocity_m_s"])


def test_no_impacts_no_splash_law():
    fit = ejection_fit(pd.DataFrame({"incident_velocity": [], "n_ej": []}))
    assert fit["n_fit_impacts"] == 0
    assert all(math.isnan(fit[k]) for k in ("n_ej_slope_per_m_s", "threshold_velocity_m_s",
                                              "threshold_velocity_se_m_s"))
