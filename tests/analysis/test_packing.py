"""Packing statistics of a bed on constructed lattices whose porosity and coordination are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.packing import packing_stats


def triangular(rows: int, per_row: int, d: float, squeeze: float = 1e-6):
    """Equal disks on a triangular lattice, each touching six (overlap `squeeze` of d), x periodic."""
    a = d * (1 - squeeze)
    x, z = [], []
    for j in range(rows):
        for i in range(per_row):
            x.append((i + 0.5 * (j % 2)) * a)
            z.append(d / 2 + j * a * math.sqrt(3) / 2)
    return np.array(x), np.array(z), np.full(len(x), d / 2), per_row * a


def test_triangular_lattice_has_its_known_porosity_and_six_neighbours():
    d = 2.5e-4
    x, z, r, length = triangular(40, 50, d)
    out = packing_stats(x, z, r, length, d)
    assert out["porosity"] == pytest.approx(1 - math.pi / (2 * math.sqrt(3)), abs=2e-3)
    assert out["coordination"] == pytest.approx(6.0)
    assert out["rattler_fraction"] == 0.0
    # a flat top: the surface of the last row, rough only by the lattice's own steps
    assert out["depth_diameters"] == pytest.approx((z.max() + d / 2) / d, rel=0.02)
    assert out["surface_roughness_diameters"] < 0.1


def test_square_lattice_four_neighbours_and_lost_grains_make_rattlers():
    d = 2.5e-4
    a = d * (1 - 1e-6)
    gx, gz = np.meshgrid(np.arange(60) * a, d / 2 + np.arange(40) * a)
    x, z = gx.ravel(), gz.ravel()
    r = np.full(x.size, d / 2)
    out = packing_stats(x, z, r, 60 * a, d)
    assert out["porosity"] == pytest.approx(1 - math.pi / 4, abs=2e-3)
    assert out["coordination"] == pytest.approx(4.0)
    # grains shrunk to half size in the bulk touch nobody: rattlers
    small = r.copy()
    small[(z > 15 * d) & (z < 25 * d)] = d / 4
    assert packing_stats(x, z, small, 60 * a, d)["rattler_fraction"] > 0.2
