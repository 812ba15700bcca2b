"""Speeds and kinetic energy of the grains in one snapshot, on numpy arrays.

Shared by the blow-up checks (analysis/health.py: energy growth, every snapshot) and the splash analysis
(the energy ratio and the kinetic-energy history, every snapshot): done with pandas Series arithmetic it
was a tenth of the campaign's own work per impact.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def _velocity_squared(frame: pd.DataFrame) -> np.ndarray:
    """|v|^2 of each grain, m2/s2."""
    vx, vy, vz = (frame[c].to_numpy(np.float64) for c in ("vx", "vy", "vz"))
    return vx**2 + vy**2 + vz**2


def grain_speeds_m_s(frame: pd.DataFrame) -> np.ndarray:
    """Each grain's speed |v| in a snapshot, m/s."""
    return np.sqrt(_velocity_squared(frame))


def grain_kinetic_energies_j(frame: pd.DataFrame) -> np.ndarray:
    """Each grain's translational kinetic energy m_i |v_i|^2 / 2 in a snapshot, J."""
    return 0.5 * frame["mass"].to_numpy(np.float64) * _velocity_squared(frame)


def kinetic_energy_j(frame: pd.DataFrame) -> float:
    """Translational kinetic energy sum_i m_i |v_i|^2 / 2 of the grains in a snapshot, J."""
    return float(np.sum(grain_kinetic_energies_j(frame)))
