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


def test_size_segregation_tells_larger_grains_below_from_larger_grains_on_top():
    """A square lattice whose lower rows hold larger grains, then the same lattice upside down in size;
    an unsorted one reads no slope."""
    d = 2.5e-4
    a = d * (1 - 1e-6)
    gx, gz = np.meshgrid(np.arange(60) * a, d / 2 + np.arange(40) * a)
    x, z = gx.ravel(), gz.ravel()
    grading = 1.1 - 0.2 * (z - z.min()) / np.ptp(z)  # 1.1 <d>/2 at the floor, 0.9 at the top
    coarse_below = packing_stats(x, z, d / 2 * grading, 60 * a, d)
    coarse_on_top = packing_stats(x, z, d / 2 * grading[::-1], 60 * a, d)
    unsorted = packing_stats(x, z, np.full(x.size, d / 2), 60 * a, d)
    assert coarse_below["size_depth_slope"] > 0 > coarse_on_top["size_depth_slope"]
    assert coarse_below["surface_size_ratio"] < 1 < coarse_on_top["surface_size_ratio"]
    assert unsorted["size_depth_slope"] == pytest.approx(0.0, abs=1e-9)
    assert unsorted["surface_size_ratio"] == pytest.approx(1.0)
