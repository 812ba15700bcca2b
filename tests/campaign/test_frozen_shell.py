"""The frozen shell (shortcuts.frozen_shell_diameters): frozen grains beyond it are deleted from the
impact. Frozen grains touch only mobile ones, so the deleted ones must be exactly those no mobile grain
can reach; the binary test counts them from the settled bed itself."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
import yaml

from analysis.datafile import read_data_file
from analysis.dumps import read_dump
from analysis.logfile import run_cost
from campaign.plan import make_plan
from campaign.render import frozen_context, impact_context, render, trim_context
from campaign.spec import parse_sweep

from ..conftest import SWEEPS, run_single_impact


def _point(sweep_dict, **shortcuts):
    data = copy.deepcopy(sweep_dict)
    data.setdefault("shortcuts", {}).update(shortcuts)
    return make_plan(parse_sweep(data)).impacts[0]


def test_no_shell_keeps_every_frozen_grain(sweep_dict):
    run = _point(sweep_dict, frozen_depth_diameters=3, frozen_distance_diameters=4)
    assert trim_context(run.point, 0.0, 1.0) is None
    assert "delete_atoms" not in render("impact.in.j2", impact_context(**run.deck_inputs()))


def test_shell_depth_and_stretch_are_the_frozen_ones_plus_the_shell(sweep_dict):
    run = _point(sweep_dict, frozen_depth_diameters=3, frozen_distance_diameters=4, frozen_shell_diameters=2)
    d = run.point["grains"]["diameter_mean_m"]
    trim = frozen_context(run.point, 10 * d, 20 * d)["trim"]
    assert trim["deep_m"] == pytest.approx(5 * d) and trim["shell_m"] == pytest.approx(2 * d)
    assert trim["kept_x_m"] == [[pytest.approx(4 * d), pytest.approx(16 * d)]]
    # near the periodic edge the kept stretch wraps like the mobile one
    wrapped = frozen_context(run.point, 1 * d, 20 * d)["trim"]["kept_x_m"]
    assert wrapped == [[0.0, pytest.approx(7 * d)], [pytest.approx(15 * d), pytest.approx(20 * d)]]
    # a kept stretch covering the bed trims only by depth; no depth either: nothing to trim
    assert frozen_context(run.point, 1 * d, 12 * d)["trim"]["kept_x_m"] == []
    only_far = _point(sweep_dict, frozen_distance_diameters=4, frozen_shell_diameters=2)
    assert frozen_context(only_far.point, 1 * d, 12 * d)["trim"] is None
    assert frozen_context(only_far.point, 1 * d, 40 * d)["trim"]["deep_m"] is None


def test_deck_deletes_after_freezing_and_counts_what_it_kept(sweep_dict):
    run = _point(sweep_dict, frozen_depth_diameters=3, frozen_distance_diameters=4, frozen_shell_diameters=2)
    deck = render("impact.in.j2", impact_context(**run.deck_inputs()))
    order = ["group frozen union deep far", "neigh_modify exclude group frozen frozen",
             "group trimfar subtract all keptx surface", "group trimmed union trimdeep trimfar",
             "delete_atoms group trimmed compress no", "CAMPAIGN_TRIMMED bed_grains_kept",
             "CAMPAIGN_FROZEN grains", "create_atoms 1 single"]
    positions = [deck.index(text) for text in order]
    assert positions == sorted(positions)
    disks = _point(sweep_dict, geometry="disks", frozen_depth_diameters=3, frozen_distance_diameters=4,
                   frozen_shell_diameters=2)
    disk_deck = render("impact.in.j2", impact_context(**disks.deck_inputs()))
    assert "region trimdeep block INF INF INF ${ztrim} INF INF" in disk_deck
    assert "region surface block INF INF ${zshell} INF INF INF" in disk_deck


def test_run_cost_reads_the_kept_grains(tmp_path):
    log = tmp_path / "log.liggghts"
    log.write_text("CAMPAIGN_TRIMMED bed_grains_kept 61\nCAMPAIGN_FROZEN grains 40\n"
                   "Loop time of 1.0 on 1 procs for 100 steps with 62 atoms, finish time x\n")
    cost = run_cost(log)
    assert cost.bed_grains_kept == 61 and cost.integrated_particle_steps == 100 * 22
    log.write_text("Loop time of 1.0 on 1 procs for 100 steps with 62 atoms, finish time x\n")
    assert run_cost(log).bed_grains_kept is None


@pytest.mark.liggghts
def test_the_binary_deletes_exactly_the_unreachable_frozen_grains(tmp_path):
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_shell"
    sweep["impact"].update(incident_velocity_m_s=[2.0])
    sweep["liquid"] = {"moisture": [0]}
    depth, distance, shell = 2.0, 4.0, 1.0
    sweep["shortcuts"] = {"frozen_depth_diameters": depth, "frozen_distance_diameters": distance,
                          "frozen_shell_diameters": shell}
    run_dir = run_single_impact(sweep, tmp_path)
    sp = json.loads((run_dir / "statepoint.json").read_text())
    assert sp["shortcuts"]["frozen_shell_diameters"] == shell
    d, length, target = (sp["point"]["grains"]["diameter_mean_m"], sp["derived"]["bed_length_m"],
                         sp["derived"]["target_x_m"])
    bed = read_data_file(run_dir / "bed.data")
    x, z = bed.atoms.x.to_numpy(), bed.atoms.z.to_numpy()
    top = z.max()
    gap = np.abs((x - target + length / 2) % length - length / 2)  # periodic distance to the impact point
    kept = (z >= top - (depth + shell) * d) & ((gap <= (distance + shell) * d) | (z >= top - shell * d))
    assert 0 < kept.sum() < len(z)  # the scene does delete some grains, and keeps some
    assert run_cost(run_dir / "log.liggghts").bed_grains_kept == int(kept.sum())
    frames = read_dump(run_dir / "dump.full")
    first, last = frames[0].atoms.set_index("id"), frames[-1].atoms.set_index("id")
    assert set(first.index) == set(bed.atoms.id[kept]) | {sp["incident"]["id"]}
    mobile = (z >= top - depth * d) & (gap <= distance * d)
    frozen_ids = bed.atoms.id[kept & ~mobile]
    np.testing.assert_array_equal(first.loc[frozen_ids, ["x", "z"]].to_numpy(), last.loc[frozen_ids, ["x", "z"]].to_numpy())
    assert json.loads((run_dir / "splash.json").read_text())["e_r"] >= 0
