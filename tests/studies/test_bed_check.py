"""studies/bed_check.py on constructed tables: the impacts' beds, their chain cost, the pairing."""

from __future__ import annotations

import pandas as pd
import pytest

from studies.bed_check import impact_beds, paired_table, report


def beds(rows):
    cols = ["bed_id", "bed_index", "parent_bed_id", "moisture", "cpu_time_s", "packing.porosity",
            "packing.coordination", "packing.surface_roughness_diameters", "packing.depth_diameters"]
    return pd.DataFrame(rows, columns=cols)


CHEAP = beds([["soft0", 0, None, 0.0, 80.0, 0.17, 3.5, 0.4, 48.8],
              ["stiff0", 0, "soft0", 0.0, 50.0, 0.171, 3.4, 0.41, 48.7],
              ["wet0", 0, "stiff0", 0.03, 15.0, 0.171, 3.45, 0.41, 48.7]])
DIRECT = beds([["direct0", 0, None, 0.0, 200.0, 0.172, 3.42, 0.42, 48.6]])


def test_the_impact_bed_is_the_last_dry_bed_of_its_chain_and_costs_the_whole_chain():
    cheap = impact_beds(CHEAP)
    assert cheap.loc[0, "bed_id"] == "stiff0" and cheap.loc[0, "chain_cpu_s"] == pytest.approx(130.0)
    assert impact_beds(DIRECT).loc[0, "chain_cpu_s"] == pytest.approx(200.0)


def test_impacts_pair_by_speed_moisture_and_repeat():
    key = {"incident_velocity": [5.0, 5.0, 5.0], "moisture": [0.0] * 3, "repeat": [0, 1, 2]}
    cheap = pd.DataFrame({**key, "e_r": [0.5, 0.6, 0.7], "n_ej": [10, 12, 14]})
    direct = pd.DataFrame({**key, "repeat": [2, 1, 0], "e_r": [0.6, 0.5, 0.4], "n_ej": [14, 12, 10]})
    text = paired_table(cheap, direct)
    # repeat 0: 0.5 - 0.4, repeat 1: 0.6 - 0.5, repeat 2: 0.7 - 0.6: each +0.1, no spread
    assert "| e_r | 0.6 | 0.5 | +0.1 [0.1, 0.1] | 3 |" in text
    assert "| n_ej | 12 | 12 | +0 [0, 0] | 3 |" in text


def test_missing_workspaces_say_what_to_run(tmp_path):
    text = report(tmp_path / "a", tmp_path / "b")
    assert "not available yet" in text and "sweeps/bed_check.yaml" in text
