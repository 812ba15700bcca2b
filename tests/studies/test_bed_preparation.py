"""studies/bed_preparation.py on constructed tables: unpaired shifts over beds, the beds' packing."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from campaign.bedgen import loose_packing, write_data_file
from campaign.deposit import deposit
from studies.bed_preparation import impacted_beds, packing_table, splash_rows, splash_table, stage_costs

SIZES = dict(count=300, mean_m=2.5e-4, std_m=2.5e-5, sigma=2.0, length_diameters=20)


def runs(e_r_shift: float) -> pd.DataFrame:
    """10 beds per method, 2 points each at 1 m/s: e_r shifted by e_r_shift on the deposited beds,
    n_ej drawn alike on both."""
    rng = np.random.default_rng(3)
    rows = []
    for method in ("drop", "deposit"):
        for bed in range(10):
            for point in range(2):
                rows.append({"incident_velocity": 1.0, "moisture": 0.0, "bed.preparation": method,
                             "bed_id": f"{method}{bed}", "repeat": bed + 10 * point,
                             "e_r": 0.5 + rng.normal(0, 0.05) + (e_r_shift if method == "deposit" else 0.0),
                             "n_ej": rng.poisson(10), "v_ej": 0.2, "crater_area_m2": 1e-8,
                             "crater_excavated_area_m2": 2e-8})
    return pd.DataFrame(rows)


def test_a_shifted_observable_is_told_from_an_unshifted_one():
    rows = {(r["observable"], r["v_in"]): r for r in splash_rows(runs(0.2))}
    shifted, same = rows[("e_r", 1.0)], rows[("n_ej", 1.0)]
    assert shifted["diff"] == pytest.approx(0.2, abs=0.05) and abs(shifted["diff"]) > shifted["half"]
    assert abs(same["diff"]) < same["half"]
    assert shifted["drop"].points == 10 and shifted["drop"].n == 20  # the interval is over beds
    text = splash_table(runs(0.0))
    assert "| e_r | 1.0 |" in text and "| e_r | all |" in text and "| no |" in text


def test_the_packing_table_reads_each_beds_data_file(tmp_path):
    """A deposited bed and a loose packing (never dropped) of one seed: the same grains, other porosity."""
    bed_rows = []
    for method, packing in (("drop", loose_packing(seed=5, drop_height_diameters=0.0, **SIZES)),
                            ("deposit", deposit(seed=5, **SIZES))):
        folder = tmp_path / "beds" / method
        folder.mkdir(parents=True)
        write_data_file(folder / "bed.data", packing, 2650.0)
        point = {"grains": {"diameter_mean_m": 2.5e-4}, "bed": {"length_diameters": 20, "preparation": method},
                 "shortcuts": {"geometry": "monolayer"}}
        (folder / "statepoint.json").write_text(json.dumps({"point": point}))
        bed_rows.append({"bed_id": method, "bed_index": 0, "parent_bed_id": None, "moisture": 0.0,
                         "cpu_time_s": 100.0 if method == "drop" else 10.0, "preparation": method})
    leaves = impacted_beds(tmp_path, pd.DataFrame(bed_rows)).set_index("preparation")
    assert leaves.loc["deposit", "porosity"] < leaves.loc["drop", "porosity"]
    assert leaves.loc["deposit", "chain_cpu_s"] == 10.0
    table = packing_table(leaves.reset_index())
    assert "| drop | " in table and "| deposit | " in table
    (tmp_path / "beds" / "deposit" / "status.json").write_text(json.dumps({"cost": {"steps": 1234}}))
    costs = stage_costs(tmp_path, pd.DataFrame(bed_rows))
    assert "| deposit | base | 10 (n=1) | 1234 (n=1) |" in costs and "| drop | base | 100 (n=1) | nan (n=0) |" in costs
