"""Every splash definition pinned by a scene that tells it from its neighbours.

Each test is built so that a plausible wrong definition gives another answer: the pulled-back rule's
free flight (2 vz/g, not vz/g), the incident grain's departure tolerance (1% of V_in, not 10%), the
"moving up" condition of every height crossing, the lift height apart from the ejection height, the
energy ratio's factor 2, the 95% t quantile, the standard errors of the fits (against the spread of
fits to synthetic laws), the bed's truncated normal, and the schema's bounds (generated from the
schema itself, so a new field is covered).
"""

from __future__ import annotations

import json
import math
import typing
from pathlib import Path

import annotated_types
import numpy as np
import pandas as pd
import pytest

from analysis.constants import G_M_S2
from analysis.splash import analyse_impact, ejecta_table, incident_stats
from analysis.stats import t_quantile_95, t_quantiles_95
from analysis.surface import surface_profile
from analysis.transport import ejection_fit, linear_fit
from campaign.bedgen import loose_packing, truncated_normal
from campaign.errors import SpecError
from campaign.spec import SECTIONS, Sweep, parse_sweep

D = 2.5e-4
L = 40 * D
TOP = 0.005


def flat(top: float = TOP):
    x = (np.arange(40) + 0.5) * D
    return surface_profile(x, np.full(40, top - D / 2), np.full(40, D / 2), L, 2 * D)


def hop(grain: int, x: float, vz_left: float, t_left: float, t_back: float, dt: float = 1e-4) -> list[list[float]]:
    """A grain that leaves the surface (crosses the lift height moving up) at t_left with vertical speed
    vz_left, stays up, and is back below the lift height (moving down) at t_back, whatever gravity says."""
    rows = []
    for t in np.arange(0.0, t_back + 5 * dt, dt):
        if t < t_left - dt / 2:
            h, vz = 0.0, 0.0
        elif abs(t - t_left) < dt / 2:
            h, vz = 0.6 * D, vz_left
        elif t < t_back - dt / 2:
            h, vz = 0.8 * D, 0.001
        else:
            h, vz = 0.3 * D, -0.1
        rows.append([t, grain, D / 2, x, TOP + h, 0.0, vz])
    return rows


def motion(rows) -> pd.DataFrame:
    return pd.DataFrame(rows, columns=["time", "id", "radius", "x", "z", "vx", "vz"])


def test_pulled_back_means_back_sooner_than_0_8_of_the_free_flight_2_vz_over_g():
    vz0 = 0.2
    free = 2 * vz0 / G_M_S2  # 40.8 ms
    rows = hop(1, 0.003, vz0, 0.001, 0.001 + 0.6 * free)   # back at 0.6 of 2vz/g: pulled back
    rows += hop(2, 0.006, vz0, 0.001, 0.001 + 1.0 * free)  # back at the free flight: gravity alone
    table = ejecta_table(motion(rows), flat(), 99, D, 0.5 * D).set_index("id")
    # with vz/g as the free flight, grain 1 (1.2 vz/g) would not count as pulled back
    assert table.loc[1, "pulled_back"] and not table.loc[2, "pulled_back"]
    assert table.loc[1, "returned"] and table.loc[2, "returned"]


def test_a_grain_above_the_heights_but_moving_down_has_not_left_nor_been_ejected():
    rows = []
    for k, t in enumerate(np.arange(0.0, 0.004, 1e-4)):
        rows.append([t, 1, D / 2, 0.003, TOP + 1.5 * D - k * 1e-6, 0.0, -0.01])  # high, sinking
        rows.append([t, 2, D / 2, 0.006, TOP + (k * 0.05 + 0.025) * D, 0.0, 0.125])  # rising through both
    table = ejecta_table(motion(rows), flat(), 99, D, 0.5 * D)
    assert list(table.id) == [2]
    row = table.iloc[0]
    # the lift height (0.5 <d>) is crossed before the ejection height (1 <d>): two moments
    assert row.left_time_s == pytest.approx(10e-4) and row.ejection_time_s == pytest.approx(20e-4)


def test_lift_height_and_ejection_height_are_two_definitions():
    rows = [[t, 1, D / 2, 0.003, TOP + min(t, 0.0015) / 0.0015 * 0.7 * D, 0.0, 0.1 if t < 0.0015 else 0.0]
            for t in np.arange(0.0, 0.003, 1e-4)]
    table = ejecta_table(motion(rows), flat(), 99, D, 0.5 * D)
    assert len(table) == 1 and not table.ejected.iloc[0]  # left (0.7 > 0.5 <d>), not ejected (< 1 <d>)
    assert ejecta_table(motion(rows), flat(), 99, D, D).empty  # lift = ejection height: nothing left


def _track(speed_drop: float) -> pd.DataFrame:
    """An incident grain that loses `speed_drop` of V_in (5 m/s) at 2 ms, then hits at 4 ms."""
    t = np.arange(0.0, 0.01, 1e-4)
    vx = np.where(t < 0.002, 4.9, np.where(t < 0.004, 4.9 - speed_drop * 5.0, 2.0))
    vz = np.where(t < 0.004, -1.0 - G_M_S2 * t, 1.5 - G_M_S2 * (t - 0.004))
    z = np.where(t < 0.004, TOP + D / 2 + 0.01 * (0.004 - t), TOP + D / 2 + 1.5 * (t - 0.004))
    return pd.DataFrame({"time": t, "x": 4.9 * t, "z": z, "vx": vx, "vz": vz})


def test_the_impact_is_the_first_departure_from_free_flight_by_1_percent_of_v_in():
    launch = {"vx_m_s": 4.9, "vz_m_s": -1.0}
    grazed = incident_stats(_track(0.05), flat(), launch, D, 5.0)
    assert grazed["impact_time_s"] == pytest.approx(0.002)  # a 5% graze counts; a 10% tolerance would not
    clean = incident_stats(_track(0.005), flat(), launch, D, 5.0)
    assert clean["impact_time_s"] == pytest.approx(0.004)  # a 0.5% wobble does not


def _run_dir(tmp_path: Path) -> Path:
    """A constructed run: bed grains at rest on a flat floor, one grain flying off, the incident grain
    leaving upwards; every number below is known by hand."""
    run = tmp_path / "run"
    run.mkdir()
    m = 2.0e-8
    n = 40
    def snap(step: int, rows: list[list[float]]) -> str:
        head = ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(rows)), "ITEM: BOX BOUNDS pp ff ff",
                f"0 {L}", f"{-D} {D}", "0 0.02", "ITEM: ATOMS id type radius mass x y z vx vy vz omegay"]
        return "\n".join(head + [" ".join(f"{v:.10g}" for v in r) for r in rows]) + "\n"
    bed = [[i + 1, 1, D / 2, m, (i + 0.5) * D, 0.0, TOP - D / 2, 0.0, 0.0, 0.0, 0.0] for i in range(n)]
    inc0 = [n + 1, 1, D / 2, m, 0.001, 0.0, TOP + 10 * D, 4.9, 0.0, -1.0, 0.0]
    end = [r[:] for r in bed]
    end[19] = [20, 1, D / 2, m, 19.5 * D, 0.0, TOP + 5 * D, 0.3, 0.0, 0.4, 0.0]  # ejected, flying
    end[20][6] = TOP - 2.5 * D  # and a hole beside it: a crater one grain wide, two deep
    end[4][7] = 0.01  # a bed grain creeping in its place: the bed's share of E_end
    inc1 = [n + 1, 1, D / 2, m, 0.009, 0.0, TOP + 8 * D, 2.0, 0.0, 1.0, 0.0]
    (run / "dump.full").write_text(snap(0, bed + [inc0]) + snap(1000, end + [inc1]))
    inc_rows = []
    for k in range(101):
        t = k * 1e-5
        if t < 0.0005:
            inc_rows.append([n + 1, D / 2, m, 4.9 * t, TOP + 10 * D - 1.0 * t - 0.5 * G_M_S2 * t * t, 4.9,
                             -1.0 - G_M_S2 * t, 0.0])
        else:
            inc_rows.append([n + 1, D / 2, m, 0.003, TOP + 2 * D + (t - 0.0005) * 1.0, 2.0, 1.0, 0.0])
    (run / "dump.incident").write_text("".join(
        "\n".join(["ITEM: TIMESTEP", str(10 * k), "ITEM: NUMBER OF ATOMS", "1", "ITEM: BOX BOUNDS pp ff ff",
                   f"0 {L}", f"{-D} {D}", "0 0.02", "ITEM: ATOMS id radius mass x z vx vz omegay",
                   " ".join(f"{v:.10g}" for v in r)]) + "\n" for k, r in enumerate(inc_rows)))
    (run / "dump.motion").write_text("".join(
        "\n".join(["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", "1", "ITEM: BOX BOUNDS pp ff ff",
                   f"0 {L}", f"{-D} {D}", "0 0.02", "ITEM: ATOMS id radius mass x z vx vz",
                   f"20 {D / 2} {m} {19.5 * D} {TOP + h * D} 0.3 0.4"]) + "\n"
        for step, h in ((100, 0.2), (200, 0.7), (300, 1.3), (400, 2.5))))
    sp = {"kind": "impact", "id": "run", "numerics": {"timestep_s": 1e-6}, "incident": {"id": n + 1},
          "derived": {"bed_length_m": L, "target_x_m": 20 * D, "launch": {"vx_m_s": 4.9, "vz_m_s": -1.0}},
          "point": {"grains": {"diameter_mean_m": D}, "impact": {"incident_velocity_m_s": 5.0},
                    "analysis": {}, "shortcuts": {"geometry": "monolayer"}}}
    (run / "statepoint.json").write_text(json.dumps(sp))
    return run


def test_a_constructed_impact_gives_its_hand_made_numbers(tmp_path):
    out = analyse_impact(_run_dir(tmp_path))
    m = 2.0e-8
    ke_end = 0.5 * m * (0.3**2 + 0.4**2) + 0.5 * m * (2.0**2 + 1.0**2) + 0.5 * m * 0.01**2
    assert out["ke_end_j"] == pytest.approx(ke_end)
    assert out["ke_end_incident_j"] == pytest.approx(0.5 * m * (2.0**2 + 1.0**2))
    assert out["ke_end_airborne_j"] == pytest.approx(0.5 * m * (0.3**2 + 0.4**2))  # grain 20, not the incident
    assert out["ke_end_bed_j"] == pytest.approx(0.5 * m * 0.01**2)
    assert out["energy_ratio"] == pytest.approx(m * 5.0**2 / (2 * ke_end))  # P = m V^2 / sum m v^2
    assert out["n_ej"] == 1 and out["n_left"] == 1
    assert out["v_ej_launch"] == pytest.approx(0.5) and out["ejection_angle_deg"] == pytest.approx(
        math.degrees(math.atan2(0.4, 0.3)))
    assert out["impact_time_s"] == pytest.approx(0.0005)
    v_imp = math.hypot(4.9, -1.0 - G_M_S2 * 0.00049)
    assert out["e_r"] == pytest.approx(math.hypot(2.0, 1.0) / v_imp)
    assert out["crater_depth_m"] == pytest.approx(2 * D, rel=0.05)
    assert 0 < out["crater_width_m"] <= 2 * D


def test_the_95_percent_t_quantile_is_the_two_sided_one():
    assert t_quantile_95(10) == pytest.approx(2.2621571628)  # t_{0.975, 9}; t_{0.95, 9} would be 1.833
    assert t_quantile_95(2) == pytest.approx(12.706204736)
    assert math.isnan(t_quantile_95(1))
    assert np.allclose(t_quantiles_95(np.array([10, 2])), [2.2621571628, 12.706204736])


def test_fit_standard_errors_match_the_spread_of_fits_to_a_synthetic_law():
    """N_ej = 4 (V_in - 1.2) plus noise, fitted 2000 times: the delta-method error of the threshold
    (with its covariance term) and the slope's error must match the spread of the fitted values."""
    rng = np.random.default_rng(11)
    v = np.repeat(np.arange(1.0, 8.0), 10)
    slopes, thresholds, slope_se, threshold_se = [], [], [], []
    for _ in range(2000):
        n = 4.0 * (v - 1.2) + rng.normal(0, 3.0, v.size)
        fit = ejection_fit(pd.DataFrame({"incident_velocity": v, "n_ej": n}))
        slopes.append(fit["n_ej_slope_per_m_s"])
        thresholds.append(fit["threshold_velocity_m_s"])
        slope_se.append(fit["n_ej_slope_se"])
        threshold_se.append(fit["threshold_velocity_se_m_s"])
    assert np.mean(slope_se) == pytest.approx(np.std(slopes), rel=0.08)
    assert np.mean(threshold_se) == pytest.approx(np.std(thresholds), rel=0.1)
    fit = linear_fit(v, 4.0 * (v - 1.2) + rng.normal(0, 3.0, v.size))
    assert fit["cov"] < 0  # intercept and slope of x > 0 data are anticorrelated


def test_grain_diameters_are_truncated_at_the_set_number_of_deviations():
    rng = np.random.default_rng(3)
    d = truncated_normal(rng, 200_000, 2.5e-4, 5e-5, 2.0)
    z = (d - 2.5e-4) / 5e-5
    assert z.min() >= -2.0 and z.max() <= 2.0
    assert (np.abs(z) > 1.9).mean() > 0.005  # the tails reach 2 sigma, not 1
    # the standard deviation of a normal truncated at +-2 sigma is 0.8796 of the untruncated one
    assert z.std() == pytest.approx(0.87963, abs=0.005)


@pytest.mark.parametrize("sigma", [1.5, 2.0])
def test_a_bed_draws_its_diameters_truncated_at_the_sweeps_sigma(sigma):
    """The bed generator passes the sweep's truncation on (a bed cut at 1 sigma whatever is set fails)."""
    packing = loose_packing(7, 5000, 2.5e-4, 5e-5, sigma, 100, 2.0)
    z = (packing.diameters_m - 2.5e-4) / 5e-5
    assert len(z) == 5000 and np.abs(z).max() <= sigma and np.abs(z).max() > sigma - 0.1


PHYSICAL_LIMITS = [
    # (section, field, the largest or smallest value physics allows, a value just past it)
    ("material", "restitution_coefficient", 1.0, 1.0001),
    ("material", "poissons_ratio", 0.4999, 0.5),
    ("impact", "incident_angle_deg", 89.9, 90.0),
    ("numerics", "timestep_fraction", 0.001, 0.0009),
]
"""Bounds written as literals, not read from the schema: a bound widened in the schema (e <= 10) would
otherwise move the generated tests with it."""


@pytest.mark.parametrize("section, field, allowed, refused", PHYSICAL_LIMITS,
                         ids=[f"{s}.{f}" for s, f, _, _ in PHYSICAL_LIMITS])
def test_physical_limits_are_the_schemas(sweep_dict, section, field, allowed, refused):
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in sweep_dict.items()}
    data[section] = {**data.get(section, {}), field: allowed}
    parse_sweep(data)
    data[section] = {**data[section], field: refused}
    with pytest.raises(SpecError) as err:
        parse_sweep(data)
    assert any(m.startswith(f"{section}.{field}") for m in err.value.messages), err.value.messages


def _bounds() -> list[tuple[str, str, str, float, bool]]:
    """(section, field, kind, bound, whole) for every bound of every numeric setting, from the schema."""
    out = []
    for section in SECTIONS:
        model = Sweep.model_fields[section].annotation
        for name, field in model.model_fields.items():
            for elem in _elements(field.annotation):
                whole = typing.get_args(elem)[0] is int if typing.get_origin(elem) is typing.Annotated else False
                for meta in getattr(elem, "__metadata__", ()):
                    for fi in getattr(meta, "metadata", [meta]):
                        for kind in ("gt", "ge", "lt", "le"):
                            if isinstance(fi, getattr(annotated_types, kind.capitalize())):
                                out.append((section, name, kind, float(getattr(fi, kind)), whole))
    return out


def _elements(annotation) -> list:
    """The Annotated element types inside an axis (list[Annotated[...]]) or an optional axis."""
    found = []
    for arg in typing.get_args(annotation) or ():
        if typing.get_origin(arg) is list:
            found += list(typing.get_args(arg))
        elif typing.get_origin(arg) is typing.Annotated:
            found += _elements(typing.get_args(arg)[0])
        elif typing.get_origin(arg) is typing.Union:
            found += _elements(arg)
    if typing.get_origin(annotation) is list:
        found += list(typing.get_args(annotation))
    return found


BOUNDS = _bounds()


def _inside_outside(kind: str, bound: float, whole: bool) -> tuple[float, float]:
    step = 1 if whole else max(abs(bound) * 1e-6, 1e-12)
    inside = {"gt": bound + step, "ge": bound, "lt": bound - step, "le": bound}[kind]
    outside = {"gt": bound, "ge": bound - step, "lt": bound, "le": bound + step}[kind]
    return (int(inside), int(outside)) if whole else (inside, outside)


def test_the_schema_has_bounds_where_they_matter():
    named = {(s, f, k) for s, f, k, _, _ in BOUNDS}
    assert ("material", "restitution_coefficient", "le") in named
    assert ("grains", "count", "le") in named and ("numerics", "timestep_fraction", "ge") in named
    assert len(BOUNDS) > 40


@pytest.mark.parametrize("section, field, kind, bound, whole", BOUNDS,
                         ids=[f"{s}.{f}.{k}{b:g}" for s, f, k, b, _ in BOUNDS])
def test_every_bound_lets_just_inside_pass_and_just_outside_fail_naming_the_field(
        sweep_dict, section, field, kind, bound, whole):
    inside, outside = _inside_outside(kind, bound, whole)
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in sweep_dict.items()}
    data.setdefault(section, {})
    data[section] = {**data[section], field: inside}
    if (section, field) == ("liquid", "target_bond_number"):
        data["liquid"]["cohesion"] = "bond_number"
    parse_sweep(data)
    data[section] = {**data[section], field: outside}
    with pytest.raises(SpecError) as err:
        parse_sweep(data)
    assert any(m.startswith(f"{section}.{field}") for m in err.value.messages), err.value.messages
