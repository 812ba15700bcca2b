"""The geometric deposition (bed.preparation: deposit): grains at rest, the drop's diameters, pinned.

A deposited bed's id is the hash of its settings, as a dropped one's: its grains come from
campaign/deposit.py and the seed, so version 1's first grains and its data file's checksum are literals
here (recorded once from the code); a deliberate change is a new bed.loose_packing_version.
"""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from analysis.packing import packing_stats
from campaign.bedgen import loose_packing, write_data_file
from campaign.deposit import deposit
from campaign.identity import identity, point_id
from campaign.plan import make_plan
from campaign.spec import parse_sweep

from .test_bedgen import SMOKE_BED

SIZES = {k: v for k, v in SMOKE_BED.items() if k != "drop_height_diameters"}
"""sweeps/smoke.yaml's one bed: 120 grains on 20 <d>."""

TOUCH = 1e-9
"""Tangency tolerance, in <d>: a deposited grain touches its supports to rounding."""


@pytest.fixture(scope="module")
def smoke_bed():
    return deposit(**SIZES)


@pytest.fixture(scope="module")
def wide_bed():
    """1500 grains of the dun2022 sizes on 50 <d>: a bulk thick enough for a porosity."""
    return deposit(seed=20220052, count=1500, mean_m=2.5e-4, std_m=5e-5, sigma=2.0, length_diameters=50)


def gaps_in_d(packing, i: int, others: np.ndarray) -> np.ndarray:
    """Surface gap between grain i and each of `others` (periodic in x), in <d>."""
    length, x, z, r = packing.length_m, packing.x_m, packing.z_m, packing.diameters_m / 2
    dx = np.abs(x[others] - x[i])
    dx = np.minimum(dx, length - dx)
    return (np.hypot(dx, z[others] - z[i]) - r[others] - r[i]) / packing.diameters_m.mean()


def held(packing, i: int) -> bool:
    """Grain i on the floor, or touching two grains placed before it whose contact normals hold it up
    (the up vector within their cone): the test's own check, brute force over all earlier grains."""
    r, d_mean = packing.diameters_m / 2, packing.diameters_m.mean()
    if packing.z_m[i] - r[i] < TOUCH * d_mean:
        return True
    earlier = np.arange(i)
    touching = earlier[gaps_in_d(packing, i, earlier) < TOUCH]
    length = packing.length_m
    normals = []
    for j in touching:
        dx = (packing.x_m[i] - packing.x_m[j] + length / 2) % length - length / 2
        normals.append((dx, packing.z_m[i] - packing.z_m[j]))
    for a in range(len(normals)):
        for b in range(a + 1, len(normals)):
            m = np.array([normals[a], normals[b]]).T
            if abs(np.linalg.det(m)) > 0 and (np.linalg.solve(m, [0.0, 1.0]) > 0).all():
                return True
    return False


def test_no_two_grains_overlap(wide_bed):
    n = wide_bed.diameters_m.size
    worst = min(gaps_in_d(wide_bed, i, np.arange(i + 1, n)).min() for i in range(n - 1))
    assert worst > -1e-9


def test_every_grain_rests_on_the_floor_or_on_two_grains_below(wide_bed):
    assert all(held(wide_bed, i) for i in range(wide_bed.diameters_m.size))


def test_the_support_check_finds_a_grain_in_the_air(smoke_bed):
    lifted = type(smoke_bed)(smoke_bed.diameters_m, smoke_bed.x_m, smoke_bed.z_m.copy(), smoke_bed.length_m,
                             smoke_bed.half_width_m, smoke_bed.height_m)
    top = int(np.argmax(lifted.z_m))
    lifted.z_m[top] += 0.1 * lifted.diameters_m.mean()
    assert held(smoke_bed, top) and not held(lifted, top)


def test_the_diameters_are_the_drops_of_the_same_seed(smoke_bed, wide_bed):
    assert smoke_bed.diameters_m.tolist() == loose_packing(**SMOKE_BED).diameters_m.tolist()
    d = wide_bed.diameters_m
    assert d.min() >= 1.5e-4 and d.max() <= 3.5e-4
    # a Gaussian of sd 0.05 mm truncated at 2 sd: sd 0.88 x 0.05 mm; means within 3 standard errors
    assert abs(d.mean() - 2.5e-4) < 3 * 4.4e-5 / np.sqrt(d.size)
    assert d.std() == pytest.approx(0.88 * 5e-5, rel=0.06)


def test_the_same_seed_gives_the_same_bed_and_another_seed_another(smoke_bed):
    again = deposit(**SIZES)
    assert again.x_m.tolist() == smoke_bed.x_m.tolist() and again.z_m.tolist() == smoke_bed.z_m.tolist()
    other = deposit(**{**SIZES, "seed": SIZES["seed"] + 1})
    assert other.x_m.tolist() != smoke_bed.x_m.tolist()


def test_the_porosity_is_that_of_a_random_loose_packing_of_disks(wide_bed):
    stats = packing_stats(wide_bed.x_m, wide_bed.z_m, wide_bed.diameters_m / 2, wide_bed.length_m, 2.5e-4)
    # ballistic deposition with rolling in the plane: looser than a dropped bed (0.17), far from a lattice
    assert 0.15 < stats["porosity"] < 0.25
    assert wide_bed.height_m > (wide_bed.z_m + wide_bed.diameters_m / 2).max()


def test_the_first_grains_and_the_data_file_are_the_recorded_ones(smoke_bed, tmp_path):
    assert smoke_bed.x_m[:3].tolist() == [0.0046178153894006905, 0.004273377853744241, 0.0002468206125517147]
    assert smoke_bed.z_m[:3].tolist() == [0.00013135456240816223, 0.00013348031229138598, 0.0001303464529612805]
    write_data_file(tmp_path / "grains.data", smoke_bed, 2650.0)
    digest = hashlib.sha256((tmp_path / "grains.data").read_bytes()).hexdigest()
    assert digest == "9ec250368030cbff54d5dfac502168434b15145892fd83ddab847af0c161a78f"


def test_only_version_1_is_deposited():
    with pytest.raises(ValueError, match="loose_packing_version"):
        deposit(**SIZES, version=2)


def test_deposit_keys_new_beds_and_is_recorded(sweep_dict):
    """drop keeps every id it had; deposit is in the id of each bed and impact, and in the bed's deck."""
    from campaign.render import bed_context

    dropped = make_plan(parse_sweep(sweep_dict))
    sweep_dict["bed"]["preparation"] = "deposit"
    deposited = make_plan(parse_sweep(sweep_dict))
    bed = deposited.beds[0]
    assert identity(bed.point)["bed"]["preparation"] == "deposit"
    assert {b.id for b in deposited.beds}.isdisjoint(b.id for b in dropped.beds)
    assert {i.id for i in deposited.impacts}.isdisjoint(i.id for i in dropped.impacts)
    assert point_id({**bed.point, "bed": {**bed.point["bed"], "preparation": "drop"}}) == dropped.beds[0].id
    assert bed_context(**bed.deck_inputs())["settle"]["preparation"] == "deposit"
