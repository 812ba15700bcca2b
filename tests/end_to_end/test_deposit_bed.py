"""A deposited bed on the real binary: written as grains.data, relaxed without a drop, then impacted.

One tiny scene per geometry (sweeps/smoke.yaml's 120 grains, dry, one impact at 2 m/s; the disks at the
paper's E, as tests/campaign/test_geometry.py runs them)."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from analysis.datafile import read_data_file
from campaign.spec import read_yaml

from ..conftest import SWEEPS, run_single_impact


@pytest.mark.liggghts
@pytest.mark.parametrize("geometry", ["monolayer", "disks"])
def test_a_deposited_bed_relaxes_and_is_impacted(tmp_path, geometry):
    sweep = read_yaml((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = f"deposit_{geometry}"
    sweep["bed"]["preparation"] = "deposit"
    sweep["impact"]["incident_velocity_m_s"] = [2.0]
    sweep["liquid"]["moisture"] = [0.0]
    sweep["shortcuts"] = {"geometry": geometry}
    if geometry == "disks":  # disk masses: the reduced E is far too soft (tests/campaign/test_geometry.py)
        sweep["numerics"] = {"stiffness_policy": "paper"}
    impact_dir = run_single_impact(sweep, tmp_path)
    ws = impact_dir.parent.parent
    (bed_dir,) = list((ws / "beds").iterdir())
    deck = (bed_dir / "in.bed").read_text()
    assert "read_data grains.data" in deck and "free drop" not in deck and "deposited at rest" in deck
    # the deposit was at rest before the binary saw it: relaxed, its grains moved by a fraction of <d>
    start, end = read_data_file(bed_dir / "grains.data").atoms, read_data_file(bed_dir / "bed.data").atoms
    up = "y" if geometry == "disks" else "z"
    moved = (end.set_index("id")[up] - start.set_index("id")[up]).abs()
    assert len(end) == 120 and moved.median() < 0.05 * 2.5e-4
    sp = json.loads((impact_dir / "statepoint.json").read_text())
    assert sp["point"]["bed"]["preparation"] == "deposit"
    runs = pd.read_parquet(ws / "tables" / "runs.parquet")
    beds = pd.read_csv(ws / "tables" / "beds.csv")
    assert runs["bed.preparation"].tolist() == ["deposit"] and runs.e_r.between(0, 1).all()
    assert beds.preparation.tolist() == ["deposit"] and "packing.size_depth_slope" in beds
