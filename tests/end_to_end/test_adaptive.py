"""`campaign run` on an adaptive sweep with the real binary: rounds run, are judged once, and keep ids."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pandas as pd
import pytest
import yaml

from campaign.spec import read_yaml

from ..conftest import ROOT, SWEEPS


def campaign(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True, text=True,
                          env=dict(os.environ), timeout=900)


@pytest.mark.liggghts
def test_rounds_are_run_judged_once_and_points_keep_their_ids(tmp_path):
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["liquid"]["moisture"] = 0
    data["impact"]["incident_velocity_m_s"] = [4.0]
    # a target no 2-point interval can meet (its t critical value is in the hundreds): round 2 must run
    data["impact"]["repeats"] = {"adaptive": {"max_points": 4, "rounds": 2, "target_relative_half_width": 0.01,
                                              "observables": ["n_ej", "e_r"]}}
    sweep, ws = tmp_path / "adaptive.yaml", tmp_path / "ws"
    sweep.write_text(yaml.safe_dump(data))
    first = campaign("run", str(sweep), "--workspace", str(ws), "-j", "2")
    assert first.returncode == 0, first.stderr
    state = json.loads((ws / "adaptive.json").read_text())
    assert [r["round"] for r in state["rounds"]] == [1, 2]
    (case,) = state["rounds"][0]["cases"]
    assert state["rounds"][0]["cases"][case]["n"] == 2 and state["rounds"][0]["cases"][case]["decision"] == "continue"
    assert state["rounds"][1]["cases"][case] == {**state["rounds"][1]["cases"][case], "n": 4, "decision": "max points"}
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert sorted(runs.repeat) == [0, 1, 2, 3] and runs.bed_id.nunique() == 2  # round 2 on a new bed
    table = pd.read_csv(ws / "tables" / "adaptive.csv")
    assert set(table["round"]) == {1, 2} and (table["rule.max_points"] == 4).all()
    assert "adaptive: 2 of 2 rounds judged" in first.stdout
    again = campaign("run", str(sweep), "--workspace", str(ws), "-j", "2")
    assert again.returncode == 0 and len(json.loads((ws / "adaptive.json").read_text())["rounds"]) == 2
    status = campaign("status", str(sweep), "--workspace", str(ws))
    assert "round 2: 1 max points" in status.stdout and "every case has stopped" in status.stdout
