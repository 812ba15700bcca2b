"""The SLURM executor on a real one-node cluster (`make slurm-up`; .ci/run brings it up and down).

The same runs as the local executor; a cancelled or over-time task is failed with that reason, never
done, and the next submission reruns only it; a campaign may start on one executor and finish on the
other.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from campaign.executors.slurm import SlurmScheduler
from campaign.spec import read_yaml

from .conftest import IN_CI, ROOT, SWEEPS, slurm_state, slurm_up, smoke_ladder_file

pytestmark = [pytest.mark.liggghts, pytest.mark.slurm]

COMPARED = ["case_id", "run_id", "e_r", "n_ej", "v_ej", "energy_ratio"]


@pytest.fixture(autouse=True)
def cluster():
    if not slurm_up(wait_s=180.0 if IN_CI else 0.0):
        if IN_CI:
            pytest.fail("CI=true but no SLURM cluster answers with a usable node within 180 s (.ci/run starts "
                        f"one with make slurm-up); sinfo says {slurm_state()!r}")
        pytest.skip("no SLURM cluster answers here (make slurm-up starts one)")


def campaign(*args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    env = {**os.environ, "CAMPAIGN_SLURM_POLL_S": "1"}
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True, text=True,
                          env=env, timeout=timeout)


def runs_csv(ws: Path) -> pd.DataFrame:
    return pd.read_csv(ws / "tables" / "runs.csv").sort_values("run_id").reset_index(drop=True)


def assert_same_runs(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert len(a) == len(b) and len(a) > 0
    pd.testing.assert_frame_equal(a[COMPARED], b[COMPARED])


@pytest.fixture(scope="module")
def local_smoke(tmp_path_factory):
    ws = tmp_path_factory.mktemp("local") / "ws"
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "-j", "2")
    assert result.returncode == 0, result.stderr
    return runs_csv(ws)


def test_smoke_through_slurm_gives_the_local_runs(tmp_path, local_smoke):
    ws = tmp_path / "ws"
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "--executor", "slurm",
                      "--submit", "--wait")
    assert result.returncode == 0, result.stderr
    assert "submitted impacts: job" in result.stdout and "6/6 done" in result.stderr
    assert_same_runs(runs_csv(ws), local_smoke)


def test_a_campaign_started_on_one_executor_finishes_on_the_other(tmp_path, local_smoke):
    ws = tmp_path / "ws"
    first = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "-j", "2")
    assert first.returncode == 0, first.stderr
    impacts = sorted((ws / "impacts").iterdir())
    for run_dir in impacts[:2]:  # undo half of the local campaign: SLURM finishes it
        (run_dir / "status.json").unlink()
    second = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "--executor", "slurm",
                      "--submit", "--wait")
    assert second.returncode == 0, second.stderr
    assert "1 job arrays for 2 unfinished runs" in second.stdout
    assert_same_runs(runs_csv(ws), local_smoke)
    for run_dir in impacts[2:]:  # and the other way round: the local executor finishes a SLURM campaign
        (run_dir / "status.json").unlink()
    third = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "-j", "2")
    assert third.returncode == 0, third.stderr
    assert_same_runs(runs_csv(ws), local_smoke)


def _slow_sweep(tmp_path: Path) -> Path:
    """Two dry impacts of many seconds each: one to cancel, one to run out of its time limit."""
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data.update(name="slow")
    data["liquid"]["moisture"] = 0
    data["impact"]["t_end_s"] = 12.0  # minutes of LIGGGHTS: well past the 1-minute limit
    data["output"] = {"full_dump_interval_s": 0.5, "motion_dump_interval_s": 0.01, "pair_dump_interval_s": None}
    path = tmp_path / "slow.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _statuses(ws: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in (ws / "impacts").glob("*/status.json")}


def _wait_running(ws: Path, n: int, timeout: float = 300) -> list[str]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        running = [k for k, v in _statuses(ws).items() if v.get("state") == "running"]
        if len(running) >= n:
            return running
        time.sleep(0.5)
    pytest.fail(f"fewer than {n} impacts ever ran at once")


def _jobs_of(ws: Path) -> dict[str, str]:
    """array task 'jobid_index' -> run id, from squeue and the ids files."""
    out = subprocess.run(["squeue", "-h", "-o", "%i %j"], capture_output=True, text=True).stdout
    ids = (ws / "slurm" / "impacts.ids").read_text().split()
    tasks = {}
    for line in out.splitlines():
        job, name = line.split()
        if name.endswith("impacts") and "_" in job and "[" not in job:
            tasks[job] = ids[int(job.split("_")[1])]
    return tasks


def test_cancelled_and_over_time_tasks_are_failed_and_only_they_are_resubmitted(tmp_path):
    sweep, ws = _slow_sweep(tmp_path), tmp_path / "ws"
    submit = campaign("run", str(sweep), "--workspace", str(ws), "--executor", "slurm", "--submit",
                      "--slurm-time", "00:01:00")
    assert submit.returncode == 0, submit.stderr
    _wait_running(ws, 2)
    tasks = _jobs_of(ws)
    assert len(tasks) == 2
    cancelled_task, cancelled = sorted(tasks.items())[0]
    SlurmScheduler().cancel([cancelled_task])  # scancel
    deadline = time.monotonic() + 240  # the other task runs out of its 1-minute limit
    while subprocess.run(["squeue", "-h"], capture_output=True, text=True).stdout.strip():
        assert time.monotonic() < deadline, "the over-time task was never stopped"
        time.sleep(2)
    states = _statuses(ws)
    assert all(v["state"] == "failed" and v["reason"] == "terminated" for v in states.values()), states
    assert "SIGTERM" in states[cancelled]["error"]
    status = campaign("status", str(sweep), "--workspace", str(ws))
    assert status.returncode == 1 and "failed: terminated (2)" in status.stdout
    again = campaign("run", str(sweep), "--workspace", str(ws), "--executor", "slurm")  # written, not submitted
    assert again.returncode == 0, again.stderr
    assert sorted((ws / "slurm" / "impacts.ids").read_text().split()) == sorted(states)
    assert not (ws / "slurm" / "beds_dry.ids").exists()  # the bed finished: not resubmitted


def test_a_convergence_study_runs_on_the_cluster(tmp_path):
    ladder = smoke_ladder_file(tmp_path)
    ws = tmp_path / "ws"
    result = campaign("converge", str(ladder), "--workspace", str(ws), "--executor", "slurm", "--submit", "--wait")
    assert result.returncode == 0, result.stderr
    assert "submitted impacts: job" in result.stdout and "| coarse |" in result.stdout  # tables after the jobs
    table = pd.read_csv(ws / "tables" / "convergence.csv")
    row = table.query("rung == 'coarse' and observable == 'e_r' and group == 'all'").iloc[0]
    assert row.reference == "fine" and row.n_pairs == 3 and row.cpu_s_per_impact > 0
    runs = pd.read_csv(ws / "tables" / "convergence_runs.csv")
    assert sorted(runs.rung) == ["coarse"] * 3 + ["fine"] * 3
