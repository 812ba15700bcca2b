"""benchmarks/record.py on a constructed workspace: the critical path, the idle core-seconds, the beds'
cost per method, a bed from the store, the projection and the throughput, from hand-written records."""

from __future__ import annotations

import json
from datetime import UTC, datetime, timedelta
from pathlib import Path

import pandas as pd
import pytest

from benchmarks import record
from campaign.plan import make_plan
from campaign.spec import load_sweep
from tests.conftest import SWEEPS

START = datetime(2026, 12, 24, 10, 0, 0, tzinfo=UTC)


def _write(root: Path, kind: str, run_id: str, needs: str | None, end_s: float, wall_s: float, cpu_s: float,
           moisture: float = 0.0, preparation: str | None = None, from_store: bool = False) -> None:
    folder = root / ("beds" if kind == "bed" else "impacts") / run_id
    folder.mkdir(parents=True)
    point = {"liquid": {"moisture": moisture}, "bed": {} if preparation is None else {"preparation": preparation}}
    sp = {"kind": kind, "id": run_id, "point": point,
          **({"parent_bed_id": needs} if kind == "bed" else {"bed_id": needs})}
    ended = (START + timedelta(seconds=end_s)).isoformat(timespec="seconds")
    st = {"state": "done", "finished": ended, "wall_time_s": wall_s, "cpu_time_s": cpu_s,
          "cost": {"integrated_particle_steps": 1e6 * cpu_s, "particle_steps": 2e6 * cpu_s}}
    if from_store:
        st["from_store"] = {"taken": ended, "take_wall_s": 0.5}
    (folder / "statepoint.json").write_text(json.dumps(sp))
    (folder / "status.json").write_text(json.dumps(st))


@pytest.fixture
def workspace(tmp_path):
    """-j 2, 100 s: a drop (40 s) -> wet (10 s) -> two impacts (20, 30 s); a second drop taken from the
    store (0.5 s) with one impact (25 s); and a bed of an earlier campaign, outside this one's time."""
    root = tmp_path / "ws"
    _write(root, "bed", "drop", None, 40, 40, 38)
    _write(root, "bed", "wet", "drop", 50, 10, 9, moisture=0.03)
    _write(root, "impact", "i1", "wet", 70, 20, 20)
    _write(root, "impact", "i2", "wet", 80, 30, 30)
    _write(root, "bed", "stored", None, 1, 60, 60, preparation="deposit", from_store=True)
    _write(root, "impact", "i3", "stored", 26, 25, 25)
    _write(root, "bed", "old", None, -3600, 50, 50)
    pd.DataFrame([{"started_utc": START.strftime("%Y-%m-%dT%H:%M:%SZ"), "wall_s": 100.0, "jobs": 2,
                   "ended": "finished"}]).to_csv(root / "history.csv", index=False)
    return root


def test_critical_path_and_idle_core_seconds_come_from_this_campaigns_records(workspace):
    report = record.campaign_report(workspace)
    assert report["runs"] == 6  # the earlier campaign's bed is left out
    assert report["critical_path_s"] == pytest.approx(80.0)
    assert [s["id"] for s in report["critical_path"]] == ["drop", "wet", "i2"]
    # 2 x 100 s - (40 + 10 + 20 + 30 + 0.5 + 25) s
    assert report["idle_core_s"] == pytest.approx(74.5)
    assert (report["beds_settled"], report["beds_from_store"]) == (2, 1)
    assert report["bed_cpu_share"] == pytest.approx(47 / 122)


def test_bed_costs_per_method_leave_out_the_beds_taken_from_the_store(workspace):
    rows = record.preparation_costs(record.in_campaign(record.read_records(workspace),
                                                       record.last_campaign(workspace)))
    assert [(r["method"], r["work"], r["n"], r["mean"]) for r in rows] == [("drop", "drop", 1, 38.0),
                                                                          ("drop", "wet", 1, 9.0)]


def test_without_history_every_finished_run_counts(workspace):
    (workspace / "history.csv").unlink()
    report = record.campaign_report(workspace)
    assert report["runs"] == 7 and not report["from_history"] and report["jobs"] == 1


def test_the_throughput_is_set_against_the_binarys(workspace, tmp_path):
    bench = tmp_path / "latest.json"
    bench.write_text(json.dumps({"particle_steps_per_s": 4e6}))
    tp = record.campaign_report(workspace, bench)["throughput"]
    assert tp["impacts"] == 3 and tp["integrated_fraction_of_binary"] == pytest.approx(0.25)
    assert record.campaign_report(workspace)["throughput"].get("integrated_fraction_of_binary") is None


def test_the_projection_plays_the_workspaces_sweep_through_both_orders(workspace):
    sweep = load_sweep(SWEEPS / "smoke.yaml")
    (workspace / "sweep.json").write_text(json.dumps(sweep.model_dump()))
    seconds = {"drop": 40.0, "relax": 20.0, "wet": 10.0, "impact": 5.0}
    proj = record.projection(workspace, seconds, 2)
    plan = make_plan(sweep)
    assert proj["runs"] == len(plan.beds) + len(plan.impacts) == 6
    # smoke: a drop, its wetting; two impacts each: 40, then the wet bed beside two dry impacts, then two wet
    assert proj["longest_first"]["makespan_s"] == pytest.approx(55.0)
    assert proj["beds_from_store"]["makespan_s"] == pytest.approx(10.0)
    assert proj["longest_first"]["makespan_s"] <= proj["order_before"]["makespan_s"]


def test_an_interrupted_campaign_is_read_from_its_history_row_too(workspace):
    history = pd.read_csv(workspace / "history.csv").assign(ended="interrupted")
    history.to_csv(workspace / "history.csv", index=False)
    report = record.campaign_report(workspace)
    assert report["ended"] == "interrupted" and report["runs"] == 6 and report["jobs"] == 2
