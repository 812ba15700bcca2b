"""The base bed's cooling drag (bed.cooling_drag, templates/partials/cooling_drag.j2).

Rendering: `all` keeps the deck of every bed made before the setting existed (fix viscous on every
grain); `in_contact` masks the same force per grain with compute contact/atom. On the binary, in a
four-grain scene: a grain in flight under the in-contact drag falls at g and keeps its horizontal
speed, while two touching grains relax with the time constant m/gamma the drag claims (under `all`
the flying grain is damped too, so the test tells them apart); under `in_contact_or_rising` a grain
thrown up is damped until it stops rising, then falls at g.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from campaign.plan import make_plan
from campaign.process import run_liggghts
from campaign.render import bed_context, environment, render
from campaign.spec import parse_sweep
from campaign.sweepfile import read_sweep_file

from ..conftest import SWEEPS

RADIUS_M = 5.0e-4
DENSITY_KG_M3 = 2650.0
TAU_S = 2.0e-3
"""The drag's relaxation time for these grains (gamma = m/TAU_S), s."""
DT_S = 1.0e-6
STEPS = 2000
V0_M_S = 0.02
SKIN_M = 1.0e-4
"""The reach of 'in contact': within this gap of another grain (the deck's neighbour skin)."""
FLOOR_BAND_M = -0.005
"""The scene has no floor: the band that stands for a floor contact holds the fifth grain only."""
G_M_S2 = 9.81


def _drag_lines(kind: str, gamma_kg_s: float) -> str:
    source = ('{% from "partials/cooling_drag.j2" import cooling_drag_compute, cooling_drag_on with context %}'
              "{{ cooling_drag_compute(kind, skin) }}{{ cooling_drag_on(kind, gamma, band) }}")
    return environment().from_string(source).render(kind=kind, gamma=gamma_kg_s, band=FLOOR_BAND_M,
                                                    skin=SKIN_M, plane={"up": "z"})


def _bed_deck(**bed) -> str:
    sweep = read_sweep_file(SWEEPS / "smoke.yaml")
    sweep.setdefault("bed", {}).update(bed)
    plan = make_plan(parse_sweep(sweep))
    base = next(b for b in plan.beds if b.parent is None)
    return render("bed.in.j2", bed_context(**base.deck_inputs()))


def test_all_renders_fix_viscous_and_in_contact_the_masked_addforce():
    assert _drag_lines("all", 1.5e-6).strip() == "fix cool all viscous 1.5e-06"
    masked = _drag_lines("in_contact", 1.5e-6)
    assert "compute touching all contact/atom skin 0.0001" in masked
    assert "fix cool all addforce v_dragx v_dragy v_dragz" in masked
    assert "variable dragged atom (c_touching>0)||(z<-0.005)" in masked
    assert "variable dragz atom -1.5e-06*vz*v_dragged" in masked
    assert "viscous" not in masked
    assert "variable dragged atom (c_touching>0)||(z<-0.005)||(vz>0)" in _drag_lines("in_contact_or_rising", 1.5e-6)


def test_the_bed_deck_carries_the_drag_of_its_setting():
    default = _bed_deck()
    masked = _bed_deck(cooling_drag="in_contact")
    assert "fix cool all viscous" in default and "contact/atom" not in default
    # the compute comes before the drop's run and stays: removing it drops the contact history
    assert "contact/atom" in masked and "uncompute" not in masked
    assert masked.index("compute touching") < masked.index("run 47256" if "run 47256" in masked else "\nrun ")
    # the cooling loop's drag is the only one masked: the quiet stage has none, so one addforce
    assert masked.count("fix cool all addforce") == 1


SCENE = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.01 0.02 -0.01 0.02 -0.01 0.02 units box
create_box 1 box
neighbor 1e-4 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.9
fix m4 all property/global coefficientFriction peratomtypepair 1 0.3
fix m5 all property/global characteristicVelocity scalar 1
pair_style gran model hooke tangential history
pair_coeff * *
# two grains near (a gap of half the skin: no force), one falling, one rising,
# one in the floor band (below FLOOR_BAND_M: where a grain touching the floor would be)
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single 0.00105 0.0 0.0 units box
create_atoms 1 single 0.006 0.0 0.0 units box
create_atoms 1 single 0.012 0.0 0.0 units box
create_atoms 1 single 0.018 0.0 -0.008 units box
set group all diameter {diameter} density {density}
velocity all set 0.0 {v0} 0.0 units box
set atom 4 vz {rise}
timestep {dt}
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere
run 0
{drag}
dump d all custom {steps} dump.v id vy vz
dump_modify d sort id
run {steps}
"""
RISE_M_S = 0.02
"""The fourth grain's initial upward speed: under in_contact_or_rising it is damped until it stops
rising (after TAU_S ln(1 + RISE/(g TAU_S)) = 1.4 ms, within the run), then falls at g."""


def _final_velocities(tmp_path, kind: str) -> np.ndarray:
    mass = DENSITY_KG_M3 * 4.0 / 3.0 * math.pi * RADIUS_M**3
    deck = SCENE.format(diameter=2 * RADIUS_M, density=DENSITY_KG_M3, v0=V0_M_S, rise=RISE_M_S, dt=DT_S,
                        steps=STEPS, drag=_drag_lines(kind, mass / TAU_S))
    (tmp_path / "in.scene").write_text(deck)
    result = run_liggghts(tmp_path, "in.scene")
    assert result.returncode == 0, result.error
    lines = (tmp_path / "dump.v").read_text().splitlines()
    last = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS id vy vz"))
    return np.array([[float(v) for v in row.split()[1:]] for row in lines[last + 1:last + 6]])


def _damped(t: float, vz0: float = 0.0) -> np.ndarray:
    """(vy, vz) after t under gravity and the drag of time constant TAU_S throughout."""
    decay = math.exp(-t / TAU_S)
    return np.array([V0_M_S * decay, -G_M_S2 * TAU_S + (vz0 + G_M_S2 * TAU_S) * decay])


def _free(t: float, vz0: float = 0.0) -> np.ndarray:
    return np.array([V0_M_S, vz0 - G_M_S2 * t])


def _damped_while_rising(t: float) -> np.ndarray:
    stop = TAU_S * math.log(1.0 + RISE_M_S / (G_M_S2 * TAU_S))
    return np.array([V0_M_S * math.exp(-stop / TAU_S), -G_M_S2 * (t - stop)])


@pytest.mark.liggghts
@pytest.mark.parametrize("kind", ["in_contact", "in_contact_or_rising", "all"])
def test_a_flying_grain_falls_at_g_and_a_touching_one_relaxes_in_tau(tmp_path, kind):
    v = _final_velocities(tmp_path, kind)
    t = STEPS * DT_S
    for grain in (0, 1):  # touching: damped with time constant m/gamma = TAU_S, whatever the kind
        np.testing.assert_allclose(v[grain], _damped(t), rtol=2e-3)
    falling = _damped(t) if kind == "all" else _free(t)
    rising = {"all": _damped(t, RISE_M_S), "in_contact": _free(t, RISE_M_S),
              "in_contact_or_rising": _damped_while_rising(t)}[kind]
    np.testing.assert_allclose(v[2], falling, rtol=2e-3)
    np.testing.assert_allclose(v[3], rising, rtol=5e-3, atol=2e-5)
    np.testing.assert_allclose(v[4], _damped(t), rtol=2e-3)  # in the floor band: damped, whatever the kind
