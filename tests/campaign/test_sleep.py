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
from campaign.derive import derive_numerics, numerics_problems
from campaign.identity import identity
from campaign.plan import make_plan
from campaign.render import MAX_LOOKS, impact_context, render
from campaign.spec import SpecError, parse_sweep

from ..conftest import SWEEPS, run_single_impact


def _impact(sweep_dict, **shortcuts):
    data = copy.deepcopy(sweep_dict)
    data.setdefault("shortcuts", {}).update(shortcuts)
    return make_plan(parse_sweep(data)).impacts[0]


def test_off_by_default_same_ids_and_beds(sweep_dict):
    plain, sleeping = _impact(sweep_dict), _impact(sweep_dict, sleep_after_impact_s=0.002)
    assert impact_context(**plain.deck_inputs())["impact"]["sleep"] is None
    assert plain.id != sleeping.id and plain.bed.id == sleeping.bed.id
    deck = render("impact.in.j2", impact_context(**plain.deck_inputs()))
    assert "sleep" not in deck and deck.count("\nrun ") == 2  # run 0 for the surface, then the impact


def test_deck_sleeps_on_its_step_after_writing_what_it_freezes(sweep_dict):
    run = _impact(sweep_dict, sleep_after_impact_s=0.002, sleep_speed_m_s=0.005)
    ctx = impact_context(**run.deck_inputs())
    sleep, dt = ctx["impact"]["sleep"], ctx["derived"]["timestep_s"]
    assert sleep["step"] * dt == pytest.approx(ctx["derived"]["launch"]["flight_time_s"] + 0.002, abs=dt)
    deck = render("impact.in.j2", ctx)
    order = ["group frozen subtract all all",  # nothing frozen before the sleepers
             "variable atrest atom v_speed<0.005", f"run {sleep['step']} upto", "group asleep variable asleep",
             "dump sleepers all local 1 dump.sleepers", "dump sleeperids asleep custom 1 dump.sleeperids id",
             "run 0", "undump sleepers", "velocity asleep set 0.0 0.0 0.0",
             "set group asleep omegax 0.0 omegay 0.0 omegaz 0.0", "neigh_modify exclude group asleep asleep",
             "fix integr awake nve/sphere", "CAMPAIGN_FROZEN grains", f"run {ctx['impact']['steps']} upto"]
    positions = [deck.index(text, deck.index("shortcut: grains at rest") if i else 0) for i, text in enumerate(order)]
    assert positions == sorted(positions)
    # past the end, nothing sleeps
    late = _impact(sweep_dict, sleep_after_impact_s=1.0)
    assert impact_context(**late.deck_inputs())["impact"]["sleep"] is None


def test_later_looks_freeze_more_and_never_wake_a_sleeper(sweep_dict):
    run = _impact(sweep_dict, sleep_after_impact_s=0.002, sleep_again_every_s=0.001)
    ctx = impact_context(**run.deck_inputs())
    sleep, dt, end = ctx["impact"]["sleep"], ctx["derived"]["timestep_s"], ctx["impact"]["steps"]
    looks = sleep["looks"]
    assert looks[0] == sleep["step"] and all(step < end for step in looks) and 2 <= len(looks) <= MAX_LOOKS
    assert np.diff(looks) * dt == pytest.approx(np.full(len(looks) - 1, 0.001), abs=dt)
    deck = render("impact.in.j2", ctx)
    start = deck.index("shortcut: grains at rest")
    order = [f"run {looks[0]} upto", "variable asleep atom gmask(frozen)+", "group asleep variable asleep",
             "dump sleeperids asleep custom 1 dump.sleeperids id", "neigh_modify exclude group asleep asleep",
             f"run {looks[1]} upto", "variable asleep2 atom gmask(asleep)+", "dump sleeperids asleep2 custom",
             "dump_modify sleepers append yes", "dump_modify sleeperids append yes", "run 0", "unfix integr",
             "group awake delete", "group awake subtract all asleep2", "velocity asleep2 set 0.0 0.0 0.0",
             "neigh_modify exclude none", "neigh_modify exclude group asleep2 asleep2", "fix integr awake nve/sphere",
             f"run {looks[-1]} upto", f"run {end} upto"]
    positions = [deck.index(text, start) for text in order[:5]]
    for text in order[5:]:
        positions.append(deck.index(text, positions[-1]))
    assert positions == sorted(positions)
    assert deck.count("group awake delete") == len(looks) - 1 and deck[start:].count("CAMPAIGN_FROZEN grains") == len(looks)
    # beds are shared with one look; the id is not
    once = _impact(sweep_dict, sleep_after_impact_s=0.002)
    assert run.bed.id == once.bed.id and run.id != once.id
    # many looks are capped (two groups each, of LIGGGHTS' 32)
    often = impact_context(**_impact(sweep_dict, sleep_after_impact_s=0.002, sleep_again_every_s=1.0e-5).deck_inputs())
    assert len(often["impact"]["sleep"]["looks"]) == MAX_LOOKS


def test_a_sleepers_spin_is_stopped_unless_kept_and_only_sleeping_runs_are_re_keyed(sweep_dict):
    stopped = _impact(sweep_dict, sleep_after_impact_s=0.002)
    kept = _impact(sweep_dict, sleep_after_impact_s=0.002, sleepers_spin="kept")
    line = "set group asleep omegax 0.0 omegay 0.0 omegaz 0.0"
    assert line in render("impact.in.j2", impact_context(**stopped.deck_inputs()))
    assert line not in render("impact.in.j2", impact_context(**kept.deck_inputs()))
    # kept is what every sleeping impact did before the setting: its id leaves the setting out
    assert "sleepers_spin" not in identity(kept.point)["shortcuts"]
    assert identity(stopped.point)["shortcuts"]["sleepers_spin"] == "stopped" and stopped.id != kept.id
    assert stopped.bed.id == kept.bed.id
    # without sleep the setting is dropped: no run without sleep changes its id
    assert "sleepers_spin" not in _impact(sweep_dict).point["shortcuts"]
    bad = copy.deepcopy(sweep_dict)
    bad.setdefault("shortcuts", {})["sleepers_spin"] = "kept"
    with pytest.raises(SpecError, match="shortcuts.sleepers_spin"):
        parse_sweep(bad)


def test_sleep_settings_are_checked(sweep_dict):
    for bad in ({"sleep_after_impact_s": -1.0}, {"sleep_speed_m_s": 0}, {"sleep_interval_s": 0.001}):
        with pytest.raises(Exception, match=next(iter(bad))):
            _impact(sweep_dict, **bad)


def test_later_looks_need_a_first_one(sweep_dict):
    point = copy.deepcopy(_impact(sweep_dict).point)
    point["shortcuts"].update(sleep_after_impact_s=None, sleep_again_every_s=0.01)
    assert any(p.startswith("shortcuts.sleep_again_every_s:") for p in numerics_problems(point))


def test_a_wet_bed_looks_at_its_own_time_and_speed_and_dry_runs_keep_their_ids(sweep_dict):
    from campaign.execution import shortcuts_record
    data = copy.deepcopy(sweep_dict)
    data["liquid"]["moisture"] = [0.0, 0.03]
    data.setdefault("shortcuts", {}).update(sleep_after_impact_s=0.004, sleep_speed_m_s=1.0e-3)
    shared = make_plan(parse_sweep(data))
    data["shortcuts"].update(wet_sleep_after_impact_s=0.002, wet_sleep_speed_m_s=5.0e-3)
    own = make_plan(parse_sweep(data))
    for run in own.impacts:
        ctx = impact_context(**run.deck_inputs())
        sleep, dt = ctx["impact"]["sleep"], ctx["derived"]["timestep_s"]
        wet = run.point["liquid"]["moisture"] > 0
        after, speed = (0.002, 5.0e-3) if wet else (0.004, 1.0e-3)
        assert sleep["step"] * dt == pytest.approx(ctx["derived"]["launch"]["flight_time_s"] + after, abs=dt)
        assert f"variable atrest atom v_speed<{speed:g}\n" in render("impact.in.j2", ctx)
        record = shortcuts_record(run.point, derive_numerics(run.point))
        assert (record["sleep_after_impact_s"], record["sleep_speed_m_s"]) == (after, speed)
    dry = {r.id for r in shared.impacts if not r.point["liquid"]["moisture"]}
    wet = {r.id for r in shared.impacts if r.point["liquid"]["moisture"]}
    assert dry == {r.id for r in own.impacts if not r.point["liquid"]["moisture"]}  # dry runs never read them
    assert not wet & {r.id for r in own.impacts}
    assert {b.id for b in shared.beds} == {b.id for b in own.beds}


def test_a_wet_look_needs_grains_that_sleep_at_all(sweep_dict):
    point = copy.deepcopy(_impact(sweep_dict).point)
    for field in ("wet_sleep_after_impact_s", "wet_sleep_speed_m_s"):
        bad = copy.deepcopy(point)
        bad["shortcuts"].update(sleep_after_impact_s=None, **{field: 0.005})
        assert any(p.startswith(f"shortcuts.{field}:") for p in numerics_problems(bad)), field


def _snap(step, rows):
    cols = ["id1", "id2", "fn"]
    return LocalSnapshot(timestep=step, box_m=np.zeros((3, 2)), entries=pd.DataFrame(rows, columns=cols))


def test_later_snapshots_get_the_contacts_among_sleepers_once():
    sleepers = _snap(100, [[1, 2, 0.5], [2, 3, 0.7], [3, 9, 0.1]])  # 9 stays awake
    snaps = [_snap(50, [[1, 2, 0.4]]), _snap(100, [[1, 2, 0.5], [2, 3, 0.7]]), _snap(200, [[3, 9, 0.2]])]
    got = with_sleepers(snaps, sleepers, np.array([1, 2, 3]))
    assert got[0] is snaps[0] and got[1] is snaps[1]  # before and at the look the dump holds them itself
    assert got[2].entries.values.tolist() == [[3, 9, 0.2], [1, 2, 0.5], [2, 3, 0.7]]


def test_each_look_adds_the_contacts_it_froze_once():
    # look 1 freezes 1-3; look 2 (its dump lacks 1-2 and 2-3, no longer computed) adds 9 and 10
    looks = [_snap(100, [[1, 2, 0.5], [2, 3, 0.7], [3, 9, 0.1]]), _snap(200, [[3, 9, 0.2], [9, 10, 0.3], [10, 11, 0.4]])]
    ids = [np.array([1, 2, 3]), np.array([1, 2, 3, 9, 10])]
    snaps = [_snap(150, [[3, 9, 0.15]]), _snap(250, [[10, 11, 0.45]])]
    got = with_sleepers(snaps, looks, ids)
    assert got[0].entries.values.tolist() == [[3, 9, 0.15], [1, 2, 0.5], [2, 3, 0.7]]
    assert got[1].entries.values.tolist() == [[10, 11, 0.45], [1, 2, 0.5], [2, 3, 0.7], [3, 9, 0.2], [9, 10, 0.3]]
    with pytest.raises(ValueError, match="2 sleeper contact snapshots but 1"):
        with_sleepers(snaps, looks, ids[:1])


@pytest.mark.liggghts
@pytest.mark.parametrize("again_s,wet_look", [(None, False), (0.001, False), (None, True)],
                         ids=["one look", "looks every ms", "a wet bed's own look"])
def test_the_binary_freezes_sleepers_and_the_analysis_keeps_their_contacts(tmp_path, again_s, wet_look):
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_sleep"
    sweep["impact"].update(incident_velocity_m_s=[2.0])
    sweep["liquid"] = {"moisture": [0.03]}  # bridges between grains apart must survive the freezing
    sweep["output"]["full_dump_interval_s"] = 1.0e-3  # frames enough after the look
    sweep["shortcuts"] = {"sleep_after_impact_s": [0.003], "sleep_speed_m_s": 0.02, "sleep_again_every_s": again_s}
    if wet_look:  # the shared look would come after t_end: only the wet bed's own one can freeze anything
        sweep["shortcuts"].update(sleep_after_impact_s=[0.5], sleep_speed_m_s=1.0e-6,
                                  wet_sleep_after_impact_s=0.003, wet_sleep_speed_m_s=0.02)
    run_dir = run_single_impact(sweep, tmp_path)
    looks = read_dump(run_dir / "dump.sleeperids")
    planned = (run_dir / "in.impact").read_text().count("\ndump sleeperids ")
    assert len(looks) == planned and (planned == 1 if again_s is None else planned >= 2)
    sleepers = looks[-1].atoms.id.to_numpy()
    assert len(looks[0].atoms) >= 10
    frames = read_dump(run_dir / "dump.full")
    for earlier, later in zip(looks, looks[1:]):  # a sleeper never wakes
        assert set(earlier.atoms.id) <= set(later.atoms.id)
    assert len([f for f in frames if f.timestep > looks[0].timestep]) >= 2
    for look in looks:  # a sleeper stays where it fell asleep, with no speed, to the last frame
        after = [f for f in frames if f.timestep > look.timestep]
        a, b = (f.atoms.set_index("id").loc[look.atoms.id.to_numpy()] for f in (after[0], after[-1]))
        np.testing.assert_array_equal(a[["x", "z"]].to_numpy(), b[["x", "z"]].to_numpy())
        assert (b[["vx", "vy", "vz"]].to_numpy() == 0).all()
        assert (b["omegay"].to_numpy() == 0).all()  # nor spin (shortcuts.sleepers_spin: stopped)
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
