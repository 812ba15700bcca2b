"""The diagnostics behind a wet verdict, on constructed data: the escape filter, the bridge-rupture
times of ejecta and the bridges pulling across a gap."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from scipy import integrate

from analysis import capillary, escape
from analysis.bridge_times import _last_rupture, bridged, pair_rupture_distance_m, rupture_times
from analysis.figures import FIGURE_FILES
from analysis.figures.bridges import KIND, separated_bridges
from analysis.figures.escape import fig_escape_filter, regimes
from analysis.figures.snapshot import Scene, Window, plot_scenes

R, RHO, GAMMA = 1.25e-4, 2650.0, 0.025
VOLUME = 0.0398 * 4 / 3 * math.pi * R**3  # a w = 0.03 bridge of the moisture mapping


@pytest.mark.parametrize("model", ["easo", "washino"])
def test_the_rupture_work_is_the_force_integrated_to_the_rupture_distance(model):
    force = capillary.washino_force_N if model == "washino" else capillary.easo_force_N
    s_c = capillary.rupture_distance_m(VOLUME)
    start = escape.WASHINO_START * R if model == "washino" else 0.0
    exact, _ = integrate.quad(lambda d: float(force(R, R, d, VOLUME, GAMMA)), start, s_c, limit=200)
    assert escape.rupture_work_j(model, R, VOLUME, GAMMA) == pytest.approx(exact, rel=2e-3)
    # twice the surface tension, twice the work; the work is not that of a constant contact force
    assert escape.rupture_work_j(model, R, VOLUME, 2 * GAMMA) == pytest.approx(2 * exact, rel=2e-3)
    assert exact < float(force(R, R, start, VOLUME, GAMMA)) * s_c


def test_escape_speeds_and_the_filter_on_known_speeds():
    m = escape.grain_mass_kg(2 * R, RHO)
    assert m == pytest.approx(RHO * math.pi * (2 * R) ** 3 / 6)
    assert escape.grain_mass_kg(2 * R, RHO, "disks") == pytest.approx(RHO * math.pi * R**2)
    w = 0.5 * m * 0.3**2  # the work that stops a 0.3 m/s grain
    assert escape.escape_speed_m_s(w, m, 1) == pytest.approx(0.3)
    assert escape.escape_speed_m_s(w, m, 2) == pytest.approx(0.3 * math.sqrt(2))
    f = escape.filtered(np.array([0.1, 0.3, 0.5, np.nan]), 0.3)
    assert f.passing_fraction == pytest.approx(1 / 3) and f.mean_speed_m_s == pytest.approx(0.4)
    assert math.isnan(escape.filtered(np.array([0.1]), 0.3).mean_speed_m_s)


def test_a_bridge_lives_within_the_pairs_rupture_distance_across_the_periodic_edge():
    s_c = 0.4 * R
    assert pair_rupture_distance_m(s_c, R, R, R) == pytest.approx(s_c)
    assert pair_rupture_distance_m(s_c, R, 2 * R, 2 * R) == pytest.approx(2 * s_c)
    length = 100 * R
    near = pd.DataFrame({"x": [length - R - 0.5 * s_c], "z": [0.0], "radius": [R]})  # across x = 0
    far = near.assign(x=length - R - 1.5 * s_c)
    assert bridged(R, 0.0, R, near, length, s_c, R)
    assert not bridged(R, 0.0, R, far, length, s_c, R)
    itself = pd.DataFrame({"x": [R], "z": [0.0], "radius": [R]})
    assert not bridged(R, 0.0, R, itself, length, s_c, R)


def test_the_last_bed_bridge_breaks_at_the_first_sample_free_of_bridges():
    samples = [(0.0, True), (1.0, True), (2.0, False), (3.0, True), (4.0, False)]  # lands at 3: a new bridge
    assert _last_rupture(samples) == {"rupture_time_s": 2.0, "never_free": False}
    cluster = _last_rupture([(0.0, True), (1.0, True)])
    assert cluster["never_free"] and math.isnan(cluster["rupture_time_s"])
    assert _last_rupture([(0.5, False)])["rupture_time_s"] == 0.5


def _scene(full, motion, s_c, length):
    """An ImpactContext's few parts that rupture_times reads: snapshots every 1 s, motion rows (id, x, z, time)."""
    snaps = [SimpleNamespace(timestep=int(t), atoms=pd.DataFrame(a, columns=["id", "x", "z"]).assign(radius=R))
             for t, a in full]
    return SimpleNamespace(statepoint={"capillary": {"rupture_distance_mean_m": s_c}}, diameter_m=2 * R,
                           full=snaps, dt_s=1.0, geometry="monolayer", length_m=length,
                           motion=pd.DataFrame(motion, columns=["id", "x", "z", "time"]).assign(radius=R))


def test_rupture_times_read_the_first_free_sample_against_moved_and_resting_neighbours():
    s_c, length = 0.4 * R, 100 * R
    touching, apart = 2 * R + 0.5 * s_c, 2 * R + 2 * s_c
    rest = [(1, 0.0, 0.0), (2, touching, 0.0), (3, 40 * R, 0.0), (4, 40 * R + touching, 0.0), (5, 80 * R, 0.0),
            (6, 80 * R + touching, 0.0)]
    # grain 2 rises off grain 1 (free at t = 2, then lands back on it); 3 and 4 fly off together, never
    # apart; 5 rests held by 6 until 6 moves away at t = 1 (only the motion dump knows where 6 is then)
    motion = [(2, touching, 0.0, 1.0), (2, touching, apart, 2.0), (2, touching, 0.0, 3.0),
              (3, 40 * R, 3 * R, 1.0), (4, 40 * R + touching, 3 * R, 1.0),
              (3, 40 * R, 9 * R, 2.0), (4, 40 * R + touching, 9 * R, 2.0),
              (5, 80 * R, 0.0, 0.0), (6, 80 * R + apart, 0.0, 1.0), (5, 80 * R, 0.0, 1.0)]
    ctx = _scene([(0, rest)], motion, s_c, length)
    out = rupture_times(ctx, [2, 3, 4, 5]).set_index("id")
    assert out.loc[2, "rupture_time_s"] == 2.0 and not out.loc[2, "never_free"]  # landing again is a new bridge
    assert out.loc[[3, 4], "never_free"].all() and out.loc[[3, 4], "rupture_time_s"].isna().all()
    assert out.loc[5, "rupture_time_s"] == 1.0  # held by 6 where the snapshot has it, free where the dump has it
    # across the periodic edge: grain 2 sits at x = length - touching + its neighbour at 0: held, then free
    wrap = [(2, length - touching, 0.0, 1.0), (2, length - apart, 0.0, 2.0)]
    ctx = _scene([(0, [(1, 0.0, 0.0), (2, length - touching, 0.0)])], wrap, s_c, length)
    assert rupture_times(ctx, [2]).rupture_time_s.tolist() == [2.0]
    assert rupture_times(_scene([(0, rest)], motion, None, length), [2]).empty  # a dry run: no bridges


def test_only_a_pull_across_a_gap_is_a_separated_bridge(tmp_path):
    contacts = pd.DataFrame({"x1": [0.0, 0.0, 0.0], "z1": [0.0, 1e-3, 2e-3], "x2": [3e-4, 2.5e-4, 2.5e-4],
                             "z2": [0.0, 1e-3, 2e-3], "fn": [-1e-5, -1e-5, 1e-4], "f_abs": [1e-5, 1e-5, 1e-4],
                             "delta": [-5e-5, 1e-6, -1e-6]})
    assert list(separated_bridges(contacts)) == [True, False, False]
    assert not separated_bridges(contacts.drop(columns="delta")).any()
    atoms = pd.DataFrame({"id": [1, 2], "x": [0.0, 3e-4], "z": [0.0, 0.0], "radius": [1.25e-4] * 2})
    scene = Scene(Window(0.0, -2e-3, 2e-3, -1e-3, 3e-3), atoms=atoms, contacts=contacts, d_mean_m=2.5e-4)
    out = plot_scenes(KIND, [scene], tmp_path / FIGURE_FILES[KIND])
    assert out.exists() and out.stat().st_size > 0


def _tables(wet_speed: float):
    runs = pd.DataFrame({"run_id": ["d0", "d1", "w0", "w1"], "moisture": [0.0, 0.0, 0.03, 0.03],
                         "grains.diameter_mean_m": 2 * R, "grains.density_kg_m3": RHO, "geometry": "monolayer",
                         "capillary.model": [None, None, "easo", "easo"],
                         "capillary.bond_number": [np.nan, np.nan, 79.0, 79.0],
                         "capillary.viscosity_pa_s": [np.nan, np.nan, 0.01, 0.01],
                         "capillary.bridge_volume_mean_m3": [np.nan, np.nan, VOLUME, VOLUME],
                         "capillary.surface_tension_n_m": [np.nan, np.nan, GAMMA, GAMMA],
                         "capillary.contact_angle_deg": 0.0})
    dry = np.random.default_rng(2).exponential(0.25, 200)
    ejecta = pd.DataFrame({"run_id": np.repeat(["d0", "d1"], 100), "ejected": True, "ejection_speed_m_s": dry})
    wet = pd.DataFrame({"run_id": ["w0", "w1"], "ejected": True, "ejection_speed_m_s": [wet_speed] * 2})
    return runs, pd.concat([ejecta, wet], ignore_index=True)


def test_the_escape_figure_has_one_panel_per_wet_regime(tmp_path):
    runs, ejecta = _tables(0.6)
    found = regimes(runs)
    assert len(found) == 1 and found[0][0]["capillary.bond_number"] == 79.0
    assert regimes(runs[runs.moisture == 0]) == []
    out = fig_escape_filter(runs, ejecta, tmp_path / FIGURE_FILES["escape_filter"])
    assert out.exists() and out.stat().st_size > 0
    empty = fig_escape_filter(runs, ejecta.iloc[:0], tmp_path / "empty.png")  # a message, not an error
    assert empty.exists()
