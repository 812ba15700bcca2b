"""studies/e_end_parts.py on a constructed flight: energies by hand, pairs by pair_key."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis.constants import G_M_S2
from studies.e_end_parts import flight_energies, pair_ratios

M = 2.0e-8


def ballistic(vx: float, vz: float, z0: float, steps: int = 500, dt: float = 1e-4) -> pd.DataFrame:
    """An exact free flight from z0 (m) at (vx, vz) m/s, sampled every 10 steps of dt."""
    k = np.arange(0, steps, 10)
    t = k * dt
    return pd.DataFrame({"timestep": k, "mass": M, "x": vx * t, "z": z0 + vz * t - 0.5 * G_M_S2 * t * t,
                         "vx": vx, "vz": vz - G_M_S2 * t})


def test_a_free_flight_keeps_its_mechanical_energy_and_trades_kinetic_for_height():
    track = ballistic(2.0, 1.5, 0.01)
    out = flight_energies(track, 1e-4, rebound_time_s=0.0)
    assert out["ke_rebound_j"] == pytest.approx(0.5 * M * (2.0**2 + 1.5**2))
    t_end = 490e-4
    assert out["ke_t_end_j"] == pytest.approx(0.5 * M * (2.0**2 + (1.5 - G_M_S2 * t_end) ** 2))
    assert out["mech_end_j"] == pytest.approx(out["mech_rebound_j"], rel=1e-12)
    assert out["mech_rebound_j"] == pytest.approx(out["ke_rebound_j"] + M * G_M_S2 * 0.01)
    late = flight_energies(track, 1e-4, rebound_time_s=0.0101)  # the sample nearest, at 0.0100 s
    assert late["ke_rebound_j"] == pytest.approx(0.5 * M * (2.0**2 + (1.5 - G_M_S2 * 0.01) ** 2))


def test_pairs_are_matched_by_pair_key_and_unpaired_runs_are_left_out():
    base = {"moisture": 0.0, "incident_velocity": 5.0, "repeat": 0, "mech_rebound_j": 1.0}
    rows = pd.DataFrame([
        {**base, "rung": "fast", "pair_key": "a", "e_r": 0.55, "ke_rebound_j": 2.2, "ke_t_end_j": 1.5, "mech_end_j": 1.0},
        {**base, "rung": "ref", "pair_key": "a", "e_r": 0.50, "ke_rebound_j": 2.0, "ke_t_end_j": 1.0, "mech_end_j": 0.5},
        {**base, "rung": "fast", "pair_key": "b", "e_r": 0.9, "ke_rebound_j": 9.0, "ke_t_end_j": 9.0, "mech_end_j": 1.0},
    ])
    out = pair_ratios(rows, "fast", "ref")
    assert len(out) == 1
    row = out.iloc[0]
    assert row["e_r ratio"] == pytest.approx(1.1) and row["ke_t_end_j ratio"] == pytest.approx(1.5)
    assert row["mech drift fast"] == pytest.approx(0.0) and row["mech drift ref"] == pytest.approx(-0.5)
