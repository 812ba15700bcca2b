"""Gravity acts only on the grains that are integrated (templates/partials/gravity.j2).

A frozen or sleeping grain is never integrated, so the force gravity puts on it is never used; the
deck moves gravity onto the mobile grains and then onto the awake ones. What must hold: the run is
the same run to the byte, with gravity on every grain as before."""

from __future__ import annotations

import re
import shutil

import pytest
import yaml

from campaign.process import run_liggghts

from ..conftest import SWEEPS, run_single_impact

DUMPS = ("dump.full", "dump.motion", "dump.incident", "dump.pairs", "dump.sleepers", "dump.sleeperids")


def _on_every_grain(deck: str) -> str:
    """The deck as it was: gravity left on every grain, never moved."""
    deck, moved = re.subn(r"(?m)^# gravity only where it is integrated.*\n(unfix gravi\n)?fix gravi \w+ gravity .*\n",
                          "", deck)
    assert moved >= 3  # onto the mobile grains, then the awake ones at each of the looks
    deck = deck.replace("unfix gravi\ngroup awake delete", "group awake delete")
    assert "unfix gravi" not in deck and deck.count("fix gravi all gravity") == 1
    return deck


@pytest.mark.liggghts
def test_gravity_on_the_integrated_grains_only_changes_no_output_byte(tmp_path):
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_gravity"
    sweep["impact"].update(incident_velocity_m_s=[4.0], t_end_s=0.02)
    sweep["liquid"] = {"moisture": [0.03]}
    sweep["shortcuts"] = {"frozen_depth_diameters": 3.0, "frozen_distance_diameters": 5.0,
                          "sleep_after_impact_s": 0.004, "sleep_again_every_s": 0.004}
    run_dir = run_single_impact(sweep, tmp_path)
    deck = (run_dir / "in.impact").read_text()
    assert "fix gravi mobile gravity" in deck and "fix gravi awake gravity" in deck

    before = run_dir.with_name(run_dir.name + "_gravity_on_all")  # beside it: the bed links stay valid
    shutil.copytree(run_dir, before, symlinks=True, ignore=shutil.ignore_patterns("dump.*", "log.*"))
    (before / "in.impact").write_text(_on_every_grain(deck))
    result = run_liggghts(before, "in.impact")
    assert result.returncode == 0, result.error
    for name in DUMPS:
        assert (run_dir / name).read_bytes() == (before / name).read_bytes(), name
