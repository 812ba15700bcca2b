"""`campaign calibrate` with the real binary on a smoke-size scene: one setting, 2 rounds of 2 sets."""

from __future__ import annotations

import pandas as pd
import pytest
import yaml

from campaign.spec import load_sweep

from .test_e2e import campaign
from .test_screen import dry_smoke


@pytest.mark.liggghts
def test_a_tiny_calibration_runs_its_rounds_and_writes_a_posterior_and_a_map_sweep(tmp_path):
    data = dry_smoke({
        "bootstrap": 20,
        "parameters": {"material.restitution_coefficient": {"range": [0.5, 0.9], "source": "test"}},
        "targets": [{"name": "dry_e_r", "observable": "e_r", "low": 0.5, "high": 0.6, "precision": 0.05}],
        "calibrate": {"parameters": ["material.restitution_coefficient"], "rounds": 2, "sets_per_round": 2,
                      "candidates": 256}})
    sweep, ws = tmp_path / "cal.yaml", tmp_path / "ws"
    sweep.write_text(yaml.safe_dump(data))
    done = campaign("calibrate", str(sweep), "--workspace", str(ws), "-j", "2")
    assert done.returncode == 0, done.stderr
    assert "round 2 of 2" in done.stderr
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert len(runs) == 4 * 2 * 2  # 2 rounds x 2 sets x 2 V_in x 2 points
    assert runs.groupby("repeat").seed.nunique().eq(1).all()  # every set on the same seeded points
    sets = pd.read_csv(ws / "tables" / "calibration.csv")
    assert list(sets["round"]) == [0, 0, 1, 1] and sets.dry_e_r.notna().all()
    post = pd.read_csv(ws / "tables" / "calibration_posterior.csv").iloc[0]
    assert 0.5 <= post["q2.5"] <= post["median"] <= post["q97.5"] <= 0.9
    assert (ws / "figures" / "calibration.png").stat().st_size > 0
    best = load_sweep(ws / "calibration_best.yaml")
    assert best.screen is None and 0.5 <= best.material.restitution_coefficient[0] <= 0.9
    again = campaign("calibrate", str(sweep), "--workspace", str(ws), "--no-run")  # the same rounds, nothing run
    assert again.returncode == 0, again.stderr
    assert pd.read_csv(ws / "tables" / "calibration.csv").equals(sets)
