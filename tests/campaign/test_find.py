"""Finding runs (campaign/find.py): `campaign plan` shows every setting that varies, `--format csv` every
setting, and `campaign find --where` prints the matching impacts' folders with their state."""

from __future__ import annotations

import io

import pandas as pd
import pytest

from campaign import cli
from campaign.find import equal, parse_where, select, settings_frame, varying
from campaign.plan import make_plan
from campaign.spec import load_sweep
from campaign.workspace import Workspace

from ..conftest import SWEEPS


@pytest.fixture(scope="module")
def bond_plan():
    return make_plan(load_sweep(SWEEPS / "bond_scan.yaml"))


def test_the_plan_shows_the_bond_number_of_each_run(bond_plan, capsys):
    assert cli.main(["plan", str(SWEEPS / "bond_scan.yaml")]) == 0
    header = capsys.readouterr().out.splitlines()[1].split()
    assert header == ["case_id", "incident_velocity", "moisture", "repeat", "bed_id", "run_id",
                      "liquid.target_bond_number"]
    assert varying(settings_frame(bond_plan)) == ["liquid.target_bond_number"]


def test_the_csv_plan_has_every_setting_after_the_old_columns(bond_plan, capsys):
    assert cli.main(["plan", str(SWEEPS / "bond_scan.yaml"), "--format", "csv"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert list(frame.columns[:6]) == ["case_id", "incident_velocity", "moisture", "repeat", "bed_id", "run_id"]
    assert {"impact.incident_angle_deg", "liquid.target_bond_number", "grains.count"} <= set(frame.columns)
    assert len(frame) == len(bond_plan.impacts)


def test_find_prints_the_matching_folders_with_their_state(bond_plan, tmp_path, capsys):
    wanted = [r for r in bond_plan.impacts if r.moisture > 0 and r.incident_velocity == 5
              and r.settings.liquid.target_bond_number == 10]
    ws = Workspace(tmp_path / "ws")
    ws.impact_dir(wanted[0].id).mkdir(parents=True)
    ws.set_status(ws.impact_dir(wanted[0].id), state="done")
    assert cli.main(["find", str(SWEEPS / "bond_scan.yaml"), "--workspace", str(ws.root),
                     "--where", "liquid.target_bond_number=10", "impact.incident_velocity_m_s=5.0"]) == 0
    out = capsys.readouterr()
    lines = [line.split() for line in out.out.splitlines()]
    assert {folder for _, folder in lines} == {str(ws.impact_dir(r.id)) for r in wanted}
    assert dict((folder, state) for state, folder in lines)[str(ws.impact_dir(wanted[0].id))] == "done"
    assert {state for state, _ in lines} == {"done", "pending"}
    assert f"{len(wanted)} of {len(bond_plan.impacts)} impacts match" in out.err


def test_find_by_ids_and_repeat(bond_plan):
    frame = settings_frame(bond_plan)
    run = bond_plan.impacts[7]
    assert list(select(frame, [("run_id", run.id)]).run_id) == [run.id]
    assert set(select(frame, [("repeat", "1")]).repeat) == {1}
    assert set(select(frame, [("case_id", run.case_id)]).run_id) == {r.id for r in bond_plan.impacts
                                                                     if r.case_id == run.case_id}


def test_a_bad_key_exits_2_naming_it_and_what_is_allowed(capsys):
    assert cli.main(["find", str(SWEEPS / "bond_scan.yaml"), "--where", "target_bond_number=10"]) == 2
    err = capsys.readouterr().err
    assert "target_bond_number" in err and "liquid.target_bond_number?" in err and "run_id" in err
    assert cli.main(["find", str(SWEEPS / "bond_scan.yaml"), "--where", "repeat"]) == 2
    assert "expected key=value" in capsys.readouterr().err


def test_values_compare_as_numbers_where_both_are_numbers():
    assert equal(1, "1.0") and equal(0.03, "3e-2") and equal(5000, "5000") and not equal(1, "1.5")
    assert equal("drop", "drop") and not equal("drop", "Drop") and not equal("c6ae", "1")
    assert equal(True, "true") and not equal(True, "1") and equal(float("nan"), "null") and not equal(None, "0")
    with pytest.raises(Exception, match="allowed"):
        parse_where(["nope=1"], ["run_id"])
