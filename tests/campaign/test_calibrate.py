"""The calibration's rounds on constructed results: the first round is space-filling and fixed by the
seed, later rounds gather where the posterior is, and the posterior finds the restitution a constructed
e_r points to while leaving an inert setting spread over its range."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
import yaml

from campaign.calibrate import (
    calibration_plan,
    evaluate,
    posterior_of,
    posterior_table,
    round_units,
    unit_to_settings,
    write_calibration,
)
from campaign.spec import SpecError, load_sweep, parse_sweep, read_yaml
from campaign.workspace import Workspace

from ..conftest import SWEEPS

SCREEN = {
    "bootstrap": 30,
    "parameters": {"material.restitution_coefficient": {"range": [0.5, 0.9], "source": "test"},
                   "material.friction_coefficient": {"range": [0.1, 0.5], "source": "test"}},
    "targets": [{"name": "dry_e_r", "observable": "e_r", "low": 0.64, "high": 0.64, "precision": 0.02}],
    "calibrate": {"parameters": ["material.restitution_coefficient", "material.friction_coefficient"],
                  "rounds": 3, "sets_per_round": 6, "candidates": 2048},
}


def _sweep(screen=None):
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["liquid"]["moisture"] = 0
    data["impact"]["repeats"] = 3
    data["screen"] = copy.deepcopy(SCREEN if screen is None else screen)
    return parse_sweep(data)


def _runs(cp):
    """e_r = 0.8 e (so the stated 0.64 means e = 0.8) plus a point's own offset; friction does nothing."""
    rows = [{"run_id": i.id, "e_r": 0.8 * i.point["material"]["restitution_coefficient"] + 0.005 * (i.repeat - 1)}
            for i in cp.plan.impacts]
    return pd.DataFrame(rows)


def _rounds(sweep):
    units, evaluated = [], None
    for r in range(sweep.screen.calibrate.rounds):
        units.append(round_units(sweep, r, evaluated))
        cp = calibration_plan(sweep, units)
        evaluated = evaluate(sweep, cp.membership, _runs(cp), len(cp.rows), cp.unit, sweep.screen.bootstrap)
    return cp, evaluated


def test_a_calibration_refuses_a_setting_the_screen_does_not_range_over():
    bad = {**SCREEN, "calibrate": {"parameters": ["material.poissons_ratio"]}}
    with pytest.raises(SpecError, match=r"calibrate\.parameters: \['material\.poissons_ratio'\] are not screened ranges"):
        _sweep(bad)
    with pytest.raises(SpecError, match="calibrate: needs targets"):
        _sweep({**SCREEN, "targets": []})


def test_the_first_round_is_fixed_by_the_seed_and_rounded_inside_the_ranges():
    sweep = _sweep()
    first = round_units(sweep, 0, None)
    assert np.array_equal(first, round_units(sweep, 0, None)) and len(first) == 6
    for u in first:
        settings, back = unit_to_settings(sweep, u)
        e = settings["material.restitution_coefficient"]
        assert 0.5 <= e <= 0.9 and float(f"{e:.4g}") == e
        assert np.allclose(back, u, atol=1e-3)


def test_the_posterior_finds_the_restitution_and_leaves_the_inert_setting_spread():
    sweep = _sweep()
    cp, evaluated = _rounds(sweep)
    assert len(cp.rows) == 18 and set(cp.rounds) == {0, 1, 2}
    assert cp.membership.groupby("row").repeat.nunique().eq(3).all()  # every set on the same 3 points
    post, _ = posterior_of(sweep, evaluated)
    table = posterior_table(sweep, post, len(cp.rows), 3).set_index("parameter")
    e = table.loc["material.restitution_coefficient"]
    assert abs(e["mean"] - 0.8) < 0.02 and e["q2.5"] < 0.8 < e["q97.5"] and e["q97.5"] - e["q2.5"] < 0.12
    mu = table.loc["material.friction_coefficient"]
    assert mu["sd"] > 0.2 * 0.4 / np.sqrt(12) * 4  # near the uniform's 0.115: the data say nothing of it
    later = np.array([r.settings["material.restitution_coefficient"] for r in cp.rows if cp.rounds[r.index] > 0])
    assert np.mean(np.abs(later - 0.8)) < 0.06  # the later rounds ran where the posterior is


def test_the_outputs_are_written_and_the_map_set_is_a_sweep_file(tmp_path):
    sweep = _sweep()
    cp, evaluated = _rounds(sweep)
    sweep_file = tmp_path / "cal.yaml"
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data.update(liquid={"moisture": 0}, screen=SCREEN)
    data["impact"]["repeats"] = 3
    sweep_file.write_text(yaml.safe_dump(data))
    out = write_calibration(sweep, cp, evaluated, Workspace(tmp_path / "ws"), sweep_file)
    sets = pd.read_csv(tmp_path / "ws" / "tables" / "calibration.csv")
    assert len(sets) == 18 and {"round", "dry_e_r", "dry_e_r_sd"} <= set(sets.columns)
    assert (tmp_path / "ws" / "figures" / "calibration.png").stat().st_size > 0
    best = load_sweep(out["best"])
    assert best.screen is None and abs(np.ravel(best.material.restitution_coefficient)[0] - 0.8) < 0.03
    assert "dry_e_r" in out["best"].read_text().split("\n", 4)[2]
