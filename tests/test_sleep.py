"""Sleeping grains (shortcuts.sleep_after_impact_s): once the splash is over, grains at rest are frozen.

What must hold: a sleeper does not move again; the contact dumps still hold the contacts between
sleepers (they are woken for that one step); the dumps have the frames of an impact without sleepers;
and the impact costs fewer integrated particle-steps."""

from __future__ import annotations

import copy
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from analysis.contacts import PAIR_KEYWORDS
from analysis.dumps import pair_gran_local_columns, read_dump, read_local_dump
from analysis.logfile import run_cost
from campaign.plan import make_plan
from campaign.render import impact_context, render, sleep_schedule
from campaign.spec import parse_sweep

from .conftest import ROOT, SWEEPS


def _impact(sweep_dict, **shortcuts):
    data = copy.deepcopy(sweep_dict)
    data.setdefault("shortcuts", {}).update(shortcuts)
    return make_plan(parse_sweep(data)).impacts[0]


def test_schedule_looks_every_interval_and_wakes_one_step_before_each_contact_dump():
    ops = sleep_schedule(first_step=100, every_steps=50, end_step=400, pair_every=200)
    assert [(op["step"], op["then"]) for op in ops] == [
        (100, "sleep"), (150, "sleep"), (199, "wake"), (200, "sleep"), (250, "sleep"), (300, "sleep"),
        (350, "sleep"), (399, "wake"), (400, None)]
    sleeps = [op for op in ops if op["then"] == "sleep"]
    # two group names in turn, each look keeping the previous look's sleepers asleep
    assert [op["group"] for op in sleeps] == ["sleep0", "sleep1"] * 3
    assert [op["previous"] for op in sleeps] == [None, "sleep0", "sleep1", "sleep0", "sleep1", "sleep0"]
    assert all(op["awake"] == op["group"].replace("sleep", "awake") for op in sleeps)
    # a wake keeps the sleepers' group, so the look on the dump's step puts them back to sleep
    assert ops[2]["group"] == "sleep1" and ops[3]["previous"] == "sleep1"


def test_schedule_without_contact_dumps_or_after_the_end():
    assert [op["then"] for op in sleep_schedule(10, 30, 100, None)] == ["sleep"] * 3 + [None]
    assert sleep_schedule(500, 30, 100, 50) == [{"step": 100, "then": None}]
    # a dump before the first look needs no wake
    assert [op["step"] for op in sleep_schedule(60, 100, 200, 50)] == [60, 99, 100, 149, 150, 160, 199, 200]


def test_off_by_default_same_ids_and_beds(sweep_dict):
    plain, sleeping = _impact(sweep_dict), _impact(sweep_dict, sleep_after_impact_s=0.002)
    assert impact_context(plain)["impact"]["sleep"] is None
    assert plain.id != sleeping.id and plain.bed.id == sleeping.bed.id
    deck = render("impact.in.j2", impact_context(plain))
    assert "sleep" not in deck and deck.count("\nrun ") == 2  # run 0 for the surface, then the impact


def test_deck_sleeps_on_the_schedule_and_says_so(sweep_dict):
    run = _impact(sweep_dict, sleep_after_impact_s=0.002, sleep_interval_s=0.002, sleep_speed_m_s=0.005)
    ctx = impact_context(run)
    sleep = ctx["impact"]["sleep"]
    dt = ctx["derived"]["timestep_s"]
    first = sleep["schedule"][0]["step"]
    assert first * dt == pytest.approx(ctx["derived"]["launch"]["flight_time_s"] + 0.002, abs=dt)
    assert sleep["schedule"][-1] == {"step": ctx["impact"]["steps"], "then": None}
    deck = render("impact.in.j2", ctx)
    assert "group frozen subtract all all" in deck  # nothing frozen before the sleepers
    assert "variable atrest atom v_speed<0.005" in deck
    runs = [line for line in deck.splitlines() if line.startswith("run ") and line != "run 0"]
    assert runs == [f"run {op['step']} upto" for op in sleep["schedule"]]
    assert deck.count("neigh_modify exclude group sleep") == sum(op["then"] == "sleep" for op in sleep["schedule"])


def test_sleep_settings_are_checked(sweep_dict):
    for bad in ({"sleep_after_impact_s": -1.0}, {"sleep_speed_m_s": 0}, {"sleep_interval_s": 5.0}):
        with pytest.raises(Exception, match=next(iter(bad))):
            _impact(sweep_dict, **bad)


@pytest.mark.liggghts
def test_the_binary_freezes_sleepers_and_still_dumps_their_contacts(tmp_path):
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_sleep"
    sweep["impact"].update(incident_velocity_m_s=[2.0])
    sweep["liquid"] = {"moisture": [0]}
    sweep["shortcuts"] = {"sleep_after_impact_s": [0.001], "sleep_interval_s": 0.001, "sleep_speed_m_s": 0.01}
    path = tmp_path / "sleep.yaml"
    path.write_text(yaml.safe_dump(sweep))
    ws = tmp_path / "ws"
    done = subprocess.run([sys.executable, "-m", "campaign.cli", "run", str(path), "--workspace", str(ws), "-j", "1"],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    (run_dir,) = list((ws / "impacts").iterdir())
    status = json.loads((run_dir / "status.json").read_text())
    assert status["state"] == "done", status
    frames = read_dump(run_dir / "dump.full")
    last = frames[-1].atoms.set_index("id")
    speed = np.sqrt(last.vx**2 + last.vy**2 + last.vz**2)
    sleepers = speed.index[speed == 0.0]  # awake grains under gravity never hold exactly zero
    assert len(sleepers) >= 10
    # a sleeper stays where it fell asleep: the frame before the end holds it at the same place, but
    # for the one step it was awake for a contact dump (1e-4 <d>; a grain at 0.01 m/s moves 1e5 x more)
    before = frames[-2].atoms.set_index("id").loc[sleepers]
    asleep_then = before.index[np.sqrt(before.vx**2 + before.vy**2 + before.vz**2) == 0.0]
    assert len(asleep_then) > 0
    np.testing.assert_allclose(before.loc[asleep_then, ["x", "z"]].to_numpy(),
                               last.loc[asleep_then, ["x", "z"]].to_numpy(), rtol=0, atol=1e-4 * 2.5e-4)
    # the last contact dump has contacts between two sleepers: they were woken for it
    pairs = read_local_dump(run_dir / "dump.pairs", columns=pair_gran_local_columns(PAIR_KEYWORDS))[-1].entries
    both = pairs.id1.isin(sleepers) & pairs.id2.isin(sleepers)
    assert both.sum() > 0
    cost = run_cost(run_dir / "log.liggghts")
    # the log counts the last look's sleepers as frozen, and the runs after each look integrate fewer grains
    assert cost.frozen_grains == len(sleepers)
    assert cost.integrated_particle_steps < cost.particle_steps
    sp = json.loads((run_dir / "statepoint.json").read_text())
    assert sp["shortcuts"]["sleep_after_impact_s"] == 0.001
