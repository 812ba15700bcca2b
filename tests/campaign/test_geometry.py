"""The disks geometry: LIGGGHTS' 2D with unit-thickness masses, read back in the monolayer's axes."""

from __future__ import annotations

import copy

import pandas as pd
import pytest

from analysis.plane import box_to_plane, geometry_of, to_plane
from campaign import physics
from campaign.liquid import capillary_block
from campaign.plan import make_plan
from campaign.render import bed_context, impact_context, render
from campaign.spec import parse_sweep


def disks(sweep_dict: dict) -> dict:
    data = copy.deepcopy(sweep_dict)
    data["shortcuts"] = {"geometry": "disks"}
    data["numerics"] = {"stiffness_policy": "paper"}
    return data


def test_a_disk_weighs_rho_pi_r2_per_metre_as_liggghts_gives_it():
    # the facts file measured 1.30082e-4 kg for a 0.25 mm grain with `dimension 2`
    assert physics.grain_mass_kg(2.5e-4, 2650.0, "disks") == pytest.approx(1.30082e-4, rel=1e-5)
    assert physics.grain_mass_kg(2.5e-4, 2650.0) == pytest.approx(2.1680e-8, rel=1e-4)
    pair = physics.Pair(1.25e-4, 1.25e-4, 2650.0, "disks")
    assert pair.meff_kg == pytest.approx(1.30082e-4 / 2, rel=1e-5)


def test_disk_decks_are_2d_in_the_x_y_plane(sweep_dict):
    plan = make_plan(parse_sweep(disks(sweep_dict)))
    impact = render("impact.in.j2", impact_context(**plan.impacts[0].deck_inputs()))
    bed = render("bed.in.j2", bed_context(**plan.beds[0].deck_inputs()))
    for deck in (impact, bed):
        assert "dimension 2" in deck and "boundary p fm p" in deck and "fix twod all enforce2d" in deck
        assert "yplane 0.0" in deck and "vector 0.0 -1.0 0.0" in deck
    assert "variable top atom y+c_rad" in impact and "change_box all y final" in impact
    assert "dump.motion id radius mass x y vx vy" in impact and "omegaz" in impact


def test_the_bond_number_of_a_disk_is_its_bridge_force_over_its_weight_per_metre(sweep_dict):
    wet = next(r for r in make_plan(parse_sweep(disks(sweep_dict))).impacts if r.moisture > 0)
    block = capillary_block(wet.point)
    weight = physics.grain_mass_kg(wet.point["grains"]["diameter_mean_m"], 2650.0, "disks") * physics.G_M_S2
    assert block.bond_number == pytest.approx(block.contact_force_mean_n / weight)
    assert block.bond_number < 0.1  # the monolayer's spheres: ~79


def test_disk_frames_are_read_in_the_monolayer_axes():
    frame = pd.DataFrame({"x": [1.0], "y": [2.0], "z": [0.0], "vy": [3.0], "vz": [0.0], "omegaz": [4.0],
                          "y1": [5.0], "z1": [0.0], "fny": [6.0], "radius": [7.0]})
    mapped = to_plane(frame, "disks")
    assert mapped.z.iloc[0] == 2.0 and mapped.y.iloc[0] == 0.0 and mapped.vz.iloc[0] == 3.0
    assert mapped.omegay.iloc[0] == 4.0 and mapped.z1.iloc[0] == 5.0 and mapped.fnz.iloc[0] == 6.0
    assert mapped.radius.iloc[0] == 7.0
    assert to_plane(frame, "monolayer") is frame
    box = [[0, 1], [2, 3], [4, 5]]
    assert box_to_plane(box, "disks").tolist() == [[0, 1], [4, 5], [2, 3]]
    assert geometry_of({"point": {"shortcuts": {"geometry": "disks"}}}) == "disks"
    assert geometry_of({"point": {}}) == "monolayer"


@pytest.mark.liggghts
def test_a_wet_disk_bed_relaxed_from_the_dry_one_keeps_disk_masses(tmp_path, sweep_dict):
    """In 2D, write_data stores mass/(4/3 pi r^3) and read_data takes density x pi r^2: without the
    deck's reset every relaxed disk weighed 3/(4r) times too much (~4000x) and the wet beds never settled."""

    import numpy as np

    from analysis.dumps import read_dump

    from ..conftest import run_single_impact

    data = disks(sweep_dict)
    data["name"] = "smoke_disks_wet"
    data["impact"].update(incident_velocity_m_s=[2.0])
    data["liquid"] = {"moisture": [0.03]}
    run_dir = run_single_impact(data, tmp_path, timeout_s=900)
    atoms = read_dump(run_dir / "dump.full")[0].atoms
    expected = 2650.0 * np.pi * atoms.radius.to_numpy() ** 2  # kg per metre of thickness
    np.testing.assert_allclose(atoms["mass"].to_numpy(), expected, rtol=1e-6)
