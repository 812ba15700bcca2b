"""analysis.surface on tiny beds whose profile is known: bin layout, window edges, lookup, sparse beds."""

from __future__ import annotations

import numpy as np
import pytest

from analysis.surface import SurfaceProfile, surface_profile


def test_default_bins_are_a_quarter_window_centred():
    s = surface_profile(np.array([0.1]), np.array([0.0]), np.array([0.01]), 1.0, 0.5)
    assert s.x_m.size == 8 and s.bin_width_m == 0.125
    assert np.allclose(s.x_m, (np.arange(8) + 0.5) * 0.125)


def test_a_bed_shorter_than_a_bin_has_one_bin():
    s = surface_profile(np.array([0.01]), np.array([0.0]), np.array([0.01]), 0.02, 0.5)
    assert s.x_m.size == 1 and s.x_m[0] == pytest.approx(0.01)
    assert s.z_m[0] == pytest.approx(0.01)


def test_a_grain_exactly_on_the_window_edge_is_seen():
    """Window 0.5 (half 0.25) over bins of 0.125: bin 0 (centre 0.0625) reaches x = 0.3125 inclusive."""
    s = surface_profile(np.array([0.3125, 0.8]), np.array([1.0, 0.0]), np.zeros(2), 1.0, 0.5)
    assert s.z_m[0] == 1.0
    assert s.z_m[4] == 1.0  # centre 0.5625: its left edge is 0.3125
    assert s.z_m[5] == 0.0  # centre 0.6875 reaches down to 0.4375 only


def test_lookup_picks_the_bin_a_point_falls_in():
    z = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    s = SurfaceProfile(x_m=(np.arange(5) + 0.5) * 0.2, z_m=z, length_m=1.0, window_m=0.8)
    assert np.array_equal(s.at(np.array([0.05, 0.25, 0.45, 0.65, 0.85, 0.99])), [1, 2, 3, 4, 5, 5])
    assert s.at(1.25) == 2.0 and s.at(-0.1) == 5.0  # periodic
    assert s.mean_m == 3.0
    # just below the length of a 3-bin profile, x / bin width rounds up to 3: still the last bin
    three = SurfaceProfile(x_m=(np.arange(3) + 0.5) / 3, z_m=np.array([1.0, 2.0, 3.0]), length_m=1.0, window_m=1.0)
    assert three.at(np.nextafter(1.0, 0.0)) == 3.0


def test_empty_windows_are_filled_periodically():
    """Grains near x = 0.2 (top 1) and 0.6 (top 2) only: the empty bins near x = 1 lie between the two
    across the periodic boundary, so they are filled between 2 and 1, not held at 2."""
    s = surface_profile(np.array([0.2, 0.6]), np.array([1.0, 2.0]), np.zeros(2), 1.0, 0.25)
    last = s.z_m[-1]
    assert 1.0 < last < 2.0
    assert s.z_m[0] < last  # still falling towards the grain at 0.2 across x = 0
    assert s.z_m[0] > 1.0


def test_no_grains_is_refused():
    with pytest.raises(ValueError, match="no grains"):
        surface_profile(np.array([]), np.array([]), np.array([]), 1.0, 0.5)
