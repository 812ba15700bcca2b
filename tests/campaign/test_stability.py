"""Numerical stability on hard cases, on the real binary with small scenes.

The hardest settings the schema allows must run and stay physical (no lost grain, nothing leaves the
plane, no energy from nowhere); a conservative contact (e = 1, no friction) must conserve energy; a
settled bed left alone must stay at rest; a setting that cannot be stable is refused before anything
runs; and a run that blows up anyway is failed with its reason and left out of the tables.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.dumps import read_dump, read_local_dump
from campaign import physics
from campaign.bedgen import loose_packing, write_data_file
from campaign.cli import main
from campaign.derive import derive_numerics, diameter_range_m
from campaign.plan import make_plan
from campaign.process import run_liggghts
from campaign.render import base_context, environment, render
from campaign.spec import parse_sweep, read_yaml

from ..conftest import SWEEPS, statuses


def smoke(**changes) -> dict:
    """The smoke sweep with dotted settings changed."""
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    for key, value in changes.items():
        section, _, field = key.partition(".")
        data.setdefault(section, {})[field] = value
    return data


def run_sweep(tmp_path: Path, data: dict, *extra: str) -> tuple[int, Path]:
    import yaml

    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    ws = tmp_path / "ws"
    return main(["run", str(path), "--workspace", str(ws), "-j", "2", *extra]), ws


def assert_physical(ws: Path) -> pd.DataFrame:
    """Every impact done and healthy by the tool's own checks, and physically sane."""
    states = statuses(ws, "impacts")
    assert states and all(s["state"] == "done" for s in states.values()), states
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert len(runs) == len(states)
    assert (runs.energy_ratio > 1).all()  # the grains end with less kinetic energy than the launch gave
    assert runs.e_r.dropna().between(0, 1).all()
    for run_dir in (ws / "impacts").iterdir():
        last = read_dump(run_dir / "dump.full")[-1].atoms
        assert np.abs(last.y).max() == 0.0 and np.isfinite(last[["x", "z", "vx", "vz"]].to_numpy()).all()
    return runs


@pytest.mark.liggghts
def test_seven_m_s_at_the_stiffest_material_the_schema_allows(tmp_path):
    data = smoke(**{"material.youngs_modulus_pa": 1.0e12, "numerics.stiffness_policy": "paper",
                    "impact.incident_velocity_m_s": 7.0, "impact.t_end_s": 0.005, "liquid.moisture": 0,
                    "bed.settle_youngs_modulus_pa": 5.0e6})
    code, ws = run_sweep(tmp_path, data)
    assert code == 0
    runs = assert_physical(ws)
    assert runs["derived.youngs_modulus_pa"].iloc[0] == 1.0e12
    # the bed was relaxed in x10 stages from the soft settle, never switched at once
    relaxed = [b for b in (ws / "beds").iterdir() if (b / "parent.data").exists()]
    assert relaxed and "stiffness stage" in (relaxed[0] / "in.bed").read_text()


@pytest.mark.liggghts
def test_the_wettest_bed_the_schema_allows(tmp_path):
    data = smoke(**{"liquid.moisture": 0.3, "impact.incident_velocity_m_s": 4.0})
    code, ws = run_sweep(tmp_path, data)
    assert code == 0
    runs = assert_physical(ws)
    # the bridges of w = 0.3: each grain's liquid 0.3 x 2.65 of its volume, shared by 4 bridges
    v_grain = math.pi / 6 * 2.5e-4**3
    assert runs["capillary.bridge_volume_mean_m3"].iloc[0] == pytest.approx(0.3 * 2.65 * 2 * v_grain / 4)
    assert runs.bond_number.iloc[0] > 10


def _collision(tmp_path: Path, point: dict, d_a: float, d_b: float, speed: float, steps: int,
               length_m: float | None = None) -> str:
    num = derive_numerics(point)
    ctx = base_context(point, num, "stability")
    ctx["capillary"] = None
    gap = 0.2 * (d_a + d_b) / 2
    length = length_m or 20 * d_b
    ctx.update({"box": {"length_m": length, "half_width_m": d_b, "height_m": 10 * d_b, "z_m": 5 * d_b},
                "grain_a": {"x_m": length / 2 - (d_a + d_b) / 4 - gap / 2, "diameter_m": d_a},
                "grain_b": {"x_m": length / 2 + (d_a + d_b) / 4 + gap / 2, "diameter_m": d_b},
                "density_kg_m3": point["grains"]["density_kg_m3"], "speed_m_s": speed, "steps": steps})
    tmp_path.mkdir(parents=True, exist_ok=True)
    (tmp_path / "in.collision").write_text(render("collision.in.j2", ctx))
    result = run_liggghts(tmp_path, "in.collision")
    assert result.error is None, result.error
    return (tmp_path / "stdout.txt").read_text()


@pytest.mark.liggghts
def test_smallest_grain_hits_largest_at_7_m_s_at_the_stiffest_setting(tmp_path):
    point = make_plan(parse_sweep(smoke(**{"material.youngs_modulus_pa": 1.0e12,
                                           "numerics.stiffness_policy": "paper"}))).impacts[0].point
    dmin, dmax = diameter_range_m(point["grains"])
    num = derive_numerics(point)
    out = _collision(tmp_path, point, dmin, dmax, 3.5, 4000)
    va, vb = map(float, re.search(r"CAMPAIGN_COLLISION va (\S+) vb (\S+)", out).groups())
    ma, mb = (physics.sphere_mass_kg(d, 2650.0) for d in (dmin, dmax))
    # momentum is kept exactly; the restitution is the set one within what dt = t_c/10 promises
    # whatever the phase of the contact onset within a step (make bench: 0.882-0.918 for e = 0.9)
    assert ma * va + mb * vb == pytest.approx(ma * 3.5 - mb * 3.5, abs=1e-6 * ma * 3.5)
    e = (vb - va) / 7.0
    assert e == pytest.approx(point["material"]["restitution_coefficient"], rel=physics.RESTITUTION_TOLERANCE_AT_TENTH)
    assert num.timestep_fraction * 10 == pytest.approx(1.0)


CONSERVATIVE = {"material.restitution_coefficient": 1.0, "material.friction_coefficient": 0.0,
                "numerics.timestep_fraction": 0.05}
"""e = 1, no friction, at dt = t_c/20. At the default t_c/10 one collision changes the pair's energy by
up to +-1.3% depending on where in a step the contact starts (random sign, mean 0), so energy is
conserved to 0.1% over 1e5 steps only from t_c/20 on (measured: pair 0.02%, bed 0.04%; at t_c/10
the 60-grain bed wandered 0.3% and the pair, after ~300 collisions, 14%)."""


@pytest.mark.liggghts
def test_elastic_frictionless_pair_keeps_its_energy_over_1e5_steps(tmp_path):
    point = make_plan(parse_sweep(smoke(**CONSERVATIVE))).impacts[0].point
    d = point["grains"]["diameter_mean_m"]
    # a short periodic box: the two grains meet again and again, through the boundary too
    out = _collision(tmp_path, point, d, d, 0.5, 100_000, length_m=4 * d)
    va, vb = map(float, re.search(r"CAMPAIGN_COLLISION va (\S+) vb (\S+)", out).groups())
    collisions = 100_000 * derive_numerics(point).timestep_s * 1.0 / (2 * d)
    assert collisions > 20
    assert (va**2 + vb**2) / (2 * 0.5**2) == pytest.approx(1.0, abs=1e-3)


BED_DECK = """{% include "partials/header.j2" %}
read_data grains.data
{% include "partials/contact.j2" %}
fix integr all nve/sphere
compute ke all ke
thermo_style custom step atoms c_ke
thermo {{ every }}
thermo_modify lost error norm no
dump full all custom {{ every }} dump.full id radius mass x y z vx vy vz omegax omegay omegaz
compute pgl all pair/gran/local id delta
dump pairs all local {{ every }} dump.pairs c_pgl[1] c_pgl[2] c_pgl[3] c_pgl[4]
run {{ steps }}
"""


def _bed_energy(point: dict, atoms: pd.DataFrame, pairs: pd.DataFrame) -> float:
    """Kinetic (translation and rotation), gravitational and elastic (pair and floor) energy, J."""
    m = point["material"]
    num = derive_numerics(point)
    radius = atoms.set_index("id").radius
    ke = 0.5 * np.sum(atoms["mass"] * (atoms.vx**2 + atoms.vy**2 + atoms.vz**2))
    inertia = 0.4 * atoms["mass"] * atoms.radius**2
    ke += 0.5 * np.sum(inertia * (atoms.omegax**2 + atoms.omegay**2 + atoms.omegaz**2))
    pe = np.sum(atoms["mass"] * physics.G_M_S2 * atoms.z)

    def spring(ra: float, rb: float) -> float:
        pair = physics.Pair(ra, rb, point["grains"]["density_kg_m3"])
        return physics.hooke_kn_n_m(pair, num.youngs_modulus_pa, m["poissons_ratio"],
                                    num.characteristic_velocity_m_s)

    elastic = sum(0.5 * spring(radius[int(a)], radius[int(b)]) * delta**2
                  for a, b, delta in zip(pairs.id1, pairs.id2, pairs.delta) if delta > 0)
    floor = atoms[atoms.z < atoms.radius]
    elastic += sum(0.5 * spring(r, math.inf) * (r - z) ** 2 for r, z in zip(floor.radius, floor.z))
    return float(ke + pe + elastic)


@pytest.mark.liggghts
def test_elastic_frictionless_bed_keeps_its_energy_over_1e5_steps(tmp_path):
    point = make_plan(parse_sweep(smoke(**CONSERVATIVE))).impacts[0].point
    g, b = point["grains"], point["bed"]
    packing = loose_packing(7919, 60, g["diameter_mean_m"], g["diameter_std_m"], g["truncation_sigma"],
                            b["length_diameters"], 0.2)
    write_data_file(tmp_path / "grains.data", packing, g["density_kg_m3"])
    num = derive_numerics(point)
    ctx = base_context(point, num, "energy")
    ctx.update(every=100_000, steps=100_000)
    (tmp_path / "in.energy").write_text(environment().from_string(BED_DECK).render(**ctx))
    result = run_liggghts(tmp_path, "in.energy")
    assert result.error is None, result.error
    snaps = read_dump(tmp_path / "dump.full")
    pair_snaps = read_local_dump(tmp_path / "dump.pairs", columns=["id1", "id2", "periodic", "delta"])
    assert [s.timestep for s in snaps] == [0, 100_000]
    energies = [_bed_energy(point, s.atoms, p.entries) for s, p in zip(snaps, pair_snaps)]
    # the grains fell and collide with the floor and each other the whole time, without losing energy
    assert np.abs(snaps[-1].atoms.vz).max() > 0.01
    assert energies[1] / energies[0] == pytest.approx(1.0, abs=1e-3)


REST_DECK = """{% include "partials/header.j2" %}
read_restart bed.restart
newton off
communicate single vel yes
{% include "partials/contact.j2" %}
{% include "partials/liquid_state.j2" %}
fix integr all nve/sphere
thermo_style custom step atoms c_vmaxc
thermo {{ every }}
thermo_modify lost error norm no
run {{ steps }}
"""


@pytest.mark.liggghts
@pytest.mark.parametrize("moisture", [0.0, 0.03])
def test_settled_bed_left_alone_stays_at_rest(tmp_path, moisture):
    data = smoke(**{"liquid.moisture": moisture, "impact.incident_velocity_m_s": 2.0})
    code, ws = run_sweep(tmp_path, data)
    assert code == 0
    run = next(r for r in make_plan(parse_sweep(data)).impacts)
    threshold = run.point["bed"]["settle_velocity_m_s"]
    num = derive_numerics(run.point)
    ctx = base_context(run.point, num, "rest")
    steps = math.ceil(run.point["impact"]["t_end_s"] / num.timestep_s)
    ctx.update(every=max(1, steps // 50), steps=steps)
    rest = tmp_path / "rest"
    rest.mkdir()
    (rest / "bed.restart").symlink_to(ws / "beds" / run.bed.id / "bed.restart")
    (rest / "in.rest").write_text(environment().from_string(REST_DECK).render(**ctx))
    result = run_liggghts(rest, "in.rest")
    assert result.error is None, result.error
    log = (rest / "log.liggghts").read_text()
    vmax = [float(m.group(2)) for m in re.finditer(r"^\s+(\d+)\s+\d+\s+(\S+)\s*$", log, re.M)]
    assert len(vmax) > 40
    assert max(vmax) < threshold


@pytest.mark.liggghts
def test_a_setting_that_cannot_be_stable_is_refused_before_anything_runs(tmp_path, capsys):
    code, ws = run_sweep(tmp_path, smoke(**{"numerics.timestep_fraction": 0.4}))
    assert code == 2 and not ws.exists()
    assert "numerics.timestep_fraction" in capsys.readouterr().err


@pytest.mark.liggghts
def test_a_run_that_blows_up_is_failed_with_its_reason_and_left_out(tmp_path, monkeypatch):
    # lift the pre-flight limit to show what the post-run checks catch: dt = 2.5 t_c explodes
    monkeypatch.setattr(physics, "MAX_STABLE_TIMESTEP_FRACTION", 10.0)
    data = smoke(**{"numerics.timestep_fraction": [0.1, 2.5], "liquid.moisture": 0,
                    "impact.incident_velocity_m_s": 4.0, "output.motion_dump_interval_s": 1e-3})
    data["extra_cases"] = []
    code, ws = run_sweep(tmp_path, data)
    assert code == 1
    states = statuses(ws, "impacts")
    failed = [s for s in states.values() if s["state"] == "failed"]
    assert len(failed) == 1
    assert failed[0]["reason"] in {"energy_growth", "lost_atoms", "not_finite", "left_plane", "liggghts_error"}
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert len(runs) == 1 and (runs["numerics.timestep_fraction"] == 0.1).all()
