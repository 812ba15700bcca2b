"""The command line without the binary: what a user sees when LIGGGHTS is missing or the arguments are wrong."""

from __future__ import annotations

import os
import subprocess
import sys

from ..conftest import ROOT, SWEEPS


def campaign(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, env={**os.environ, **(env or {})}, timeout=300)


def test_missing_binary_says_how_to_install(tmp_path):
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "ws"),
                      env={"CAMPAIGN_LIGGGHTS": "no-such-liggghts"})
    assert result.returncode == 3
    assert "apt-get install -y --no-install-recommends liggghts" in result.stderr
    assert not (tmp_path / "ws").exists()


def test_dry_run_says_whether_the_binary_is_there(tmp_path):
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "ws"), "--dry-run",
                      env={"CAMPAIGN_LIGGGHTS": "no-such-liggghts"})
    assert result.returncode == 0
    assert "LIGGGHTS: LIGGGHTS binary 'no-such-liggghts' not found" in result.stdout
    assert "a real run would stop here" in result.stdout


def test_report_time_and_case_are_checked(tmp_path):
    for bad in ("-5", "nan", "soon"):
        result = campaign("report", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "ws"), "--time", bad)
        assert result.returncode == 2 and "--time" in result.stderr and "Traceback" not in result.stderr
    result = campaign("report", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "ws"), "--case", "nope")
    assert result.returncode == 2 and "--case nope: no impact or case" in result.stderr
    assert not (tmp_path / "ws" / "tables").exists()


def test_plan_into_a_closed_pipe_ends_quietly():
    result = subprocess.run(f"{sys.executable} -m campaign.cli plan {SWEEPS / 'dun2022.yaml'} --format csv | head -1",
                            shell=True, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert result.stdout.startswith("case_id,") and "BrokenPipeError" not in result.stderr


def test_wait_needs_submit_and_slurm_flags_need_slurm(tmp_path):
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "ws"), "--executor", "slurm",
                      "--wait")
    assert result.returncode == 2 and "--wait follows submitted jobs: it needs --submit" in result.stderr
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "ws"), "--slurm-throttle", "4")
    assert result.returncode == 2 and "--slurm-throttle needs --executor slurm" in result.stderr


def test_report_on_a_missing_workspace_is_refused_and_creates_nothing(tmp_path):
    result = campaign("report", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "typo"))
    assert result.returncode == 2 and "no workspace there" in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "typo").exists()
