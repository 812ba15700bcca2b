"""Buried sleepers taken out of the impact (shortcuts.bury_sleepers_diameters).

What must hold: only sleepers go, and only those far below every grain that still moves; what goes is
written first and put back by the analysis into every later full snapshot, where it stands as it would
have stood (a sleeper never moves); and the run up to the look is the run without the shortcut."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.dumps import Snapshot, read_dump
from analysis.full_frames import read_full_frames, with_buried
from analysis.logfile import run_cost
from campaign.derive import numerics_problems
from campaign.plan import make_plan
from campaign.render import impact_context, render
from campaign.spec import parse_sweep

from ..conftest import SWEEPS, run_single_impact


def _frame(step, ids, z=None):
    ids = np.asarray(ids)
    atoms = pd.DataFrame({"id": ids, "x": ids * 1.0, "z": ids * 0.1 if z is None else z})
    return Snapshot(timestep=step, box_m=np.zeros((3, 2)), atoms=atoms)


def test_each_later_frame_gets_the_grains_each_look_took_out_once():
    looks = [_frame(100, [2, 5]), _frame(200, [7])]
    frames = [_frame(50, [1, 2, 5, 7, 9]), _frame(100, [1, 2, 5, 7, 9]), _frame(150, [1, 7, 9]),
              _frame(250, [1, 9])]
    got = with_buried(frames, looks)
    assert got[0] is frames[0] and got[1] is frames[1]  # before and at the look the dump holds them itself
    assert got[2].atoms.id.tolist() == [1, 2, 5, 7, 9]
    assert got[3].atoms.id.tolist() == [1, 2, 5, 7, 9]
    assert got[3].atoms.set_index("id").loc[[2, 5, 7], "z"].tolist() == pytest.approx([0.2, 0.5, 0.7])
    assert with_buried(frames, []) is frames
    other = Snapshot(timestep=100, box_m=np.zeros((3, 2)), atoms=pd.DataFrame({"id": [2], "y": [0.0]}))
    with pytest.raises(ValueError, match="dump.buried has columns id y"):
        with_buried(frames, [other])


def _impact(sweep_dict, **shortcuts):
    data = copy.deepcopy(sweep_dict)
    data.setdefault("shortcuts", {}).update(shortcuts)
    return make_plan(parse_sweep(data)).impacts[0]


def test_the_deck_writes_then_deletes_below_the_surface_and_the_lowest_awake_grain(sweep_dict):
    run = _impact(sweep_dict, sleep_after_impact_s=0.002, sleep_again_every_s=0.002, bury_sleepers_diameters=3)
    ctx = impact_context(**run.deck_inputs())
    assert ctx["impact"]["sleep"]["bury_m"] == pytest.approx(3 * sweep_dict["grains"]["diameter_mean_m"])
    deck = render("impact.in.j2", ctx)
    looks = ctx["impact"]["sleep"]["looks"]
    assert deck.count("delete_atoms region buried") == len(looks) >= 2
    start = deck.index("variable zsurf0")
    order = ["variable zawake equal bound(awake,zmin)", "variable zbury equal", "region buried1 block INF INF",
             "dump buried all custom 1 dump.buried id type radius mass x y z vx vy vz omegay", "region buried1",
             "run 0", "undump buried", "CAMPAIGN_BURIED grains", "delete_atoms region buried1 compress no",
             "CAMPAIGN_FROZEN grains", "region buried2", "append yes", "delete_atoms region buried2"]
    positions = [deck.index(order[0], start)]
    for text in order[1:]:
        positions.append(deck.index(text, positions[-1]))
    # after the sleepers are set still, so dump.buried holds them as every later frame would
    assert deck.index("velocity asleep set 0.0 0.0 0.0") < start
    # the same columns and digits as dump.full
    full = next(line for line in deck.splitlines() if line.startswith("dump full "))
    buried = next(line for line in deck.splitlines() if line.startswith("dump buried "))
    assert full.split("dump.full")[1] == buried.split("dump.buried")[1]
    assert "shortcut: the sleepers deeper than" not in render("impact.in.j2", impact_context(
        **_impact(sweep_dict, sleep_after_impact_s=0.002).deck_inputs()))


def test_burying_needs_sleepers_and_a_depth_beyond_any_contact(sweep_dict):
    point = copy.deepcopy(_impact(sweep_dict).point)
    point["shortcuts"].update(sleep_after_impact_s=None, bury_sleepers_diameters=3)
    assert any(p.startswith("shortcuts.bury_sleepers_diameters:") for p in numerics_problems(point))
    with pytest.raises(Exception, match="bury_sleepers_diameters"):
        _impact(sweep_dict, sleep_after_impact_s=0.002, bury_sleepers_diameters=1.5)


@pytest.mark.liggghts
def test_the_binary_leaves_the_analysis_every_grain_where_the_full_run_has_it(tmp_path):
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_bury"
    sweep["grains"]["count"] = 400  # a bed deep enough to bury some grains under the splash
    sweep["impact"].update(incident_velocity_m_s=[2.0])
    sweep["liquid"] = {"moisture": [0.03]}
    sweep["output"]["full_dump_interval_s"] = 1.0e-3
    # the grains on the floor wall touch no grain, so they never fall asleep: frozen deep, as in dun2022
    sweep["shortcuts"] = {"frozen_depth_diameters": 8, "sleep_after_impact_s": 0.003, "sleep_speed_m_s": 0.02,
                          "sleep_again_every_s": 0.001}
    (tmp_path / "kept").mkdir()
    (tmp_path / "buried").mkdir()
    kept = run_single_impact(sweep, tmp_path / "kept")
    sweep["shortcuts"]["bury_sleepers_diameters"] = 2
    buried = run_single_impact(sweep, tmp_path / "buried")

    looks = read_dump(buried / "dump.buried")
    sleeper_looks = read_dump(buried / "dump.sleeperids")
    assert len(looks) == len(sleeper_looks) >= 2 and len(looks[0].atoms) > 0
    log = (buried / "log.liggghts").read_text()
    counts = [int(line.split()[2]) for line in log.splitlines() if line.startswith("CAMPAIGN_BURIED grains")]
    assert counts == [len(look.atoms) for look in looks]
    raw = read_dump(buried / "dump.full")
    frames, reference = read_full_frames(buried), read_dump(kept / "dump.full")
    assert len(raw[-1].atoms) < len(frames[-1].atoms)  # the deck did take them out
    assert [f.timestep for f in frames] == [f.timestep for f in reference]
    for mine, full in zip(frames, reference):
        assert mine.atoms.id.tolist() == full.atoms.id.tolist()
    # up to the first look both runs are one run; a buried grain then never moves, in either
    gone = pd.concat([look.atoms for look in looks]).id.to_numpy()
    last = frames[-1].atoms.set_index("id").loc[gone]
    np.testing.assert_array_equal(last[["x", "z"]].to_numpy(),
                                  reference[-1].atoms.set_index("id").loc[gone, ["x", "z"]].to_numpy())
    assert (last[["vx", "vy", "vz"]].to_numpy() == 0).all()
    # only sleepers went, each at least the depth below the surface the incident grain was aimed at
    surface_m = float(next(line for line in log.splitlines() if line.startswith("CAMPAIGN_LAUNCH")).split()[2])
    for look, ids in zip(looks, sleeper_looks):
        assert set(look.atoms.id) <= set(ids.atoms.id)
        assert (look.atoms.z < surface_m - 2 * sweep["grains"]["diameter_mean_m"]).all()
    assert run_cost(buried / "log.liggghts").particle_steps < run_cost(kept / "log.liggghts").particle_steps
