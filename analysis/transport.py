"""Splash functions a saltation model can read: per moisture level, fits across V_in.

- N_ej = a (V_in - V_th) for V_in > V_th: least squares over every impact (not case means, so the
  scatter of the impact point sets the uncertainty); slope a (1/(m/s)), threshold V_th = -b/a (m/s)
  with its standard error by the delta method from the fit's covariance.
- e_r = e0 + c V_in: least squares over the rebounded impacts.
- Ejection speeds, pooled over V_in (the paper finds V_ej independent of V_in): log-normal by maximum
  likelihood (mu, sigma of ln v; standard errors sigma/sqrt(n) and sigma/sqrt(2(n-1))) and exponential
  (mean speed, standard error mean/sqrt(n)), each with its log-likelihood so the two can be compared.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd


def linear_fit(x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """y = intercept + slope x with standard errors and covariance; NaN with fewer than 3 points
    or a single x value."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    nan = {"slope": math.nan, "intercept": math.nan, "slope_se": math.nan, "intercept_se": math.nan,
           "cov": math.nan, "n": int(x.size)}
    if x.size < 3 or np.unique(x).size < 2:
        return nan
    design = np.column_stack([np.ones_like(x), x])
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    resid = y - design @ coef
    dof = x.size - 2
    s2 = float(resid @ resid) / dof
    cov = s2 * np.linalg.inv(design.T @ design)
    return {"slope": float(coef[1]), "intercept": float(coef[0]), "slope_se": float(math.sqrt(cov[1, 1])),
            "intercept_se": float(math.sqrt(cov[0, 0])), "cov": float(cov[0, 1]), "n": int(x.size)}


def ejection_fit(runs: pd.DataFrame) -> dict[str, float]:
    """N_ej = a (V_in - V_th): slope a and threshold V_th = -intercept/slope with delta-method error."""
    v, n = runs.incident_velocity.to_numpy(float), runs.n_ej.to_numpy(float)
    fit = linear_fit(v, n)
    a, b = fit["slope"], fit["intercept"]
    out = {"n_ej_slope_per_m_s": a, "n_ej_slope_se": fit["slope_se"], "n_fit_impacts": fit["n"]}
    # a slope whose rise over the sampled V_in range is rounding (a constant N_ej) has no threshold: -b/a
    # would be ~1e16 m/s
    rise = abs(a) * float(np.ptp(v)) if math.isfinite(a) and v.size else 0.0
    if not math.isfinite(a) or rise <= 1e-9 * max(1.0, float(np.nanmax(np.abs(n))) if n.size else 1.0):
        out.update(threshold_velocity_m_s=math.nan, threshold_velocity_se_m_s=math.nan)
        return out
    v_th = -b / a
    # dV/db = -1/a, dV/da = b/a^2
    var = (fit["intercept_se"] / a) ** 2 + (b * fit["slope_se"] / a**2) ** 2 - 2 * (b / a**3) * fit["cov"]
    out.update(threshold_velocity_m_s=v_th, threshold_velocity_se_m_s=math.sqrt(max(var, 0.0)))
    return out


def restitution_fit(runs: pd.DataFrame) -> dict[str, float]:
    r = runs[runs.e_r.notna()]
    fit = linear_fit(r.incident_velocity.to_numpy(), r.e_r.to_numpy())
    return {"e_r_intercept": fit["intercept"], "e_r_intercept_se": fit["intercept_se"],
            "e_r_slope_per_m_s": fit["slope"], "e_r_slope_se": fit["slope_se"]}


def speed_distribution_fit(speeds: np.ndarray) -> dict[str, float]:
    v = np.asarray(speeds, float)
    v = v[np.isfinite(v) & (v > 0)]
    n = v.size
    out = {"n_ejecta": int(n)}
    if n < 2:
        return out | {k: math.nan for k in ("lognormal_mu", "lognormal_mu_se", "lognormal_sigma",
                                             "lognormal_sigma_se", "lognormal_median_m_s", "lognormal_loglik",
                                             "exponential_mean_m_s", "exponential_mean_se_m_s",
                                             "exponential_loglik")}
    ln = np.log(v)
    mu, sigma = float(ln.mean()), float(ln.std(ddof=0))
    ll_logn = float(np.sum(-ln - np.log(sigma * math.sqrt(2 * math.pi)) - (ln - mu) ** 2 / (2 * sigma**2)))
    mean = float(v.mean())
    ll_exp = float(np.sum(-np.log(mean) - v / mean))
    return out | {
        "lognormal_mu": mu, "lognormal_mu_se": sigma / math.sqrt(n),
        "lognormal_sigma": sigma, "lognormal_sigma_se": sigma / math.sqrt(2 * (n - 1)),
        "lognormal_median_m_s": math.exp(mu), "lognormal_loglik": ll_logn,
        "exponential_mean_m_s": mean, "exponential_mean_se_m_s": mean / math.sqrt(n),
        "exponential_loglik": ll_exp,
    }


def splash_functions(runs: pd.DataFrame, ejecta: pd.DataFrame) -> pd.DataFrame:
    """One row per moisture level (and every other setting that differs between cases, such as the
    cohesion regime) with every fit above, across V_in."""
    from .tables import case_columns

    keys = [c for c in case_columns(runs) if c != "incident_velocity"]
    rows = []
    for key, group in runs.groupby(keys, sort=True, dropna=False):
        row: dict[str, Any] = dict(zip(keys, key if isinstance(key, tuple) else (key,)))
        row["impacts"] = int(len(group))
        row |= ejection_fit(group)
        row |= restitution_fit(group)
        speeds = np.array([])
        if len(ejecta) and "run_id" in ejecta:
            ej = ejecta[ejecta.run_id.isin(group.run_id)]
            if "ejected" in ej:
                ej = ej[ej.ejected.astype(bool)]
            speeds = ej.ejection_speed_m_s.to_numpy(float)
        row |= speed_distribution_fit(speeds)
        rows.append(row)
    return pd.DataFrame(rows)


def write_splash_functions(runs: pd.DataFrame, ejecta: pd.DataFrame, tables_dir: Path) -> pd.DataFrame:
    frame = splash_functions(runs, ejecta) if len(runs) else pd.DataFrame()
    tables_dir.mkdir(parents=True, exist_ok=True)
    frame.to_csv(tables_dir / "splash_functions.csv", index=False)
    records = json.loads(frame.to_json(orient="records")) if len(frame) else []
    payload = {
        "description": "splash functions per moisture level w (kg/kg): N_ej = a (V_in - V_th); "
                       "e_r = e0 + c V_in; ejection speed log-normal (mu, sigma of ln(v/(m/s))) and "
                       "exponential (mean); *_se are standard errors; speeds m/s",
        "fits": records,
    }
    (tables_dir / "splash_functions.json").write_text(json.dumps(payload, indent=2) + "\n")
    return frame
