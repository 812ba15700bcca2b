"""studies/contact_pairs.py: the linear law's one spring against each touching pair's own, on a constructed bed."""

from __future__ import annotations

import json

import pytest

from studies.contact_pairs import bed_contact_error

DATA = """constructed disk bed

3 atoms
1 atom types

0.0 1.0e-2 xlo xhi
0.0 1.0e-2 ylo yhi
-5.0e-4 5.0e-4 zlo zhi

Atoms

1 1 {d1} 2650 {x1} {y} 0.0 0 0 0
2 1 {d2} 2650 {x2} {y} 0.0 0 0 0
3 1 {d3} 2650 {x3} {y} 0.0 0 0 0
"""


def write_bed(tmp_path, d3_m: float):
    """Disks 1 and 2 (0.25 mm) touch; disk 3 (d3_m) touches disk 2 and not disk 1."""
    d = 2.5e-4
    x1, x2 = 1.0e-3, 1.0e-3 + 0.99 * d
    x3 = x2 + 0.99 * (d + d3_m) / 2
    (tmp_path / "bed.data").write_text(DATA.format(d1=d, d2=d, d3=d3_m, x1=x1, x2=x2, x3=x3, y=2.0e-4))
    grains = {"density_kg_m3": 2650.0, "diameter_mean_m": d}
    (tmp_path / "statepoint.json").write_text(json.dumps({"point": {"grains": grains}}))
    return tmp_path / "bed.data"


def test_equal_touching_disks_have_the_spring_used(tmp_path):
    out = bed_contact_error(write_bed(tmp_path, 2.5e-4), 7.0e6, 0.9)
    assert out["contacts"] == 2
    assert out["kn_rel_error_max"] == pytest.approx(0.0, abs=1e-12)
    assert out["restitution_pair_min"] == pytest.approx(0.9)


def test_a_small_disk_on_a_large_one_is_stiffer_in_the_deck_than_in_the_paper(tmp_path):
    out = bed_contact_error(write_bed(tmp_path, 1.5e-4), 7.0e6, 0.9)
    assert out["contacts"] == 2
    # its own spring: E x 0.075/(0.075 + 0.125) = 0.375 E against 0.5 E used
    assert out["kn_rel_error_max"] == pytest.approx(0.5 / 0.375 - 1.0)
    assert out["kn_rel_error_median"] == pytest.approx((0.5 / 0.375 - 1.0) / 2)
    assert out["restitution_pair_max"] > 0.9  # the lighter pair is less damped
