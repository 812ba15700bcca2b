"""Splash statistics on scenes whose answers are known by construction."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.contacts import contact_frame, network_stats, tension_chains
from analysis.splash import (
    G_M_S2,
    crater,
    ejecta_table,
    ejection_summary,
    excavated_area_m2,
    incident_stats,
    kinetic_energy_j,
)
from analysis.surface import surface_profile

D = 2.5e-4
L = 100 * D


def flat_surface(top_m: float = 0.01):
    x = (np.arange(100) + 0.5) * D
    return surface_profile(x, np.full(100, top_m - D / 2), np.full(100, D / 2), L, 2 * D)


def test_surface_of_a_flat_row_is_its_top():
    s = flat_surface(0.01)
    assert np.allclose(s.z_m, 0.01)
    assert s.at(L + 3 * D) == pytest.approx(0.01)  # periodic


def test_incident_rebound_from_a_constructed_track():
    launch = {"vx_m_s": 4.9, "vz_m_s": -1.0}
    t = np.arange(0, 0.01, 1e-4)
    t_hit = 0.003
    vx = np.where(t < t_hit, 4.9, 3.0)
    vz = np.where(t < t_hit, -1.0 - G_M_S2 * t, 1.5 - G_M_S2 * (t - t_hit))
    z_hit = 0.01 + D / 2
    z = np.where(t < t_hit, z_hit + 1.0 * (t_hit - t) + 0.5 * G_M_S2 * (t_hit**2 - t**2),
                 z_hit + 1.5 * (t - t_hit) - 0.5 * G_M_S2 * (t - t_hit) ** 2)
    track = pd.DataFrame({"time": t, "x": 4.9 * t, "z": z, "vx": vx, "vz": vz})
    out = incident_stats(track, flat_surface(), launch, D, 5.0)
    v_imp = math.hypot(4.9, -1.0 - G_M_S2 * (t[t < t_hit][-1]))
    first_above = t[(t > t_hit) & (z - 0.01 > D)][0]
    v_reb = math.hypot(3.0, 1.5 - G_M_S2 * (first_above - t_hit))
    assert out["rebounded"]
    assert out["impact_speed_m_s"] == pytest.approx(v_imp)
    assert out["e_r"] == pytest.approx(v_reb / v_imp)
    assert out["rebound_time_s"] == pytest.approx(first_above)


def test_trapped_incident_grain():
    t = np.arange(0, 0.01, 1e-4)
    track = pd.DataFrame({"time": t, "x": t, "z": np.where(t < 0.003, 0.0105, 0.0099),
                          "vx": np.where(t < 0.003, 4.9, 0.0), "vz": np.where(t < 0.003, -1.0 - G_M_S2 * t, 0.0)})
    out = incident_stats(track, flat_surface(), {"vx_m_s": 4.9, "vz_m_s": -1.0}, D, 5.0)
    assert not out["rebounded"] and math.isnan(out["e_r"])


def _motion(rows):
    return pd.DataFrame(rows, columns=["time", "id", "radius", "x", "z", "vx", "vz"])


def test_hand_written_ejecta():
    top = 0.01
    s = flat_surface(top)
    rows = []
    # grain 1: rises past 1<d> at 0.3 m/s and keeps flying (ejected, not pulled back)
    # grain 2: hops to 0.7<d> and falls back (left the surface, pulled back, not ejected)
    # grain 3: rises past 1<d>, then is back in the bed at the end (ejected and pulled back)
    # grain 4: moves sideways in the bed (never leaves)
    for k, t in enumerate(np.arange(0, 0.01, 5e-4)):
        rows.append([t, 1, D / 2, 0.01, top + k * 0.23 * D, 0.1, 0.28])
        h2 = 0.7 * D * math.sin(math.pi * min(k / 8, 1))
        rows.append([t, 2, D / 2, 0.011, top + h2, 0.05, 0.1 if k < 4 else -0.1])
        h3 = 1.5 * D * math.sin(math.pi * min(k / 10, 1))
        rows.append([t, 3, D / 2, 0.012, top + h3, 0.0, 0.2 if k < 5 else -0.2])
        rows.append([t, 4, D / 2, 0.013, top - D / 2, 0.02, 0.0])
    # grain 5: a free ballistic hop from the surface at vz = 0.15 m/s: it returns, by gravity alone
    for t in np.arange(0, 0.04, 5e-4):
        rows.append([t, 5, D / 2, 0.014, top + 0.15 * t - 0.5 * G_M_S2 * t * t, 0.0, 0.15 - G_M_S2 * t])
    motion = _motion(rows)
    final = pd.DataFrame({"id": [1, 2, 3, 4, 5], "x": [0.01, 0.011, 0.012, 0.013, 0.014],
                          "z": [top + 40 * 0.2 * D, top, top, top - D / 2, top - D / 2], "vx": [0.1, 0, 0, 0.02, 0],
                          "vy": 0.0, "vz": [0.28, 0, 0, 0, 0]})
    table = ejecta_table(motion, s, incident_id=99, eject_height_m=D, lift_height_m=0.5 * D, final=final)
    assert list(table.id) == [1, 2, 3, 5]
    assert list(table.ejected) == [True, False, True, True]
    assert list(table.returned) == [False, True, True, True]
    assert list(table.pulled_back) == [False, True, True, False]
    g1 = table[table.id == 1].iloc[0]
    assert g1.ejection_speed_m_s == pytest.approx(math.hypot(0.1, 0.28))
    assert g1.ejection_angle_deg == pytest.approx(math.degrees(math.atan2(0.28, 0.1)))
    assert g1.ejection_time_s == pytest.approx(5 * 5e-4)  # first sample with height > 1<d>: k = 5
    summary = ejection_summary(table, "launch")
    assert summary["n_ej"] == 3 and summary["n_left"] == 4 and summary["n_pulled_back"] == 2
    assert summary["n_returned"] == 3
    v5 = table[table.id == 5].ejection_speed_m_s.iloc[0]
    assert summary["v_ej_launch"] == pytest.approx((math.hypot(0.1, 0.28) + 0.2 + v5) / 3)
    assert ejection_summary(table, "all_left")["v_ej"] == summary["v_ej_all_left"]


def test_crater_of_known_shape():
    before = flat_surface(0.01)
    x = before.x_m
    centre, half, depth = 0.0125, 5 * D, 2 * D
    fall = np.where(np.abs(x - centre) < half, depth * (1 - ((x - centre) / half) ** 2), 0.0)
    after = type(before)(x, before.z_m - fall, before.length_m, before.window_m)
    c = crater(before, after, centre, 0.25 * D)
    expected = x[fall > 0.25 * D]
    assert c["crater_depth_m"] == pytest.approx(depth, rel=0.01)
    assert c["crater_width_m"] == pytest.approx(expected.size * before.bin_width_m)
    assert c["crater_area_m2"] == pytest.approx(np.sum(fall[fall > 0.25 * D]) * before.bin_width_m)
    assert c["crater_centre_x_m"] == pytest.approx(centre, abs=before.bin_width_m)
    # no crater when nothing fell
    assert crater(before, before, centre, 0.25 * D)["crater_width_m"] == 0.0


def test_excavated_area_needs_no_threshold_and_wraps_around_the_bed():
    before = flat_surface(0.01)
    x, w = before.x_m, before.bin_width_m
    centre = 0.0125
    # two pits 2 <d> apart with a bin between them that fell less than the crater threshold, and a rim
    fall = np.zeros_like(x)
    fall[np.abs(x - (centre - 1.5 * D)) < 0.8 * D] = 0.5 * D
    fall[np.abs(x - (centre + 1.5 * D)) < 0.8 * D] = 0.4 * D
    fall[np.abs(x - centre) < 0.5 * w] = 0.2 * D
    fall[np.abs(x - (centre + 4 * D)) < D] = -0.3 * D  # a rim: surface rose, not counted
    after = type(before)(x, before.z_m - fall, before.length_m, before.window_m)
    c = crater(before, after, centre - 1.5 * D, 0.25 * D)
    pits = np.sum(np.clip(fall, 0, None)) * w
    assert c["crater_area_m2"] < 0.6 * pits  # the threshold cuts the crater at the shallow bin
    assert excavated_area_m2(before, after, centre, 20 * D) == pytest.approx(pits)
    # only the span counts; the span is periodic like the bed
    assert excavated_area_m2(before, after, centre - 1.5 * D, 1.0 * D) == pytest.approx(
        np.sum(fall[np.abs(x - (centre - 1.5 * D)) <= 0.5 * D]) * w)
    shifted = type(before)(x, np.roll(after.z_m, x.size // 2), before.length_m, before.window_m)
    assert excavated_area_m2(before, shifted, np.mod(centre + before.length_m / 2, before.length_m), 20 * D) \
        == pytest.approx(pits)


def test_kinetic_energy():
    f = pd.DataFrame({"mass": [1.0, 2.0], "vx": [1.0, 0.0], "vy": [0.0, 0.0], "vz": [0.0, 3.0]})
    assert kinetic_energy_j(f) == pytest.approx(0.5 + 9.0)


def test_contact_network_signs_chains_and_periodic_image():
    # atoms 1-2-3 in a row bridged (pulled together), 4-5 pressed, across the periodic boundary
    entries = pd.DataFrame({
        "x1": [0.0100, 0.0103, L - 1e-4], "z1": [0.01, 0.01, 0.01],
        "x2": [0.0103, 0.0106, 1e-4], "z2": [0.01, 0.01, 0.01],
        "id1": [1, 2, 4], "id2": [2, 3, 5],
        # force on atom 1 from atom 2: bridges pull 1 towards 2 (+x), compression pushes 4 away from 5
        "fx": [1e-5, 1e-5, -2e-5], "fy": 0.0, "fz": 0.0, "delta": [-1e-5, -1e-5, 1e-6],
    })
    c = contact_frame(entries, L)
    assert list(np.sign(c.fn)) == [-1, -1, 1]
    assert c.x2.iloc[2] == pytest.approx(L + 1e-4)  # the nearest image
    chains = tension_chains(c)
    assert sorted(len(ch) for ch in chains) == [3]
    stats = network_stats(c, L, 0.0103, 20 * D)
    assert stats["n_tension"] == 2 and stats["n_compression"] == 1
    assert stats["tension_total_n"] == pytest.approx(2e-5)
    assert stats["tension_chain_mean_grains"] == 3 and stats["n_bridges_apart"] == 2


@pytest.mark.parametrize("removed", [2, 4, 8])
def test_crater_from_removed_grains_of_a_lattice(removed):
    """A square lattice of equal grains, 10 rows; `removed` adjacent grains taken out of the top two
    rows: the crater is `removed` grains wide (within one grain) and two grains deep."""
    from analysis.splash import pre_impact_surface, surface_after

    n = 100
    ix, iz = np.meshgrid(np.arange(n), np.arange(10))
    atoms = pd.DataFrame({"id": np.arange(ix.size) + 1, "x": (ix.ravel() + 0.5) * D,
                          "z": (iz.ravel() + 0.5) * D, "radius": D / 2,
                          "vx": 0.0, "vy": 0.0, "vz": 0.0})
    before = pre_impact_surface(atoms, -1, L, 1.0 * D)
    centre = 50
    gone = (np.abs(ix.ravel() - centre + 0.5) < removed / 2) & (iz.ravel() >= 8)
    after = surface_after(atoms[~gone], before, -1, 0.5 * D)
    c = crater(before, after, (centre) * D, 0.25 * D)
    assert c["crater_depth_m"] == pytest.approx(2 * D, rel=0.01)
    assert abs(c["crater_width_m"] - removed * D) <= D
