"""Sleepers in a base bed's cooling (bed.cooling_sleep_speed_m_s, templates/partials/bed_sleep.j2).

What must hold: nothing changes without the setting (the deck and the ids); with it, the deck holds the grains
at rest still at every check of the cooling (no speed, no spin, not integrated, no contacts among them), then
wakes every grain and cools the bed again before the quiet check, so the bed is at rest by the same test as
one without sleepers; the drop before the cooling is the same run. On the binary: a small bed puts grains to
sleep, wakes them all, and ends settled with every grain, next to the same bed settled without sleepers.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import yaml

from analysis.datafile import read_data_file
from campaign.plan import make_plan
from campaign.render import bed_context, render
from campaign.spec import SpecError, parse_sweep
from campaign.sweepfile import read_sweep_file

from ..conftest import ROOT, SWEEPS


def _sweep_with(**bed):
    sweep = read_sweep_file(SWEEPS / "smoke.yaml")
    sweep["bed"].update(bed)
    return sweep


def _base(**bed):
    plan = make_plan(parse_sweep(_sweep_with(**bed)))
    return next(b for b in plan.beds if b.parent is None), plan


def test_off_by_default_and_on_a_new_base_bed_id():
    plain, plain_plan = _base()
    sleeping, sleeping_plan = _base(cooling_sleep_speed_m_s=0.01)
    assert plain.id != sleeping.id
    deck = render("bed.in.j2", bed_context(**plain.deck_inputs()))
    assert "asleep" not in deck and "contact/atom" not in deck
    # the impacts stand on the new bed: they are new runs
    assert {i.id for i in plain_plan.impacts}.isdisjoint({i.id for i in sleeping_plan.impacts})


def test_the_deck_sleeps_at_each_failed_check_then_wakes_all_before_the_quiet_check():
    base, _ = _base(cooling_sleep_speed_m_s=0.01)
    ctx = bed_context(**base.deck_inputs())
    deck = render("bed.in.j2", ctx)
    order = ["compute ncont all contact/atom", "thermo_style custom step time atoms ke c_vmaxc c_ncsum",
             f"run {ctx['settle']['drop_steps']}", "variable atrest atom v_speed<0.01", "label cooling",
             "then \"jump SELF cooled\"", "group asleep variable sleeping", "velocity asleep set 0.0 0.0 0.0",
             "set group asleep omegax 0.0 omegay 0.0 omegaz 0.0", "neigh_modify exclude group asleep asleep",
             "fix integr awake nve/sphere", "fix gravi awake gravity", "next cooled", "label cooled",
             "CAMPAIGN_BED_WOKEN", "neigh_modify exclude none", "fix integr all nve/sphere", "fix gravi all gravity",
             f"fix cool all viscous {10 * ctx['settle']['cooling_gamma_kg_s']:.9g}", "label waking", "label awake",
             "label quieting", "CAMPAIGN_SETTLED"]
    at = 0
    for text in order:  # each in the deck, after the one before it
        at = deck.index(text, at) + len(text)
    # a relaxation from a parent has no sleepers: it starts from the parent's data file, all of it moving
    relaxed = [b for b in make_plan(parse_sweep(_sweep_with(cooling_sleep_speed_m_s=0.01))).beds if b.parent]
    assert relaxed and all("asleep" not in render("bed.in.j2", bed_context(**b.deck_inputs())) for b in relaxed)


def test_the_speed_is_checked():
    with pytest.raises(SpecError, match="bed.cooling_sleep_speed_m_s"):
        parse_sweep(_sweep_with(cooling_sleep_speed_m_s=0))


def _settle(tmp_path, name, **bed):
    sweep = _sweep_with(**bed)
    sweep["name"] = name
    sweep["liquid"] = {"moisture": [0]}
    sweep["impact"]["incident_velocity_m_s"] = [2.0]
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(sweep))
    base = next(b for b in make_plan(parse_sweep(sweep)).beds if b.parent is None)
    ws = tmp_path / name
    done = subprocess.run([sys.executable, "-m", "campaign.cli", "run-one", str(path), "--workspace", str(ws),
                           "--bed", base.id, "--bed-store", "none"], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return ws / "beds" / base.id


@pytest.mark.liggghts
def test_the_binary_sleeps_wakes_and_settles_the_bed_the_drop_made(tmp_path):
    plain = _settle(tmp_path, "plain")
    sleeping = _settle(tmp_path, "sleeping", cooling_sleep_speed_m_s=0.003)
    log = (sleeping / "log.liggghts").read_text()
    asleep = [int(line.split()[2]) for line in log.splitlines() if line.startswith("CAMPAIGN_BED_ASLEEP grains")]
    # several looks (each after a check the awake grains failed), and no sleeper wakes before the end
    assert len(asleep) >= 2 and asleep == sorted(asleep) and asleep[-1] > 0
    woken = [line for line in log.splitlines() if line.startswith("CAMPAIGN_BED_WOKEN grains")]
    assert len(woken) == 1 and int(woken[0].split()[2]) == asleep[-1]
    settled = [line for line in log.splitlines() if line.startswith("CAMPAIGN_SETTLED vmax")]
    assert len(settled) == 1 and float(settled[0].split()[2]) < 1.0e-3  # smoke's settle_velocity_m_s, all awake
    a, b = (read_data_file(d / "bed.data").atoms.set_index("id").sort_index() for d in (plain, sleeping))
    assert a.index.equals(b.index)  # every grain is in the bed
    # the same drop: the grains end where the bed without sleepers has them, to a small part of a grain
    moved = np.hypot(a.x - b.x, a.z - b.z) / a.diameter.mean()
    assert np.median(moved) < 0.01
