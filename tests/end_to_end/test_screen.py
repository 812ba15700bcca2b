"""`campaign screen` with the real binary on a smoke-size scene: 2 parameters, r = 2, end to end."""

from __future__ import annotations

import pandas as pd
import pytest
import yaml

from campaign.spec import load_sweep, read_yaml

from ..conftest import SWEEPS
from .test_e2e import campaign


def dry_smoke(screen: dict) -> dict:
    """sweeps/smoke.yaml dry, on 2 impact points, with this screen block."""
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["liquid"]["moisture"] = 0
    data["impact"]["repeats"] = 2
    return {**data, "screen": screen}


@pytest.mark.liggghts
def test_a_tiny_screen_writes_its_tables_figure_and_a_best_sweep_plan_accepts(tmp_path):
    data = dry_smoke({
        "trajectories": 2, "levels": 4, "bootstrap": 20, "observables": ["e_r", "n_ej"],
        "parameters": {"material.restitution_coefficient": {"range": [0.5, 0.9], "source": "test"},
                       "numerics.timestep_fraction": {"range": [0.04, 0.1], "source": "test"}},
        "targets": [{"name": "dry_e_r", "observable": "e_r", "low": 0.5, "high": 0.6, "precision": 0.05}]})
    sweep, ws = tmp_path / "screen.yaml", tmp_path / "ws"
    sweep.write_text(yaml.safe_dump(data))
    done = campaign("screen", str(sweep), "--workspace", str(ws), "-j", "2")
    assert done.returncode == 0, done.stderr
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert len(runs) == 6 * 2 * 2  # 2 (2 + 1) sets x 2 V_in x 2 points, none shared
    assert runs.groupby("repeat").seed.nunique().eq(1).all()  # every set: the same seeded impact points
    # a step in the time step fraction (NOT_BED) keeps the bed: fewer beds than sets
    assert runs.bed_id.nunique() < 6
    table = pd.read_csv(ws / "tables" / "screen.csv")
    assert set(table.parameter) == {"material.restitution_coefficient", "numerics.timestep_fraction"}
    assert {"mu_star", "mu", "sigma", "mu_star_low", "mu_star_high"} <= set(table.columns)
    assert set(table.quantity) == {"dry_e_r", "n_ej_w0"}
    er = table[table.quantity == "dry_e_r"].set_index("parameter")
    assert er.mu_star["material.restitution_coefficient"] > er.mu_star["numerics.timestep_fraction"]
    ranking = pd.read_csv(ws / "tables" / "screen_ranking.csv")
    assert list(ranking["rank"]) == list(range(1, 7)) and ranking.distance.is_monotonic_increasing
    assert (ws / "figures" / "screen.png").stat().st_size > 0
    best = load_sweep(ws / "screen_best.yaml")
    assert best.screen is None and best.name == f"{data['name']}_best"
    assert campaign("plan", str(ws / "screen_best.yaml")).returncode == 0
    status = campaign("status", str(sweep), "--workspace", str(ws))
    assert status.returncode == 0 and "every parameter set of the screen" in status.stdout, status.stderr
