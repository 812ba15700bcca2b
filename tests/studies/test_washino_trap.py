"""studies/washino_trap.py's pure parts on constructed data: the per-step log, a bed snapshot's trapped
contacts and creep, the bridges near rupture, the diagnostic deck, and two regimes paired."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
import pytest

from campaign.plan import make_plan
from campaign.render import bed_context, render
from campaign.spec import parse_sweep
from campaign.sweepfile import read_sweep_file
from studies.washino_trap import oscillation

from ..conftest import SWEEPS


def _washino_sweep(**bed) -> dict:
    data = read_sweep_file(SWEEPS / "bond_scan_washino_paper.yaml")
    data.setdefault("bed", {}).update(bed)
    return data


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
