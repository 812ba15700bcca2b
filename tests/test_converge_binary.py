"""`campaign converge` on the real binary, end to end on the smoke scene: two time-step rungs on the same
bed and impact points give the convergence tables, the Markdown table and the figure, paired by impact."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest

from analysis.convergence_summary import speedup_text

from .conftest import ROOT, smoke_ladder_file

pytestmark = pytest.mark.liggghts


def test_a_two_rung_ladder_runs_pairs_and_draws(tmp_path):
    path = smoke_ladder_file(tmp_path)
    ws = tmp_path / "ws"
    run = subprocess.run([sys.executable, "-m", "campaign.cli", "converge", str(path), "--workspace", str(ws),
                          "-j", "2"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    table = pd.read_csv(ws / "tables" / "convergence.csv")
    row = table[(table.rung == "coarse") & (table.observable == "e_r") & (table.group == "all")].iloc[0]
    assert row.reference == "fine" and row.n_pairs == 3
    assert row.diff_ci95_low <= row.diff_mean <= row.diff_ci95_high
    assert row.cpu_s_per_impact > 0 and row.reference_cpu_s_per_impact > 0 and row.bed_cpu_s > 0  # costs recorded
    own = table[(table.rung == "fine") & (table.observable == "e_r") & (table.group == "all")].iloc[0]
    assert own.diff_mean == 0
    assert (ws / "figures" / "convergence.png").stat().st_size > 10_000
    md = (ws / "tables" / "convergence.md").read_text()
    assert "| coarse |" in md and md.rstrip().endswith("the interval excludes zero.")  # the marks explained
    assert set(table.verdict) <= {"within", "too wide", "biased", "no interval"}
    summary = (ws / "tables" / "convergence_summary.md").read_text()  # the README's short table
    assert "| all | fine (reference, n = 3" not in summary and "| pooled | fine (reference, n = 3" in summary
    assert "| pooled | coarse | " in summary and f"| {speedup_text(row.speedup_cpu)} |" in summary
    # a second call with --no-run rebuilds the same table without running anything
    again = subprocess.run([sys.executable, "-m", "campaign.cli", "converge", str(path), "--workspace", str(ws),
                            "--no-run"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    pd.testing.assert_frame_equal(pd.read_csv(ws / "tables" / "convergence.csv"), table)
    # another workspace (another machine) imports the finished impacts: it runs only what they lack
    runs = pd.read_csv(ws / "tables" / "convergence_runs.csv")
    assert len(runs) == 6 and set(runs.source) == {"workspace"} and runs.ran_on.nunique() == 1
    fine_only = tmp_path / "fine.csv"
    runs[runs.rung == "fine"].to_csv(fine_only, index=False)
    other = tmp_path / "other"
    moved = subprocess.run([sys.executable, "-m", "campaign.cli", "converge", str(path), "--workspace", str(other),
                            "-j", "2", "--import", str(fine_only)], cwd=ROOT, capture_output=True, text=True,
                           timeout=600)
    assert moved.returncode == 0, moved.stderr
    assert "3 finished impacts imported" in moved.stderr and "running 2 of 2 rungs, 3 impacts" in moved.stderr
    assert sorted(p.parent.name for p in (other / "impacts").glob("*/status.json")) == \
        sorted(runs[runs.rung == "coarse"].run_id)  # the fine rung's impacts were not run again
    table_moved = pd.read_csv(other / "tables" / "convergence.csv")
    same = ["rung", "observable", "group", "n_pairs", "diff_mean", "diff_half_width", "reference_mean"]
    pd.testing.assert_frame_equal(table_moved[same], table[same])
    # `campaign report` of the study keeps every rung in its tables and tests the paper on the faithful one
    report = subprocess.run([sys.executable, "-m", "campaign.cli", "report", str(path), "--workspace", str(ws),
                             "--tables-only"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert report.returncode == 0, report.stderr
    assert len(pd.read_csv(ws / "tables" / "runs.csv")) == 6 and "faithful rung 'fine' alone" in report.stderr
    claims = pd.read_csv(ws / "tables" / "claims.csv")
    assert claims.n.max() == 3  # the 3 fine impacts, not the 6 of both rungs
