"""washino's force jump at contact, and the bed's rest measure that a contact trapped by it passes.

A pair of mean grains with the paper's bridge (sweeps/bond_scan_washino_paper.yaml's wet point) is held
by one grain and pulled apart on the other by a constant load. Below the jump's band the pair comes to
rest touching; inside the band it never does (it oscillates across contact), so the fastest grain's
speed never passes a rest check, while its mean speed over a check does; above the band the bridge
cannot hold it, it moves away, and neither measure calls it at rest. The checks are the bed deck's own
(templates/partials/rest_check.j2).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from analysis.washino_jump import ContactJump, contact_jump, limit_filling_angle_rad
from campaign.derive import derive_numerics
from campaign.plan import make_plan
from campaign.render import bed_context, render, rest_measure
from campaign.spec import parse_sweep
from campaign.sweepfile import read_sweep_file
from studies.washino_trap import mean_pair_jump, pair_context, run_pair_deck, wet_point

from ..conftest import SWEEPS

REST_SPEED_M_S = 3.0e-4
"""The Bond scan's bed.wet_relax_velocity_m_s."""


def _settles(tmp_path: Path, measure: str, loads_n: list[float]) -> bool:
    """Whether pairs of mean grains, one held, the other pulled apart by each load (N), pass the bed deck's
    rest check within 40 checks. Several pairs at different loads oscillate out of phase, so the speed
    check cannot pass by catching every one at a turning point."""
    point = wet_point()
    steps = 372
    dt = derive_numerics(point).timestep_s
    settle = {"rest_measure": measure, "velocity_m_s": REST_SPEED_M_S, "chunk_steps": steps,
              "chunk_s": steps * dt, "max_chunks": 40}
    run_pair_deck(tmp_path, pair_context(point, loads_n, settle=settle))
    out = (tmp_path / "stdout.txt").read_text()
    assert ("CAMPAIGN_SETTLED" in out) != ("CAMPAIGN_UNSETTLED" in out), out[-2000:]
    return "CAMPAIGN_SETTLED" in out


def test_the_paper_bridge_pulls_twice_as_hard_just_apart_as_touching():
    band = mean_pair_jump(wet_point())
    assert band.apart_n / band.touching_n == pytest.approx(1.98, abs=0.01)
    r = 1.25e-4
    assert limit_filling_angle_rad(r, r, 0.4 / 3 * math.pi * 2 * r**3) == pytest.approx(1.437, abs=1e-3)
    # a smaller bridge jumps less: the filling angle shrinks with the volume
    small = contact_jump(r, r, 1e-3 * 0.4 / 3 * math.pi * 2 * r**3, 0.025)
    assert small.apart_n / small.touching_n < 1.3


def test_only_a_load_between_the_two_pulls_is_trapped():
    band = ContactJump(touching_n=1.0e-5, apart_n=2.0e-5)
    assert band.traps(1.5e-5)
    assert not band.traps(0.5e-5) and not band.traps(2.5e-5) and not band.traps(1.0e-5)


@pytest.mark.liggghts
def test_a_trapped_contact_never_rests_by_speed_but_does_by_mean_speed(tmp_path):
    band = mean_pair_jump(wet_point())
    trapped = [band.touching_n + share * (band.apart_n - band.touching_n) for share in np.linspace(0.1, 0.9, 12)]
    assert all(band.traps(load) for load in trapped)
    assert not _settles(tmp_path / "speed", "speed", trapped)
    assert _settles(tmp_path / "mean", "mean_speed", trapped)


@pytest.mark.liggghts
def test_below_the_band_the_pair_rests_and_above_it_moves_away(tmp_path):
    band = mean_pair_jump(wet_point())
    assert _settles(tmp_path / "below", "speed", [band.touching_n / 2])
    assert _settles(tmp_path / "below_mean", "mean_speed", [band.touching_n / 2])
    assert not _settles(tmp_path / "above", "mean_speed", [1.5 * band.apart_n])


def _washino_sweep(**bed) -> dict:
    data = read_sweep_file(SWEEPS / "bond_scan_washino_paper.yaml")
    data.setdefault("bed", {}).update(bed)
    return data


def test_mean_speed_changes_the_wet_beds_checks_and_ids_and_no_dry_bed():
    base = make_plan(parse_sweep(_washino_sweep(wet_rest_measure="speed")))
    mean = make_plan(parse_sweep(_washino_sweep(wet_rest_measure="mean_speed")))
    dry = {b.id for b in base.beds if not b.settings.wet}
    assert dry == {b.id for b in mean.beds if not b.settings.wet}
    assert not {b.id for b in base.beds if b.settings.wet} & {b.id for b in mean.beds if b.settings.wet}
    for bed in mean.beds:
        deck = render("bed.in.j2", bed_context(**bed.deck_inputs()))
        assert ("compute rest_disp all displace/atom" in deck) == bed.settings.wet
        assert rest_measure(bed.point) == ("mean_speed" if bed.settings.wet else "speed")
        if bed.settings.wet:
            # every check re-makes the displacement and compares the mean speed, none the speed
            assert deck.count("uncompute rest_disp") == deck.count("run ") - 1
            assert not re.search(r'if "\$\{vmax\}', deck)
