"""The seeded loose packing is pinned: a bed id always means the same grains.

A bed's id is the hash of its settings (campaign/identity.py), not of its grains: the grains come from
campaign/bedgen.py's generator and the bed's seed. A change to what that generator draws (a different
number or order of random draws, a changed row rule, another float format in the data file) would give
a new workspace other grains under the ids an old one has, and pair impacts on different packings. So
version 1's first and last grains and its data file's checksum are written here as literals, recorded
once from the code; a deliberate change is a new bed.loose_packing_version, which re-keys the beds.
"""

from __future__ import annotations

import hashlib

import pytest

from campaign.bedgen import loose_packing, write_data_file
from campaign.identity import identity, point_id
from campaign.plan import make_plan
from campaign.spec import parse_sweep

SMOKE_BED = dict(seed=1971116964, count=120, mean_m=2.5e-4, std_m=2.5e-5, sigma=2.0, length_diameters=20,
                 drop_height_diameters=2.0)
"""The loose packing of sweeps/smoke.yaml's one bed (its seed is tests/campaign/test_identity.py's)."""


@pytest.fixture(scope="module")
def packing():
    return loose_packing(**SMOKE_BED)


def test_the_first_grains_are_the_recorded_ones(packing):
    assert packing.diameters_m[:4].tolist() == [0.00026270912481632445, 0.00026696062458277195,
                                                0.000260692905922561, 0.00022264114794204843]
    assert packing.x_m[:4].tolist() == [0.0010595031498411688, 0.00135904049214962, 0.0016691383782543629,
                                        0.0019251225420978757]
    assert packing.z_m[:4].tolist() == [0.000650072918017896, 0.000657623678404962, 0.0006563833829655373,
                                        0.0006516498472701383]


def test_the_last_grain_and_the_box_are_the_recorded_ones(packing):
    assert (packing.diameters_m[-1], packing.x_m[-1], packing.z_m[-1]) == (
        0.00022541295245275946, 0.0011667785362349968, 0.0025309819136442604)
    assert (packing.height_m, packing.half_width_m) == (0.0029923923400572198, 0.00030000000000000003)


def test_the_data_file_the_binary_reads_is_the_recorded_one(packing, tmp_path):
    write_data_file(tmp_path / "grains.data", packing, 2650.0)
    digest = hashlib.sha256((tmp_path / "grains.data").read_bytes()).hexdigest()
    assert digest == "a37001ec43cfa6560ebae1429c8a6db8a01ab7ad4ef3d7bd0091eff41f4171c6"


def test_only_version_1_is_drawn(packing):
    with pytest.raises(ValueError, match="loose_packing_version"):
        loose_packing(**SMOKE_BED, version=2)


def test_version_1_is_left_out_of_the_ids_and_another_version_would_re_key(sweep_dict):
    plan = make_plan(parse_sweep(sweep_dict))
    bed = plan.beds[0]
    assert bed.point["bed"]["loose_packing_version"] == 1
    assert "loose_packing_version" not in identity(bed.point)["bed"]
    other = {**bed.point, "bed": {**bed.point["bed"], "loose_packing_version": 2}}
    assert point_id(other) != bed.id


def test_preparation_drop_is_recorded_and_left_out_of_the_ids(sweep_dict):
    """bed.preparation (drop, the only one yet) keys no run: every id made before it existed stays."""
    from campaign.render import bed_context

    bed = make_plan(parse_sweep(sweep_dict)).beds[0]
    assert bed.point["bed"]["preparation"] == "drop" and bed.settings.bed.preparation == "drop"
    assert "preparation" not in identity(bed.point)["bed"]
    assert bed_context(**bed.deck_inputs())["settle"]["preparation"] == "drop"  # the bed statepoint's settle record
