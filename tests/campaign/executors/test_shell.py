"""The shell scheduler (`--executor shell`): the same job arrays as SLURM's, run here by bash in their order.

Its scripts against golden files; with the real binary, sweeps/smoke.yaml through it gives the local
executor's runs, a campaign started locally is finished by it, and a failed bed does not stop the arrays
after it (as SLURM's afterany): the runs that need the bed are failed naming it.

Regenerate the golden scripts after a deliberate template change with
    CAMPAIGN_UPDATE_GOLDEN=1 .venv/bin/python -m pytest -q tests/campaign/executors/test_shell.py
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from campaign.cli import main
from campaign.executors.arrays import ARRAYS
from campaign.executors.registry import EXECUTORS, SCHEDULERS
from campaign.executors.shell import ShellScheduler

from ...conftest import ROOT, SWEEPS, statuses

SMOKE = SWEEPS / "smoke.yaml"
GOLDEN = ROOT / "tests" / "fixtures" / "shell"
UPDATE = os.environ.get("CAMPAIGN_UPDATE_GOLDEN") == "1"
COMPARED = ["case_id", "run_id", "e_r", "n_ej", "v_ej", "energy_ratio"]


def campaign(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=900, env=env)


def shell_run(ws: Path, *extra: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return campaign("run", str(SMOKE), "--workspace", str(ws), "--executor", "shell", *extra, env=env)


def runs_csv(ws: Path) -> pd.DataFrame:
    return pd.read_csv(ws / "tables" / "runs.csv").sort_values("run_id").reset_index(drop=True)


def assert_same_runs(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert len(a) == len(b) and len(a) > 0
    pd.testing.assert_frame_equal(a[COMPARED], b[COMPARED])


def test_shell_is_a_registered_executor_beside_slurm():
    assert EXECUTORS == ["local", "slurm", "shell"] and SCHEDULERS["shell"] is ShellScheduler


def test_scripts_match_golden_files(tmp_path, capsys):
    ws = tmp_path / "ws"
    assert main(["run", str(SMOKE), "--workspace", str(ws), "--executor", "shell", "-j", "2"]) == 0
    names = [f"{a}.sh" for a in ARRAYS] + ["submit.sh"]
    for name in names:
        text = (ws / "shell" / name).read_text().replace(str(ws), "<WORKSPACE>").replace(sys.executable, "<PYTHON>")
        if UPDATE:
            GOLDEN.mkdir(parents=True, exist_ok=True)
            (GOLDEN / name).write_text(text)
        assert text == (GOLDEN / name).read_text(), f"{name} differs from tests/fixtures/shell/{name}"
        subprocess.run(["bash", "-n", str(ws / "shell" / name)], check=True)
    out = capsys.readouterr().out
    assert "shell: 3 job arrays for 6 unfinished runs" in out and f"bash {ws}/shell/submit.sh" in out
    # the same task as a SLURM array's, but for the variable that holds the task's index
    slurm = (ROOT / "tests" / "fixtures" / "slurm" / "impacts.sh").read_text()
    task = (GOLDEN / "impacts.sh").read_text()
    assert task[task.index("set -euo"):] == slurm[slurm.index("set -euo"):].replace("SLURM_ARRAY_", "CAMPAIGN_").replace("/slurm/", "/shell/")


@pytest.mark.parametrize("args, message", [
    (["--executor", "shell", "--slurm-time", "01:00:00"], "--slurm-time needs --executor slurm"),
    (["--submit"], "--submit needs a scheduler: --executor slurm or shell"),
    (["--executor", "shell", "--wait"], "--wait follows submitted jobs: it needs --submit"),
    (["--executor", "pbs"], "invalid choice: 'pbs'"),
])
def test_misplaced_flags_are_refused_before_anything_is_written(tmp_path, args, message):
    result = campaign("run", str(SMOKE), "--workspace", str(tmp_path / "ws"), *args)
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert not (tmp_path / "ws").exists()


def test_tasks_of_an_array_never_run_alone_before_their_bed(tmp_path):
    """A task of the impacts array run by hand before its bed: refused, exit 1, naming the bed."""
    ws = tmp_path / "ws"
    assert shell_run(ws).returncode == 0
    env = {**os.environ, "CAMPAIGN_TASK_ID": "0", "CAMPAIGN_JOB_ID": "1"}
    task = subprocess.run(["bash", str(ws / "shell" / "impacts.sh")], capture_output=True, text=True, env=env,
                          timeout=300)
    assert task.returncode == 1 and "needs bed" in task.stderr and "which is not done (pending)" in task.stderr


@pytest.mark.liggghts
def test_smoke_through_the_shell_scheduler_gives_the_local_runs(tmp_path, smoke_campaign):
    ws = tmp_path / "ws"
    result = shell_run(ws, "--submit", "--wait", "-j", "2")
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert "submitted impacts: job" in result.stdout and "impacts: 4 task(s) done" in result.stdout
    assert "shell: 6/6 done" in result.stderr
    assert sorted(p.name for p in (ws / "shell" / "logs").iterdir())[0].startswith("beds_dry_")
    assert_same_runs(runs_csv(ws), runs_csv(smoke_campaign[0]))


@pytest.mark.liggghts
def test_a_campaign_started_locally_is_finished_by_the_shell_scheduler(tmp_path, smoke_campaign):
    ws = tmp_path / "ws"
    shutil.copytree(smoke_campaign[0], ws, symlinks=True)
    impacts = sorted((ws / "impacts").iterdir())
    for run_dir in impacts[:2]:
        (run_dir / "status.json").unlink()
    submitted = shell_run(ws, "--submit")  # without --wait: the tables are the next command's
    assert submitted.returncode == 0, submitted.stderr
    assert "1 job arrays for 2 unfinished runs" in submitted.stdout
    assert "campaign report" in submitted.stdout
    assert all(s["state"] == "done" for s in statuses(ws, "impacts").values())
    report = campaign("report", str(SMOKE), "--workspace", str(ws), "--tables-only")
    assert report.returncode == 0, report.stderr
    assert_same_runs(runs_csv(ws), runs_csv(smoke_campaign[0]))


@pytest.mark.liggghts
def test_a_failed_bed_fails_the_runs_that_need_it_and_stops_no_array(tmp_path):
    """LIGGGHTS fails every deck here (its -h still answers): the dry bed fails, and the wet bed and the
    impacts, run after it as afterany runs them, are failed naming it; the campaign exits 1."""
    fake = tmp_path / "liggghts"
    fake.write_text(f'#!/bin/bash\ncase " $* " in *" -h "*) exec {shutil.which("liggghts")} "$@";; esac\n'
                    'echo "ERROR: fake failure (test)"\nexit 1\n')
    fake.chmod(0o755)
    ws = tmp_path / "ws"
    result = shell_run(ws, "--submit", "--wait", env={**os.environ, "CAMPAIGN_LIGGGHTS": str(fake)})
    assert result.returncode == 1, result.stdout[-2000:] + result.stderr[-2000:]
    assert "impacts: some of its 4 task(s) failed" in result.stdout
    beds, impacts = statuses(ws, "beds"), statuses(ws, "impacts")
    dry = next(k for k, v in beds.items() if v.get("reason") != "dependency_failed")
    assert beds[dry]["state"] == "failed" and len(impacts) == 4
    for status in [*impacts.values(), *(v for k, v in beds.items() if k != dry)]:
        assert status["state"] == "failed" and status["reason"] == "dependency_failed", status
        assert status["error"].startswith("bed ") and " failed: " in status["error"]
    assert json.loads((ws / "sweep.json").read_text())["name"] == "smoke"
