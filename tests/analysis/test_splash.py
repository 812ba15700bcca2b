"""Splash statistics on scenes whose answers are known by construction."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.contacts import PAIR_KEYWORDS, contact_frame, network_stats, tension_chains
from analysis.dumps import pair_gran_local_columns
from analysis.splash import (
    EJECTA_COLUMNS,
    G_M_S2,
    PULL_BACK_FRACTION,
    SurfaceProfile,
    _stack,
    analyse_impact,
    contact_network_stats,
    crater,
    ejecta_table,
    ejection_summary,
    energy_ratio,
    excavated_area_m2,
    incident_stats,
    kinetic_energy_j,
    rest_speed_m_s,
    surface_after,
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


def test_largest_fall_sees_a_hole_under_the_crater_threshold():
    from analysis.observables.crater import largest_fall_m

    before = flat_surface(0.01)
    x = before.x_m
    centre = 0.0125
    fall = np.where(np.abs(x - centre) < 2 * D, 0.2 * D, 0.0)  # under the 0.25 <d> crater threshold
    fall[np.abs(x - (centre + 8 * D)) < D] = 0.9 * D  # deeper, but outside a 10 <d> span
    after = type(before)(x, before.z_m - fall, before.length_m, before.window_m)
    assert crater(before, after, centre, 0.25 * D)["crater_depth_m"] == 0.0
    assert largest_fall_m(before, after, centre, 10 * D) == pytest.approx(0.2 * D)
    assert largest_fall_m(before, after, centre, 20 * D) == pytest.approx(0.9 * D)
    assert largest_fall_m(before, before, centre, 10 * D) == 0.0  # nothing fell: 0, not a rise
    risen = type(before)(x, before.z_m + 0.1 * D, before.length_m, before.window_m)
    assert largest_fall_m(before, risen, centre, 10 * D) == 0.0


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


# -------------------- folded in from tests/test_mutants_splash.py (before the tests mirrored the packages)
# analysis.splash where the mutation run found it unchecked: a constructed run read in both geometries,
# every number analyse_impact writes, and the edges of the definitions (an exact 1% departure, a grain
# exactly at a height, a return after exactly 0.8 of the free flight) on scenes made of exact binary numbers.


D_ROW = 2.5e-4
N = 40
L_ROW = N * D_ROW
TOP = 0.005
M = 2.0e-8
M_IN = 3.0e-8
INC = N + 1
DT = 1e-6
END_V20 = (0.3, 0.12, 0.4)  # grain 20 at t_end: flying
END_VIN = (2.0, 0.0, 1.0)  # the incident grain at t_end

# ---------------------------------------------------------------------------------------- a whole run

ATOM_COLUMNS = ["id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegay"]
SWAP = {"y": "z", "z": "y", "vy": "vz", "vz": "vy", "omegay": "omegaz", "omegaz": "omegay"}


def _header(columns, geometry):
    """A disks dump names the columns of the same values with y and z swapped (y is up in LIGGGHTS' 2D)."""
    return " ".join(SWAP.get(c, c) if geometry == "disks" else c for c in columns)


def _snapshot(step, columns, rows, geometry, what="ATOMS"):
    head = ["ITEM: TIMESTEP", str(step), f"ITEM: NUMBER OF {what}", str(len(rows)), "ITEM: BOX BOUNDS pp ff ff",
            f"0 {L}", "0 0.02", f"{-D} {D}", f"ITEM: {what} {columns}"]
    return "\n".join(head + [" ".join(f"{v:.12g}" for v in r) for r in rows]) + "\n"


def _pairs(geometry):
    """Bridges 22-23-24 near the target (20 <d>), a bridge 2-3 far from it, one compressed pair 30-31."""
    rows = []
    for a, b, fn in ((22, 23, -2e-5), (23, 24, -1e-5), (2, 3, -3e-5), (30, 31, 4e-5)):
        x1, x2 = (a - 0.5) * D_ROW, (b - 0.5) * D_ROW
        z = TOP - D_ROW / 2
        f = -fn  # on grain a from b along +x (b lies at +x of a): a pull is +x, a push -x
        delta = -1e-6 if fn < 0 else 1e-6
        pos = [x1, 0.0, z, x2, 0.0, z]
        force = [f, 0.0, 0.0]
        if geometry == "disks":
            pos = [x1, z, 0.0, x2, z, 0.0]
        rows.append(pos + [a, b, 0] + force + force + [0.0, 0.0, 0.0] + [delta])
    cols = " ".join(f"c_pgl[{k + 1}]" for k in range(len(pair_gran_local_columns(PAIR_KEYWORDS))))
    return _snapshot(1000, cols, rows, geometry, what="ENTRIES")


def make_run(root: Path, geometry: str = "monolayer", *, at_rest: bool = False, pairs: bool = True,
             bump: bool = False) -> Path:
    """40 bed grains at rest on a floor; at t_end grain 20 flies off, grain 21 sank two diameters, and the
    incident grain sits low in the bed at x = 30.5 <d>; at t = 0 the incident grain is above grain 20.
    With `bump`, grain 5 (15 <d> from grain 20) stands 3 <d> above the others throughout."""
    run = root / f"run_{geometry}_{at_rest}_{bump}"
    run.mkdir()
    bed = [[i + 1, 1, D_ROW / 2, M, (i + 0.5) * D_ROW, 0.0, TOP - D_ROW / 2, 0.0, 0.0, 0.0, 0.0] for i in range(N)]
    if bump:
        bed[4][6] += 3 * D_ROW
    inc0 = [INC, 1, D_ROW / 2, M_IN, 19.5 * D_ROW, 0.0, TOP + 10 * D_ROW, 4.9, 0.0, -1.0, 0.0]
    end = [r[:] for r in bed]
    v20 = (0.0, 0.0, 0.0) if at_rest else END_V20
    vin = (0.0, 0.0, 0.0) if at_rest else END_VIN
    end[19] = [20, 1, D_ROW / 2, M, 19.5 * D_ROW, 0.0, TOP + 5 * D_ROW, *v20, 0.0]
    end[20][6] = TOP - 2.5 * D_ROW
    inc1 = [INC, 1, D_ROW / 2, M_IN, 30.5 * D_ROW, 0.0, TOP + 0.4 * D_ROW, *vin, 0.0]
    cols = _header(ATOM_COLUMNS, geometry)
    (run / "dump.full").write_text(_snapshot(0, cols, bed + [inc0], geometry)
                                   + _snapshot(500, cols, bed + [inc0], geometry)
                                   + _snapshot(1000, cols, end + [inc1], geometry))
    inc_cols = _header(["id", "radius", "mass", "x", "z", "vx", "vz", "omegay"], geometry)
    text = ""
    for k in range(101):
        t = k * 1e-5
        if t < 0.0005:
            row = [INC, D_ROW / 2, M_IN, 4.9 * t, TOP + 10 * D_ROW - 1.0 * t - 0.5 * G_M_S2 * t * t, 4.9, -1.0 - G_M_S2 * t, 0]
        else:
            row = [INC, D_ROW / 2, M_IN, 0.003, TOP + 2 * D_ROW + (t - 0.0005) * 1.0, 2.0, 1.0, 0.0]
        text += _snapshot(10 * k, inc_cols, [row], geometry)
    (run / "dump.incident").write_text(text)
    mot_cols = _header(["id", "radius", "mass", "x", "z", "vx", "vz"], geometry)
    (run / "dump.motion").write_text("".join(
        _snapshot(step, mot_cols, [[20, D_ROW / 2, M, 19.5 * D_ROW, TOP + h * D_ROW, 0.3, 0.4],
                                   [INC, D_ROW / 2, M_IN, 0.003, TOP + (h + 2) * D_ROW, 2.0, 1.0]], geometry)
        for step, h in ((100, 0.2), (200, 0.7), (300, 1.3), (400, 2.5))))
    if pairs:
        (run / "dump.pairs").write_text(_pairs(geometry))
    sp = {"kind": "impact", "id": run.name, "numerics": {"timestep_s": DT}, "incident": {"id": INC},
          "derived": {"bed_length_m": L_ROW, "target_x_m": 20 * D_ROW, "launch": {"vx_m_s": 4.9, "vz_m_s": -1.0}},
          "point": {"grains": {"diameter_mean_m": D_ROW}, "impact": {"incident_velocity_m_s": 5.0},
                    "analysis": {}, "shortcuts": {"geometry": geometry}}}
    (run / "statepoint.json").write_text(json.dumps(sp))
    return run


def _scalars(out):
    return {k: v for k, v in out.items() if not isinstance(v, (list, dict))}


def test_every_number_of_a_constructed_run(tmp_path):
    out = analyse_impact(make_run(tmp_path))
    ke_end = 0.5 * M * sum(v * v for v in END_V20) + 0.5 * M_IN * sum(v * v for v in END_VIN)
    assert out["ke_in_j"] == pytest.approx(0.5 * M_IN * 25.0)
    assert out["ke_end_j"] == pytest.approx(ke_end)
    assert out["energy_ratio"] == pytest.approx(M_IN * 25.0 / (2 * ke_end))
    assert out["t_end_s"] == pytest.approx(1000 * DT)
    assert [t for t, _ in out["kinetic_energy_j"]] == pytest.approx([0.0, 500 * DT, 1000 * DT])
    ke_start = 0.5 * M_IN * (4.9**2 + 1.0)
    assert [e for _, e in out["kinetic_energy_j"]] == pytest.approx([ke_start, ke_start, ke_end])
    assert out["geometry"] == "monolayer"
    assert out["analysis"]["ejection_height_diameters"] == 1.0
    # one ejectum (grain 20; the incident grain in the motion dump is not one)
    assert (out["n_ej"], out["n_left"], out["n_returned"], out["n_pulled_back"]) == (1, 1, 0, 0)
    (grain,) = out["ejecta"]
    assert grain["id"] == 20 and grain["diameter_m"] == pytest.approx(D_ROW)
    assert grain["left_time_s"] == pytest.approx(200 * DT)  # first sample above h_lift = 0.5 <d>
    assert grain["ejection_time_s"] == pytest.approx(300 * DT)  # first above h_ej = 1 <d>
    assert grain["max_height_m"] == pytest.approx(2.5 * D_ROW)
    assert out["v_ej_t_end"] == pytest.approx(math.sqrt(sum(v * v for v in END_V20)))
    assert out["v_ej_launch"] == pytest.approx(0.5) and out["v_ej_all_left"] == pytest.approx(0.5)
    # the surfaces leave the incident grain out (it starts above grain 20 and ends low in the bed)
    assert max(out["surface_before"]["z_m"]) == pytest.approx(TOP)
    assert len(out["surface_after"]["x_m"]) == len(out["surface_after"]["z_m"]) == len(out["surface_before"]["x_m"])
    assert out["rim_height_m"] == 0.0
    assert out["crater_depth_m"] == pytest.approx(2 * D_ROW, rel=0.05)
    # the contact network: the bridges near the target form one chain of three grains
    assert (out["n_tension"], out["n_compression"]) == (3, 1)
    assert out["n_tension_chains_near_crater"] == 1 and out["tension_chain_max_grains"] == 3


def test_disks_read_as_the_monolayer(tmp_path):
    mono = analyse_impact(make_run(tmp_path, "monolayer"))
    disks = analyse_impact(make_run(tmp_path, "disks"))
    assert disks["geometry"] == "disks"
    a, b = _scalars(mono), _scalars(disks)
    assert a.keys() == b.keys()
    for key in a:
        if key == "geometry":
            continue
        assert b[key] == pytest.approx(a[key], nan_ok=True), key
    pd.testing.assert_frame_equal(pd.DataFrame(disks["ejecta"]), pd.DataFrame(mono["ejecta"]))
    assert disks["surface_after"]["z_m"] == pytest.approx(mono["surface_after"]["z_m"])


def test_analysis_overrides_apply(tmp_path):
    out = analyse_impact(make_run(tmp_path), {"ejection_height_diameters": 3.0})
    assert out["analysis"]["ejection_height_diameters"] == 3.0
    assert out["n_ej"] == 0 and out["n_left"] == 1  # it rose to 2.5 <d> only


def test_nothing_moving_at_the_end_has_no_energy_ratio(tmp_path):
    out = analyse_impact(make_run(tmp_path, at_rest=True))
    assert out["ke_end_j"] == 0.0 and math.isnan(out["energy_ratio"])


def test_a_bed_at_rest_by_the_runs_own_speed_has_no_energy_ratio():
    creeping = np.array([1.0e-4, 2.9e-3, 0.0])  # m/s: the fastest grain just under a wet bed's sleep speed
    assert math.isnan(energy_ratio(1.0e-7, 1.0e-14, creeping, 3.0e-3))
    assert math.isnan(energy_ratio(1.0e-7, 1.0e-14, np.array([3.0e-3]), 3.0e-3))  # at the speed: at rest
    moving = np.array([1.0e-4, 3.1e-3])
    assert energy_ratio(1.0e-7, 1.0e-14, moving, 3.0e-3) == pytest.approx(1.0e7)
    assert energy_ratio(1.0e-7, 1.0e-30, creeping, None) == pytest.approx(1.0e23)  # no criterion: only 0 is at rest
    assert math.isnan(energy_ratio(1.0e-7, 0.0, moving, None))
    assert math.isnan(energy_ratio(1.0e-7, 1.0e-9, np.array([]), 3.0e-3))


def test_the_speed_at_rest_is_the_impacts_sleep_speed_else_the_settling_criterion():
    point = {"bed": {"settle_velocity_m_s": 1.0e-5}}
    asleep = {"point": point, "shortcuts": {"sleep_after_impact_s": 0.005, "sleep_speed_m_s": 3.0e-3}}
    awake = {"point": point, "shortcuts": {"sleep_after_impact_s": None, "sleep_speed_m_s": 1.0e-3}}
    assert rest_speed_m_s(asleep) == 3.0e-3
    assert rest_speed_m_s(awake) == 1.0e-5 and rest_speed_m_s({"point": point}) == 1.0e-5
    assert rest_speed_m_s({"point": {}}) is None


def test_a_run_without_pairs_has_no_network_numbers(tmp_path):
    out = analyse_impact(make_run(tmp_path, pairs=False))
    assert "n_tension" not in out and out["n_ej"] == 1


def test_stack_of_snapshots(tmp_path):
    run = make_run(tmp_path)
    frame = _stack(run / "dump.motion", DT)
    assert list(frame.index) == list(range(8))
    assert list(frame.time) == pytest.approx([t * DT for t in (100, 100, 200, 200, 300, 300, 400, 400)])
    (run / "dump.empty").write_text("")
    with pytest.raises(ValueError, match="no snapshots"):
        _stack(run / "dump.empty", DT)


# ------------------------------------------------------------------------------- the incident grain

FLAT = SurfaceProfile(x_m=(np.arange(8) + 0.5) * 0.125, z_m=np.zeros(8), length_m=1.0, window_m=0.5)


def _track(rows):
    return pd.DataFrame(rows, columns=["time", "x", "z", "vx", "vz"])


def _free(t, launch):
    return launch["vz_m_s"] - G_M_S2 * t


def test_no_contact_leaves_every_number_undefined():
    launch = {"vx_m_s": 4.0, "vz_m_s": -1.0}
    t = np.arange(0.0, 0.01, 0.001)
    out = incident_stats(_track(np.column_stack([t, 4.0 * t, 1.0 - t, np.full_like(t, 4.0), _free(t, launch)])),
                         FLAT, launch, 0.25, 100.0)
    assert out == {"impact_time_s": out["impact_time_s"], "impact_speed_m_s": out["impact_speed_m_s"],
                   "impact_angle_deg": out["impact_angle_deg"], "rebounded": False, "e_r": out["e_r"],
                   "rebound_speed_m_s": out["rebound_speed_m_s"], "rebound_angle_deg": out["rebound_angle_deg"],
                   "rebound_time_s": out["rebound_time_s"]}
    assert all(math.isnan(v) for k, v in out.items() if k != "rebounded")


def test_a_departure_of_exactly_one_percent_is_not_yet_contact():
    """V_in 100: vx off the free flight by exactly 1.0 at sample 1, by 2.0 from sample 2."""
    launch = {"vx_m_s": 4.0, "vz_m_s": -1.0}
    rows = []
    for k, vx in enumerate((4.0, 5.0, 6.0, 6.0)):
        t = k * 0.001
        rows.append([t, 4.0 * t, 1.0, vx, _free(t, launch)])
    out = incident_stats(_track(rows), FLAT, launch, 0.25, 100.0)
    assert out["impact_time_s"] == 0.002
    assert out["impact_speed_m_s"] == pytest.approx(math.hypot(5.0, _free(0.001, launch)))


def test_impact_at_the_first_sample_and_its_angle():
    launch = {"vx_m_s": 4.0, "vz_m_s": -1.0}
    rows = [[0.0, 0.0, 1.0, 9.0, -3.0], [0.001, 0.01, 1.0, 4.0, _free(0.001, launch)]]
    out = incident_stats(_track(rows), FLAT, launch, 0.25, 5.0)
    assert out["impact_time_s"] == 0.0
    assert out["impact_speed_m_s"] == pytest.approx(math.hypot(9.0, 3.0))  # the first sample itself
    assert out["impact_angle_deg"] == pytest.approx(math.degrees(math.atan2(3.0, 9.0)))  # below horizontal: > 0


def test_rebound_is_the_first_sample_above_the_height_moving_up():
    """After contact: up inside the bed (below h), then resting above h (vz = 0), then rising above h."""
    launch = {"vx_m_s": 4.0, "vz_m_s": -1.0}
    rows = [[0.000, 0.00, 0.50, 4.0, _free(0.0, launch)],
            [0.001, 0.10, 0.40, 4.0, 0.75],   # contact begins, deflected upwards well above the surface
            [0.002, 0.12, 0.125, 1.0, 0.5],   # moving up inside the bed, below h = 0.25
            [0.003, 0.14, 0.25, 1.0, 0.5],    # exactly at h: not above it
            [0.004, 0.16, 0.375, 1.0, 0.0],   # above h, at rest (on a heap)
            [0.005, 0.18, 0.5, 3.0, 4.0]]     # above h, moving up: the rebound
    out = incident_stats(_track(rows), FLAT, launch, 0.25, 5.0)
    assert out["impact_time_s"] == 0.001
    assert out["rebounded"] and out["rebound_time_s"] == 0.005
    assert out["rebound_speed_m_s"] == 5.0
    assert out["rebound_angle_deg"] == pytest.approx(math.degrees(math.atan2(4.0, 3.0)))
    assert out["e_r"] == pytest.approx(5.0 / math.hypot(4.0, -1.0))


def test_rebound_height_is_over_the_local_surface():
    raised = SurfaceProfile(x_m=FLAT.x_m, z_m=np.full(8, 10.0), length_m=1.0, window_m=0.5)
    launch = {"vx_m_s": 4.0, "vz_m_s": -1.0}
    rows = [[0.0, 0.0, 11.0, 4.0, -1.0], [0.001, 0.1, 10.0, 1.0, 0.5], [0.002, 0.1, 10.125, 1.0, 0.5],
            [0.003, 0.1, 10.5, 1.0, 0.5]]
    out = incident_stats(_track(rows), raised, launch, 0.25, 5.0)
    assert out["rebound_time_s"] == 0.003


# ------------------------------------------------------------------------------------------ ejecta

H = 0.25  # ejection height
LIFT = 0.125


def _motion_rows(rows):
    return pd.DataFrame(rows, columns=["time", "id", "radius", "x", "z", "vx", "vz"])


def test_exact_heights_and_rests_are_not_crossings():
    rows = [[0.0, 1, 0.05, 0.1, 0.25, 0.0, 1.0],     # grain 1: exactly at h_ej, moving up: not ejected
            [0.0, 2, 0.05, 0.3, 0.5, 0.0, 0.0],      # grain 2: above h_ej but at rest: not a crossing
            [0.001, 2, 0.05, 0.3, 0.5, 0.0, 0.0],
            [0.0, 3, 0.05, 0.5, 0.125, 0.0, 1.0],    # grain 3: exactly at h_lift: has not left
            [0.0, 4, 0.05, 0.7, 0.2, 0.0, 1.0]]      # grain 4: between h_lift and h_ej: left, not ejected
    table = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT)
    assert list(table.id) == [1, 4]
    assert list(table.ejected) == [False, False]


def test_default_lift_height_is_the_ejection_height():
    rows = [[0.0, 4, 0.05, 0.7, 0.2, 0.0, 1.0], [0.0, 5, 0.05, 0.8, 0.375, 0.0, 1.0]]
    table = ejecta_table(_motion_rows(rows), FLAT, 99, H)
    assert list(table.id) == [5] and list(table.ejected) == [True]


def test_nothing_left_gives_the_columns():
    empty = ejecta_table(_motion_rows([]), FLAT, 99, H, LIFT)
    assert list(empty.columns) == EJECTA_COLUMNS and empty.empty
    only_incident = ejecta_table(_motion_rows([[0.0, 99, 0.05, 0.1, 1.0, 0.0, 1.0]]), FLAT, 99, H, LIFT)
    assert list(only_incident.columns) == EJECTA_COLUMNS and only_incident.empty
    resting = ejecta_table(_motion_rows([[0.0, 1, 0.05, 0.1, 0.0, 0.0, 0.0]]), FLAT, 99, H, LIFT)
    assert list(resting.columns) == EJECTA_COLUMNS and resting.empty


def test_returns_pull_backs_and_the_final_snapshot():
    vz = 0.5
    back = PULL_BACK_FRACTION * (2.0 * vz / G_M_S2)  # exactly the limit
    rows = [
        # grain 1: leaves at t = 0 with vz 0.5, back below h_lift moving down after exactly 0.8 of its flight
        [0.0, 1, 0.05, 0.1, 0.375, 0.0, vz], [back, 1, 0.05, 0.1, 0.0625, 0.0, -0.5],
        # grain 2: leaves, comes down below h_lift but still moving up (knocked), then down: returns at 0.003
        [0.0, 2, 0.05, 0.3, 0.375, 0.0, vz], [0.002, 2, 0.05, 0.3, 0.0625, 0.0, 0.5],
        [0.003, 2, 0.05, 0.3, 0.0625, 0.0, -0.5],
        # grain 3: leaves, then back at rest below h_lift exactly at it (vz 0): no return seen in motion
        [0.0, 3, 0.05, 0.5, 0.375, 0.0, vz], [0.002, 3, 0.05, 0.5, 0.125, 0.0, -0.5],
        [0.003, 3, 0.05, 0.5, 0.0625, 0.0, 0.0],
        # grain 4: leaves and is still up at the end (not in the bed in the final snapshot)
        [0.0, 4, 0.05, 0.7, 0.375, 0.0, vz],
    ]
    final = pd.DataFrame({"id": [1, 2, 3, 4], "x": [0.1, 0.3, 0.5, 0.7], "z": [0.0, 0.0, 0.0, 0.125],
                          "vx": [0.0, 0.0, 0.0, 0.3], "vy": [0.0, 0.0, 0.0, 0.12], "vz": [0.0, 0.0, 0.0, 0.4]})
    table = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT, final=final).set_index("id")
    assert table.return_time_s[1] == back and not table.pulled_back[1]
    assert table.return_time_s[2] == 0.003
    assert math.isnan(table.return_time_s[3]) and table.returned[3]  # back in the bed in the final snapshot
    assert not table.returned[4]  # exactly at h_lift at t_end is not below it
    assert table.speed_t_end_m_s[4] == pytest.approx(math.sqrt(0.3**2 + 0.12**2 + 0.4**2))
    assert table.diameter_m[1] == 0.1
    assert table.max_height_m[1] == 0.375
    assert table.ejected.tolist() == [True, True, True, True]
    no_final = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT).set_index("id")
    assert no_final.speed_t_end_m_s.dtype == float and no_final.speed_t_end_m_s.isna().all()
    assert not no_final.returned[3]


def test_ejecta_table_does_not_depend_on_the_row_order():
    """A grain's first crossing and its return are its first samples in time, whatever order the motion
    rows come in: the table of shuffled rows is the table of rows in time order."""
    rows = [[0.0, 1, 0.05, 0.1, 0.375, 0.0, 0.5], [0.001, 1, 0.05, 0.1, 0.5, 0.0, 0.2],
            [0.002, 1, 0.05, 0.1, 0.0625, 0.0, -0.5], [0.003, 1, 0.05, 0.1, 0.03, 0.0, -0.4],
            [0.0, 2, 0.05, 0.3, 0.1, 0.0, 0.1], [0.001, 2, 0.05, 0.3, 0.2, 0.0, 0.3],
            [0.002, 2, 0.05, 0.3, 0.3, 0.0, 0.2], [0.004, 2, 0.05, 0.3, 0.05, 0.0, -0.6]]
    in_order = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT)
    shuffled = [rows[k] for k in (7, 2, 5, 0, 3, 6, 1, 4)]
    pd.testing.assert_frame_equal(ejecta_table(_motion_rows(shuffled), FLAT, 99, H, LIFT), in_order)
    assert in_order.left_time_s.tolist() == [0.0, 0.001] and in_order.return_time_s.tolist() == [0.002, 0.004]
    assert in_order.ejection_time_s.tolist() == [0.0, 0.002] and in_order.max_height_m.tolist() == [0.5, 0.3]


def test_ejecta_table_ids_and_order():
    rows = [[0.0, 7.0, 0.05, 0.1, 0.375, 0.0, 1.0], [0.0, 3.0, 0.05, 0.2, 0.375, 0.0, 1.0]]
    table = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT)
    assert list(table.columns) == EJECTA_COLUMNS
    assert table.id.dtype == np.int64 and list(table.id) == [3, 7]
    assert list(table.index) == [0, 1]


def test_ejection_summary_counts_and_defaults():
    rows = [[0.0, 1, 0.05, 0.1, 0.375, 0.3, 0.4], [0.002, 1, 0.05, 0.1, 0.0625, 0.0, -0.5],
            [0.0, 2, 0.05, 0.3, 0.375, 0.6, 0.8], [0.0, 3, 0.05, 0.5, 0.2, 0.0, 1.0]]
    final = pd.DataFrame({"id": [1, 2, 3], "x": [0.1, 0.3, 0.5], "z": [0.0, 1.0, 0.0], "vx": [0.0, 1.0, 0.0],
                          "vy": [0.0, 0.0, 0.0], "vz": [0.0, 0.0, 0.0]})
    table = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT, final=final)
    s = ejection_summary(table)  # the default definition is the launch speed
    assert s["v_ej"] == s["v_ej_launch"] == pytest.approx(0.75)
    assert s["v_ej_t_end"] == pytest.approx(0.5)  # grain 1 at rest, grain 2 at 1 m/s
    assert (s["n_ej"], s["n_left"], s["n_returned"], s["n_pulled_back"], s["n_ej_pulled_back"]) == (2, 3, 2, 1, 1)
    for empty in (table.iloc[:0], pd.DataFrame()):
        e = ejection_summary(empty)
        assert (e["n_ej"], e["n_left"], e["n_returned"], e["n_pulled_back"], e["n_ej_pulled_back"]) == (0, 0, 0, 0, 0)
        assert math.isnan(e["v_ej"]) and math.isnan(e["v_ej_t_end"]) and math.isnan(e["ejection_angle_deg"])


# ------------------------------------------------------------------------------------------ craters

def _profiles(fall):
    before = SurfaceProfile(x_m=(np.arange(16) + 0.5) / 16, z_m=np.ones(16), length_m=1.0, window_m=0.25)
    return before, SurfaceProfile(before.x_m, before.z_m - np.asarray(fall, float), 1.0, 0.25)


def test_no_crater_gives_zeros():
    before, after = _profiles(np.zeros(16))
    c = crater(before, after, 0.5, 0.25)
    assert c == {"crater_width_m": 0.0, "crater_depth_m": 0.0, "crater_area_m2": 0.0,
                 "crater_centre_x_m": c["crater_centre_x_m"], "rim_height_m": 0.0}
    assert math.isnan(c["crater_centre_x_m"])


def test_rim_height_is_the_largest_rise():
    fall = np.zeros(16)
    fall[3] = -0.125
    assert crater(*_profiles(fall), 0.5, 0.25)["rim_height_m"] == 0.125


def test_a_fall_of_exactly_the_threshold_is_no_crater():
    fall = np.zeros(16)
    fall[8] = 0.25
    assert crater(*_profiles(fall), 0.53125, 0.25)["crater_width_m"] == 0.0
    fall[7] = 0.5  # a crater one bin wide; its neighbour at exactly the threshold is not part of it
    c = crater(*_profiles(fall), 0.53125, 0.25)
    assert c["crater_width_m"] == 1 / 16 and c["crater_depth_m"] == 0.5


def test_crater_found_beside_the_target():
    """The deepest bin within two bins of the target starts the crater, on either side; farther is not looked at."""
    for side in (-2, -1, 1, 2):
        fall = np.zeros(16)
        fall[4 + side] = 0.5
        c = crater(*_profiles(fall), (4 + 0.5) / 16, 0.25)
        assert c["crater_centre_x_m"] == (4 + side + 0.5) / 16, side
    fall = np.zeros(16)
    fall[4 + 3] = 0.5
    fall[4 - 3] = 0.5
    assert crater(*_profiles(fall), (4 + 0.5) / 16, 0.25)["crater_width_m"] == 0.0
    # two craters near the target: the deeper one is taken, whatever its index
    fall = np.zeros(16)
    fall[3], fall[5] = 0.75, 0.5
    c = crater(*_profiles(fall), (4 + 0.5) / 16, 0.25)
    assert c["crater_depth_m"] == 0.75 and c["crater_centre_x_m"] == 3.5 / 16


def test_crater_off_the_middle_of_the_bed():
    fall = np.zeros(16)
    fall[2:4] = [0.5, 1.0]
    c = crater(*_profiles(fall), 0.2, 0.25)
    assert c["crater_centre_x_m"] == 3.5 / 16 and c["crater_width_m"] == 2 / 16
    assert c["crater_area_m2"] == 1.5 / 16


def test_surface_after_keeps_the_bins_and_leaves_out_the_airborne():
    x = (np.arange(8) + 0.5) * 0.125
    before = surface_profile(x, np.zeros(8), np.full(8, 0.0625), 1.0, 0.25, bin_width_m=0.125)
    last = pd.DataFrame({"id": [1, 2, 3, 99], "x": [0.0625, 0.5625, 0.8125, 0.3125],
                         "z": [0.0, 0.125, 0.5, 0.0], "radius": 0.0625})
    after = surface_after(last, before, 99, 0.125)
    assert after.bin_width_m == before.bin_width_m and after.x_m.size == before.x_m.size
    # grain 2 exactly at h_lift is still in the bed; grain 3 is airborne; the incident grain is left out
    assert after.at(0.5625) == 0.1875
    assert after.at(0.8125) < 0.5


def test_kinetic_energy_counts_every_component():
    f = pd.DataFrame({"mass": [2.0], "vx": [0.5], "vy": [3.0], "vz": [0.25]})
    assert kinetic_energy_j(f) == pytest.approx(0.5 * 2.0 * (0.25 + 9.0 + 0.0625))


# ------------------------------------------------- tests written against the survivors of the second run

RAISED = SurfaceProfile(x_m=(np.arange(8) + 0.5) * 0.125, z_m=np.full(8, 0.5), length_m=1.0, window_m=0.5)


def test_back_in_the_bed_at_t_end_is_measured_over_the_surface():
    """Over a surface at z = 0.5 m: grain 1 left and lies at rest on the surface in the last snapshot (its
    return was not sampled by the motion dump): it returned; grain 2 is still 0.2 m above it: it did not."""
    rows = [[0.0, 1, 0.05, 0.1, 0.875, 0.0, 0.5], [0.0, 2, 0.05, 0.3, 0.875, 0.0, 0.5]]
    final = pd.DataFrame({"id": [1, 2], "x": [0.1, 0.3], "z": [0.5, 0.7], "vx": [0.0, 0.1], "vy": [0.0, 0.0],
                          "vz": [0.0, 0.1]})
    table = ejecta_table(_motion_rows(rows), RAISED, 99, H, LIFT, final=final).set_index("id")
    assert table.returned.tolist() == [True, False]
    assert table.return_time_s.isna().all()


def test_pulled_back_counts_the_flight_from_the_moment_it_left():
    """A grain leaving at t = 0.1 s with vz = 0.5 m/s (free flight 0.102 s) and back 0.02 s later was
    pulled back; one back 0.1 s later (more than 0.8 of its flight) fell back by gravity."""
    vz = 0.5
    rows = [[0.1, 1, 0.05, 0.1, 0.375, 0.0, vz], [0.12, 1, 0.05, 0.1, 0.0625, 0.0, -0.5],
            [0.1, 2, 0.05, 0.3, 0.375, 0.0, vz], [0.2, 2, 0.05, 0.3, 0.0625, 0.0, -0.5]]
    table = ejecta_table(_motion_rows(rows), FLAT, 99, H, LIFT).set_index("id")
    assert 0.02 < PULL_BACK_FRACTION * 2 * vz / G_M_S2 < 0.1
    assert table.returned.tolist() == [True, True]
    assert table.pulled_back.tolist() == [True, False]


def test_a_bump_far_away_does_not_raise_the_surface_under_the_ejecta(tmp_path):
    """The local surface is the top grain within surface_window_diameters (2 <d>): grain 5 standing 3 <d>
    high 15 <d> away leaves grain 20's heights, and so the splash, as they are."""
    flat, bumped = analyse_impact(make_run(tmp_path)), analyse_impact(make_run(tmp_path, bump=True))
    assert (bumped["n_ej"], bumped["n_left"]) == (flat["n_ej"], flat["n_left"]) == (1, 1)
    assert bumped["ejecta"][0]["max_height_m"] == pytest.approx(2.5 * D_ROW)


def test_the_speed_definition_chosen_is_v_ej(tmp_path):
    run = make_run(tmp_path)
    for definition, key in (("t_end", "v_ej_t_end"), ("all_left", "v_ej_all_left"), ("launch", "v_ej_launch")):
        out = analyse_impact(run, {"ejection_speed_definition": definition})
        assert out["analysis"]["ejection_speed_definition"] == definition and out["v_ej"] == out[key]
    assert out["v_ej_t_end"] == pytest.approx(math.sqrt(sum(v * v for v in END_V20))) != out["v_ej_launch"]


def test_a_bridge_across_the_periodic_boundary_is_in_tension(tmp_path):
    """Grain 1 at x = 0.2 <d> and grain 40 at L - 0.3 <d> are 0.5 <d> apart across x = 0; the bridge pulls
    grain 1 towards grain 40's image at -0.3 <d>: a tension contact, its midpoint at the impact point x = 0."""
    run = tmp_path / "run"
    run.mkdir()
    z = TOP - D_ROW / 2
    f = 2e-5
    row = [0.2 * D_ROW, 0.0, z, L_ROW - 0.3 * D_ROW, 0.0, z, 1, 40, 1, -f, 0.0, 0.0, -f, 0.0, 0.0, 0.0, 0.0, 0.0, -0.5 * D_ROW]
    cols = " ".join(f"c_pgl[{k + 1}]" for k in range(len(pair_gran_local_columns(PAIR_KEYWORDS))))
    (run / "dump.pairs").write_text(_snapshot(1000, cols, [row], "monolayer", what="ENTRIES"))
    out = contact_network_stats(run, L_ROW, 0.0, 4 * D_ROW, "monolayer")
    assert (out["n_tension"], out["n_compression"]) == (1, 0)
    assert out["tension_total_n"] == pytest.approx(f, rel=1e-9)
    assert out["n_tension_chains_near_crater"] == 1 and out["tension_chain_max_grains"] == 2


def test_rises_within_a_bridges_reach_pulled_back_and_escaped():
    """Four bed grains at z = 1 mm in the first snapshot, rise level 0.1 <d> (25 um): grain 1 rises at
    0.1 m/s and is back 5 ms later (free flight 20.4 ms: pulled back); grain 2 the same, back 20 ms
    later (gravity: not pulled back); grain 3 rises 0.05 <d> only; grain 4 rises and leaves the surface.
    The incident grain (id 9) is never counted."""
    from analysis.observables.rises import rise_summary, rise_table

    rise = 0.1 * D
    first = pd.DataFrame({"id": [1, 2, 3, 4, 9], "z": [1e-3] * 4 + [5e-3]})
    rows = []
    for gid, back_after in ((1, 0.005), (2, 0.020), (4, None)):
        rows += [(gid, 0.010, 1e-3 + 2 * rise, 0.1), (gid, 0.011, 1e-3 + 3 * rise, 0.05)]
        if back_after is not None:
            rows.append((gid, 0.010 + back_after, 1e-3 + 0.5 * rise, -0.1))
    rows += [(3, 0.010, 1e-3 + 0.5 * rise, 0.1), (9, 0.0, 4e-3, -1.0), (9, 0.012, 1e-3 + 5 * rise, 0.5)]
    motion = pd.DataFrame(rows, columns=["id", "time", "z", "vz"])
    table = rise_table(motion, first, incident_id=9, rise_m=rise)
    assert list(table.id) == [1, 2, 4]
    assert list(table.pulled_back) == [True, False, False]
    summary = rise_summary(table, left_ids=np.array([4]))
    assert summary == {"n_rose": 3, "n_rose_pulled_back": 1, "rose_pulled_back_fraction": pytest.approx(1 / 3),
                       "escape_fraction": pytest.approx(1 / 3)}
    nothing = rise_summary(rise_table(motion[motion.id == 3], first, 9, rise), np.array([], dtype=int))
    assert nothing["n_rose"] == 0 and math.isnan(nothing["rose_pulled_back_fraction"])
