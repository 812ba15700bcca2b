"""Sleeping grains (shortcuts.sleep_after_impact_s): once the splash is over, grains at rest are frozen.

What must hold: a sleeper does not move again; the contacts among sleepers, which leave the contact
dumps, are written once and added back to every later contact snapshot, each once; the dumps have the
frames of an impact without sleepers; and the impact integrates fewer particle-steps."""

from __future__ import annotations

import copy
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.contacts import PAIR_KEYWORDS, read_contact_snapshots, with_sleepers
from analysis.dumps import LocalSnapshot, pair_gran_local_columns, read_dump, read_local_dump
from analysis.logfile import run_cost
from campaign.plan import make_plan
from campaign.render import impact_context, render
from campaign.spec import parse_sweep

from .conftest import SWEEPS, run_single_impact


def _impact(sweep_dict, **shortcuts):
    data = copy.deepcopy(sweep_dict)
    data.setdefault("shortcuts", {}).update(shortcuts)
    return make_plan(parse_sweep(data)).impacts[0]


def test_off_by_default_same_ids_and_beds(sweep_dict):
    plain, sleeping = _impact(sweep_dict), _impact(sweep_dict, sleep_after_impact_s=0.002)
    assert impact_context(plain)["impact"]["sleep"] is None
    assert plain.id != sleeping.id and plain.bed.id == sleeping.bed.id
    deck = render("impact.in.j2", impact_context(plain))
    assert "sleep" not in deck and deck.count("\nrun ") == 2  # run 0 for the surface, then the impact


def test_deck_sleeps_on_its_step_after_writing_what_it_freezes(sweep_dict):
    run = _impact(sweep_dict, sleep_after_impact_s=0.002, sleep_speed_m_s=0.005)
    ctx = impact_context(run)
    sleep, dt = ctx["impact"]["sleep"], ctx["derived"]["timestep_s"]
    assert sleep["step"] * dt == pytest.approx(ctx["derived"]["launch"]["flight_time_s"] + 0.002, abs=dt)
    deck = render("impact.in.j2", ctx)
    order = ["group frozen subtract all all",  # nothing frozen before the sleepers
             "variable atrest atom v_speed<0.005", f"run {sleep['step']} upto", "group asleep variable asleep",
             "dump sleepers all local 1 dump.sleepers", "dump sleeperids asleep custom 1 dump.sleeperids id",
             "run 0", "undump sleepers", "velocity asleep set 0.0 0.0 0.0", "neigh_modify exclude group asleep asleep",
             "fix integr awake nve/sphere", "CAMPAIGN_FROZEN grains", f"run {ctx['impact']['steps']} upto"]
    positions = [deck.index(text, deck.index("shortcut: grains at rest") if i else 0) for i, text in enumerate(order)]
    assert positions == sorted(positions)
    # past the end, nothing sleeps
    late = _impact(sweep_dict, sleep_after_impact_s=1.0)
    assert impact_context(late)["impact"]["sleep"] is None


def test_sleep_settings_are_checked(sweep_dict):
    for bad in ({"sleep_after_impact_s": -1.0}, {"sleep_speed_m_s": 0}, {"sleep_interval_s": 0.001}):
        with pytest.raises(Exception, match=next(iter(bad))):
            _impact(sweep_dict, **bad)


def _snap(step, rows):
    cols = ["id1", "id2", "fn"]
    return LocalSnapshot(timestep=step, box_m=np.zeros((3, 2)), entries=pd.DataFrame(rows, columns=cols))


def test_later_snapshots_get_the_contacts_among_sleepers_once():
    sleepers = _snap(100, [[1, 2, 0.5], [2, 3, 0.7], [3, 9, 0.1]])  # 9 stays awake
    snaps = [_snap(50, [[1, 2, 0.4]]), _snap(100, [[1, 2, 0.5], [2, 3, 0.7]]), _snap(200, [[3, 9, 0.2]])]
    got = with_sleepers(snaps, sleepers, np.array([1, 2, 3]))
    assert got[0] is snaps[0] and got[1] is snaps[1]  # before and at the look the dump holds them itself
    assert got[2].entries.values.tolist() == [[3, 9, 0.2], [1, 2, 0.5], [2, 3, 0.7]]


@pytest.mark.liggghts
def test_the_binary_freezes_sleepers_and_the_analysis_keeps_their_contacts(tmp_path):
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_sleep"
    sweep["impact"].update(incident_velocity_m_s=[2.0])
    sweep["liquid"] = {"moisture": [0.03]}  # bridges between grains apart must survive the freezing
    sweep["output"]["full_dump_interval_s"] = 1.0e-3  # frames enough after the look
    sweep["shortcuts"] = {"sleep_after_impact_s": [0.003], "sleep_speed_m_s": 0.02}
    run_dir = run_single_impact(sweep, tmp_path)
    (ids,) = read_dump(run_dir / "dump.sleeperids")
    sleepers = ids.atoms.id.to_numpy()
    assert len(sleepers) >= 10
    # a sleeper stays where it fell asleep, with no speed, to the last frame
    frames = read_dump(run_dir / "dump.full")
    after = [f for f in frames if f.timestep > ids.timestep]
    assert len(after) >= 2
    a, b = (f.atoms.set_index("id").loc[sleepers] for f in (after[0], after[-1]))
    np.testing.assert_array_equal(a[["x", "z"]].to_numpy(), b[["x", "z"]].to_numpy())
    assert (b[["vx", "vy", "vz"]].to_numpy() == 0).all()
    # the contact dump lacks the contacts among sleepers; the analysis adds them back, each once
    names = pair_gran_local_columns(PAIR_KEYWORDS)
    raw = read_local_dump(run_dir / "dump.pairs", names)[-1].entries
    both = raw.id1.isin(sleepers) & raw.id2.isin(sleepers)
    assert not both.any()
    full = read_contact_snapshots(run_dir / "dump.pairs", names)[-1].entries
    added = full[full.id1.isin(sleepers) & full.id2.isin(sleepers)]
    assert len(added) > 0 and (added.delta < 0).any()  # bridges between sleepers apart included
    assert not full.duplicated(["id1", "id2"]).any()
    cost = run_cost(run_dir / "log.liggghts")
    assert cost.frozen_grains == len(sleepers) and cost.integrated_particle_steps < cost.particle_steps
    sp = json.loads((run_dir / "statepoint.json").read_text())
    assert sp["shortcuts"]["sleep_after_impact_s"] == 0.003
