"""studies.cohesion_variants: claims per wet regime and the cost by kind of run, on constructed data."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

from studies.cohesion_variants import costs, regime_text, regimes


def _runs() -> pd.DataFrame:
    rng = np.random.default_rng(1)
    rows = []
    for v in (1.0, 5.0, 7.0):
        for r in range(5):
            rows.append({"incident_velocity": v, "moisture": 0.0, "repeat": r, "n_ej": 3 * v + rng.normal(0, 1)})
            for bond, drop in ((0.1, 0.0), (79.0, 2.5 * v)):
                rows.append({"incident_velocity": v, "moisture": 0.03, "repeat": r, "capillary.bond_number": bond,
                             "capillary.model": "easo", "n_ej": 3 * v - drop + rng.normal(0, 1)})
    return pd.DataFrame(rows)


def test_each_bond_number_is_judged_with_every_dry_run():
    found = regimes(_runs())
    assert [label for label, _ in found] == ["easo, Bo = 0.1", "easo, Bo = 79"]
    for _, sub in found:
        assert (sub.moisture == 0).sum() == 15 and (sub.moisture > 0).sum() == 15
    weak, strong = (regime_text(label, sub) for label, sub in found)
    row = next(line for line in strong if line.startswith("| n_ej_falls_with_w"))
    assert "| reproduced |" in row
    assert "| reproduced |" not in next(line for line in weak if line.startswith("| n_ej_falls_with_w"))


def test_costs_sum_finished_runs_by_kind(tmp_path):
    for kind, name, w, state, cpu in (("beds", "a", 0.0, "done", 10.0), ("beds", "b", 0.03, "done", 2.0),
                                      ("impacts", "c", 0.03, "done", 5.0), ("impacts", "d", 0.03, "failed", 9.0)):
        folder = tmp_path / kind / name
        folder.mkdir(parents=True)
        (folder / "status.json").write_text(json.dumps({"state": state, "cpu_time_s": cpu}))
        (folder / "statepoint.json").write_text(json.dumps({"point": {"liquid": {"moisture": w}}}))
    assert costs(tmp_path) == {"dry beds": (1, 10.0), "wet beds": (1, 2.0), "wet impacts": (1, 5.0)}
