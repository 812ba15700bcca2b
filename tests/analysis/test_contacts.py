"""analysis.contacts on hand-made contact lists: projections in 3D, which force columns are read, the
edges of compression/tension and of the crater window (cases the mutation run found unchecked)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
import pytest

from analysis.contacts import contact_frame, network_stats, tension_chains

# grain 2 at P2, grain 1 at P2 + (3, 4, 12) * 1e-4 m (distance 13e-4 m): every component differs, none is 2
P2 = (1.0e-3, 1.5e-3, 0.5e-3)
SEP = np.array([3.0, 4.0, 12.0]) * 1e-4
NORMAL = SEP / np.linalg.norm(SEP)


def _pair(force_on_1, prefix="f", **more) -> pd.DataFrame:
    row = {"x1": P2[0] + SEP[0], "y1": P2[1] + SEP[1], "z1": P2[2] + SEP[2], "x2": P2[0], "y2": P2[1], "z2": P2[2]}
    row.update({f"{prefix}{axis}": v for axis, v in zip("xyz", force_on_1)})
    row.update(more)
    return pd.DataFrame([row])


def test_missing_centres_are_named():
    entries = _pair((1.0, 1.0, 1.0)).drop(columns=["z2"])
    with pytest.raises(KeyError, match=r"lack columns \['z2'\].*have \['x1'"):
        contact_frame(entries)


def test_no_force_columns_is_a_clear_error():
    entries = _pair((1.0, 1.0, 1.0)).drop(columns=["fx", "fy", "fz"])
    with pytest.raises(KeyError, match="neither fn nor fnx/fnz nor fx/fz"):
        contact_frame(entries)


def test_total_force_projected_on_the_3d_line_of_centres():
    out = contact_frame(_pair(26.0 * NORMAL))  # pushes grain 1 away from grain 2: compression
    assert out.fn.iloc[0] == pytest.approx(26.0, rel=1e-12)
    assert out.f_abs.iloc[0] == pytest.approx(26.0, rel=1e-12)
    pulled = contact_frame(_pair(-5.0 * NORMAL))
    assert pulled.fn.iloc[0] == pytest.approx(-5.0, rel=1e-12)


def test_a_force_across_the_line_of_centres_has_no_normal_part():
    across = np.cross(NORMAL, [0.0, 1.0, 0.0])
    out = contact_frame(_pair(7.0 * across / np.linalg.norm(across)))
    assert out.fn.iloc[0] == pytest.approx(0.0, abs=1e-12)
    assert out.f_abs.iloc[0] == pytest.approx(7.0, rel=1e-12)


def test_normal_force_columns_are_preferred_to_the_total_force():
    tangential = np.cross(NORMAL, [1.0, 0.0, 0.0])
    total = 9.0 * NORMAL + 4.0 * tangential / np.linalg.norm(tangential)
    entries = _pair(total)
    for axis, v in zip("xyz", 9.0 * NORMAL):
        entries[f"fn{axis}"] = v
    out = contact_frame(entries)
    assert out.fn.iloc[0] == pytest.approx(9.0, rel=1e-12)
    assert out.f_abs.iloc[0] == pytest.approx(math.hypot(9.0, 4.0), rel=1e-12)
    # the normal force alone (no fx/fz): |F| is |fn|
    only_normal = entries.drop(columns=["fx", "fy", "fz"])
    out = contact_frame(only_normal)
    assert out.fn.iloc[0] == pytest.approx(9.0, rel=1e-12)
    assert out.f_abs.iloc[0] == pytest.approx(9.0, rel=1e-12)


def test_a_signed_fn_column_is_taken_as_it_is():
    out = contact_frame(_pair(26.0 * NORMAL, fn=-3.0).drop(columns=["fx", "fy", "fz"]))
    assert out.fn.iloc[0] == -3.0
    assert out.f_abs.iloc[0] == 3.0


def test_missing_y_force_counts_as_none():
    """y centres but no fy (or fny): the y component of the force is zero, not one."""
    f = 1e-6 * NORMAL
    out = contact_frame(_pair(f).drop(columns=["fy"]))
    assert out.fn.iloc[0] == pytest.approx(1e-6 * (NORMAL[0] ** 2 + NORMAL[2] ** 2), rel=1e-9)
    assert out.f_abs.iloc[0] == pytest.approx(1e-6 * math.hypot(NORMAL[0], NORMAL[2]), rel=1e-9)
    normal = _pair(f, prefix="fn").drop(columns=["fny"])
    assert contact_frame(normal).fn.iloc[0] == pytest.approx(1e-6 * (NORMAL[0] ** 2 + NORMAL[2] ** 2), rel=1e-9)


def test_planar_rows_use_x_and_z_only():
    entries = pd.DataFrame({"x1": [0.3], "z1": [0.4], "x2": [0.0], "z2": [0.0], "fx": [3e-6], "fz": [4e-6]})
    out = contact_frame(entries)
    assert out.fn.iloc[0] == pytest.approx(5e-6, rel=1e-12)
    assert out.f_abs.iloc[0] == pytest.approx(5e-6, rel=1e-12)


def test_object_columns_are_read_as_numbers():
    """Columns of object dtype (pandas makes them of mixed or concatenated frames) give float results."""
    entries = _pair(26.0 * NORMAL, delta=-1e-6, id1=1, id2=2).astype(object)
    out = contact_frame(entries)
    assert out.fn.iloc[0] == pytest.approx(26.0, rel=1e-12)
    assert out.f_abs.iloc[0] == pytest.approx(26.0, rel=1e-12)
    normal = _pair(26.0 * NORMAL, prefix="fn").astype(object)
    assert contact_frame(normal).fn.iloc[0] == pytest.approx(26.0, rel=1e-12)
    signed = _pair(26.0 * NORMAL, fn=-2.5).astype(object)
    assert contact_frame(signed).fn.to_numpy(float)[0] == -2.5


def test_coincident_centres_give_zero_normal_force_quietly():
    entries = pd.DataFrame({"x1": [0.1], "z1": [0.2], "x2": [0.1], "z2": [0.2], "fx": [1.0], "fz": [1.0]})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = contact_frame(entries)
    assert out.fn.iloc[0] == 0.0


def test_periodic_image_across_the_boundary():
    entries = pd.DataFrame({"x1": [0.01], "z1": [0.0], "x2": [0.99], "z2": [0.0], "fx": [2.0], "fz": [0.0]})
    out = contact_frame(entries, box_length_m=1.0)
    assert out.x2.iloc[0] == pytest.approx(-0.01)
    assert out.fn.iloc[0] == pytest.approx(2.0)  # pushes grain 1 away from the image at -0.01


def _contacts(rows):
    return pd.DataFrame(rows, columns=["x1", "z1", "x2", "z2", "id1", "id2", "fn", "delta"])


def test_zero_force_contacts_are_neither_compression_nor_tension():
    c = _contacts([[0.50, 0, 0.50, 0, 1, 2, 0.0, 0.0],
                   [0.50, 0, 0.50, 0, 2, 3, 2.0, 1e-6],
                   [0.50, 0, 0.50, 0, 3, 4, -1.0, -1e-6],
                   [0.50, 0, 0.50, 0, 4, 5, -3.0, 1e-6]])
    out = network_stats(c, 1.0, 0.5, 0.2)
    assert (out["n_compression"], out["n_tension"]) == (1, 2)
    assert out["compression_total_n"] == 2.0 and out["compression_mean_n"] == 2.0
    assert out["tension_total_n"] == 4.0 and out["tension_mean_n"] == 2.0
    assert out["n_bridges_apart"] == 1  # touching (delta 0) is not apart
    assert [sorted(ch) for ch in tension_chains(c)] == [[3, 4, 5]]
    assert out["n_tension_chains_near_crater"] == 1
    assert out["tension_chain_mean_grains"] == 3.0 and out["tension_chain_max_grains"] == 3


def test_no_compression_no_tension_no_delta():
    c = _contacts([[0.5, 0, 0.5, 0, 1, 2, 0.0, 0.0]]).drop(columns=["delta"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = network_stats(c, 1.0, 0.5, 0.2)
    assert out["n_bridges_apart"] == 0
    assert math.isnan(out["compression_mean_n"]) and math.isnan(out["tension_mean_n"])
    assert out["n_tension_chains_near_crater"] == 0
    assert math.isnan(out["tension_chain_mean_grains"]) and out["tension_chain_max_grains"] == 0


def test_tension_without_ids_makes_no_chains():
    c = _contacts([[0.5, 0, 0.5, 0, 1, 2, -1.0, 0.0]]).drop(columns=["id1", "id2"])
    assert tension_chains(c) == []


def test_crater_window_edges():
    """Chains count only within window/2 of the target (an edge exactly on it counts), periodically."""
    rows = [[0.75, 0, 0.75, 0, 1, 2, -1.0, 0.0],    # midpoint 0.25 from the target: on the edge
            [0.80, 0, 0.80, 0, 3, 4, -1.0, 0.0],    # 0.30 away: outside a 0.5 window
            [0.30, 0, 0.30, 0, 5, 6, -1.0, 0.0],    # 0.20 away (other side)
            [0.05, 0, 0.05, 0, 7, 8, -1.0, 0.0]]    # 0.45 away, or 0.55 across the boundary: outside
    out = network_stats(_contacts(rows), 1.0, 0.5, 0.5)
    assert out["n_tension_chains_near_crater"] == 2
    narrow = network_stats(_contacts(rows), 1.0, 0.5, 0.45)
    assert narrow["n_tension_chains_near_crater"] == 1
    across = network_stats(_contacts(rows), 1.0, 0.95, 0.25)  # 0.05 is 0.10 from 0.95 across x = 1
    assert across["n_tension_chains_near_crater"] == 1


def test_the_network_under_the_crater_is_the_window_along_the_bed_and_half_of_it_below_the_top():
    # window 0.2 m on a bed 1 m long, impact at x = 0.1; the highest contact is at z = 1.0
    c = _contacts([[0.10, 1.00, 0.12, 1.00, 1, 2, 2.0, 1e-6],     # under the crater: counted
                   [0.19, 0.91, 0.19, 0.91, 2, 3, 3.0, 1e-6],     # at both edges (|dx| 0.09, 0.09 deep): counted
                   [0.10, 0.95, 0.10, 0.95, 3, 4, -0.5, -1e-6],   # a bridge under the crater: counted
                   [0.10, 0.85, 0.10, 0.85, 4, 5, 7.0, 1e-6],     # too deep (0.15 > 0.1)
                   [0.10, 0.90, 0.10, 0.86, 5, 6, 11.0, 1e-6],    # its midpoint too deep (0.12)
                   [0.35, 1.00, 0.35, 1.00, 6, 7, 13.0, 1e-6],    # too far along the bed
                   [0.95, 0.99, 0.95, 0.99, 7, 8, -17.0, -1e-6],  # across the periodic boundary (dx -0.15): too far
                   [0.02, 0.99, 0.02, 0.99, 8, 9, -0.25, -1e-6]])  # 0.08 before the impact point: counted
    out = network_stats(c, 1.0, 0.1, 0.2)
    assert out["compression_near_crater_n"] == pytest.approx(5.0)
    assert out["tension_near_crater_n"] == pytest.approx(0.75)
    assert out["compression_total_n"] == pytest.approx(36.0)  # the whole bed's totals keep every contact
    empty = network_stats(_contacts([]), 1.0, 0.1, 0.2)
    assert empty["compression_near_crater_n"] == 0.0 and empty["tension_near_crater_n"] == 0.0
