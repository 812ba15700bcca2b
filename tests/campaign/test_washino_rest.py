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
import pandas as pd
import pytest

from analysis.washino_jump import ContactJump, contact_jump, limit_filling_angle_rad
from campaign.derive import derive_numerics
from campaign.plan import make_plan
from campaign.render import bed_context, render, rest_measure
from campaign.spec import parse_sweep
from campaign.sweepfile import read_sweep_file
from studies.washino_trap import mean_pair_jump, oscillation, pair_context, run_pair_deck, wet_point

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


def test_oscillation_reads_the_late_steps_of_a_per_step_log():
    log = "Step v_gap v_v2\n" + "".join(f"{s} {g} {v}\n" for s, g, v in
                                         [(1, -5e-9, 3e-3), (2, 1e-9, -1e-3), (3, -1e-9, 5e-4), (4, 2e-9, -2e-4)])
    late = oscillation(log + "Loop time of 0.1\n", after_step=1)
    assert late == {"max_speed_m_s": 1e-3, "gap_min_m": -1e-9, "gap_max_m": 2e-9, "share_apart": 2 / 3}


def test_trapped_contacts_and_creep_on_constructed_grains():
    from studies.washino_trap import creep, trap_summary

    atoms = pd.DataFrame({"id": [1, 2, 3, 4], "x": [0.0, 1e-3, 2e-3, 3e-3], "z": [0.0] * 4,
                          "vx": [1e-3, 0.0, 2e-5, 0.0], "vz": [0.0] * 4})
    zero = {"ftx": 0.0, "fty": 0.0}
    pairs = pd.DataFrame([{"id1": 1, "id2": 2, "delta": 1e-9, "ftz": 1e-8, **zero},     # caught at contact
                          {"id1": 2, "id2": 3, "delta": 3e-8, "ftz": 2e-6, **zero},     # resting contact
                          {"id1": 3, "id2": 4, "delta": -2e-5, "ftz": 0.0, **zero}])    # bridge apart
    s = trap_summary(atoms, pairs, rest_speed_m_s=3e-4)
    assert (s["trapped contacts"], s["grains in a trapped contact"], s["bridges apart"]) == (1, 2, 1)
    assert (s["grains faster than rest"], s["of them in a trapped contact"]) == (1, 1)
    assert s["median |F_t| trapped contacts (N)"] == 1e-8 and s["median |F_t| other contacts (N)"] == 2e-6
    later = atoms.assign(x=atoms.x + [0.0, 1e-6, 0.0, -0.01 + 1e-7])  # grain 4 crosses the periodic end
    c = creep(atoms, later, interval_s=1e-3, length_m=0.01, rest_speed_m_s=3e-4)
    assert c["grains above rest"] == 1 and c["largest mean speed (m/s)"] == pytest.approx(1e-3)


def test_the_diagnostic_deck_keeps_the_bed_setup_and_refuses_a_dry_deck():
    from studies.washino_trap import diag_deck

    plan = make_plan(parse_sweep(_washino_sweep(wet_rest_measure="mean_speed")))
    wet = next(b for b in plan.beds if b.settings.wet)
    deck = render("bed.in.j2", bed_context(**wet.deck_inputs()))
    diag = diag_deck(deck, cool_steps=100, chunk_steps=10, dump_every=10, dump_chunks=2)
    assert diag.startswith(deck.partition("# the liquid: every grain")[0].partition("pair_coeff * *")[0])
    assert diag.index("compute pgl") < diag.index("run 0") and "run 20\n" in diag
    dry = render("bed.in.j2", bed_context(**next(b for b in plan.beds if not b.settings.wet).deck_inputs()))
    with pytest.raises(ValueError, match="not a wet bed deck"):
        diag_deck(dry, 100, 10, 10, 2)


def test_against_pairs_wet_impacts_on_v_in_and_repeat_and_filters_the_bond_number(tmp_path):
    from studies.washino_trap import AGAINST_OBSERVABLES, against

    def ws(name: str, rows: list[dict]) -> Path:
        (tmp_path / name / "tables").mkdir(parents=True)
        frame = pd.DataFrame(rows)
        for column in AGAINST_OBSERVABLES:
            frame[column] = frame.get(column, 1.0)
        frame.to_csv(tmp_path / name / "tables" / "runs.csv", index=False)
        return tmp_path / name

    keys = [(v, r) for v in (1.0, 5.0) for r in range(3)]
    first = ws("a", [{"incident_velocity": v, "repeat": r, "moisture": 0.03, "n_ej": 2.0 + r} for v, r in keys]
               + [{"incident_velocity": v, "repeat": r, "moisture": 0.0, "n_ej": 50.0} for v, r in keys])
    second = ws("b", [{"incident_velocity": v, "repeat": r, "moisture": 0.03, "n_ej": 1.0 + r,
                       "capillary.bond_number": 79.0} for v, r in keys]
                + [{"incident_velocity": v, "repeat": r, "moisture": 0.03, "n_ej": 9.0,
                    "capillary.bond_number": 0.1} for v, r in keys])
    text = against(first, second, bond=79.0)
    assert "6 paired wet impacts" in text
    assert "| n_ej | 3 | 2 | 1 [1, 1] | 3 |" in text
    assert "| e_r | 1 | 1 | 0 [0, 0] | 3 |" in text


def test_near_rupture_counts_the_bridges_just_inside_their_rupture_distance():
    from analysis.capillary import rupture_distance_m
    from studies.washino_trap import near_rupture

    r = 1.25e-4
    s_c = rupture_distance_m(0.4 / 3 * math.pi * 2 * r**3, 0.0)
    atoms = pd.DataFrame({"id": [1, 2, 3], "radius": [r, r, r]})
    pairs = pd.DataFrame({"id1": [1, 2, 1], "id2": [2, 3, 3], "delta": [-0.995 * s_c, -0.985 * s_c, -0.5 * s_c]})
    assert near_rupture(atoms, pairs) == {"bridges within 1% below S_c": 1, "bridges 1-2% below S_c": 1,
                                          "bridges beyond S_c": 0}
