"""Faults on the real binary: signals, two campaigns at once, damaged files, a full or read-only disk.

After each fault a second `campaign run` must give the runs.csv of an uninterrupted campaign on every
column but the costs (wall, CPU, memory), and no fault may leave a run claimed as done that is not.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from analysis.tables import COST_COLUMNS
from campaign.spec import read_yaml

from .conftest import ROOT, SWEEPS, statuses
from .signalling import impacts_done, signal_while_an_impact_runs, wait_for_an_impact_liggghts

pytestmark = pytest.mark.liggghts

TIMING = set(COST_COLUMNS) | {"cost.loop_time_s"}


def campaign(*args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=600, **kw)


@pytest.fixture(scope="module")
def slow_sweep(tmp_path_factory) -> Path:
    """Smoke with longer impacts (about a second of LIGGGHTS each), so a signal finds them running."""
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["impact"].update(repeats=2, t_end_s=0.1)
    path = tmp_path_factory.mktemp("sweep") / "slow.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def reference_ws(slow_sweep, tmp_path_factory) -> Path:
    """The slow sweep run once, uninterrupted: the reference every fault is compared with. Tests only read it."""
    ws = tmp_path_factory.mktemp("ref") / "ws"
    result = campaign("run", str(slow_sweep), "--workspace", str(ws), "-j", "2")
    assert result.returncode == 0, result.stderr
    return ws


@pytest.fixture(scope="module")
def reference(reference_ws) -> pd.DataFrame:
    return runs_of(reference_ws)


def runs_of(ws: Path) -> pd.DataFrame:
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    keep = [c for c in runs.columns if c not in TIMING]
    return runs[keep].sort_values("run_id").reset_index(drop=True)


def assert_as_uninterrupted(ws: Path, reference: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(runs_of(ws), reference)


def start(sweep: Path, ws: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "campaign.cli", "run", str(sweep), "--workspace", str(ws), "-j", "2"],
                            cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGHUP], ids=["SIGKILL", "SIGTERM", "SIGHUP"])
def test_a_signalled_campaign_resumes_to_the_uninterrupted_tables(tmp_path, slow_sweep, reference, sig):
    ws = tmp_path / "ws"
    proc = start(slow_sweep, ws)
    signal_while_an_impact_runs(proc, ws, sig)
    _, err = proc.communicate(timeout=120)
    if sig != signal.SIGKILL:
        assert proc.returncode == 130 and "interrupted" in err, err
    assert impacts_done(ws) < 8  # stopped before its end: 2 speeds x dry/wet x 2 repeats
    resumed = campaign("run", str(slow_sweep), "--workspace", str(ws), "-j", "2")
    assert resumed.returncode == 0, resumed.stderr
    assert_as_uninterrupted(ws, reference)


def test_a_second_campaign_on_the_same_workspace_is_refused(tmp_path, slow_sweep, reference):
    ws = tmp_path / "ws"
    first = start(slow_sweep, ws)
    wait_for_an_impact_liggghts(first, ws)
    second = campaign("run", str(slow_sweep), "--workspace", str(ws))
    assert second.returncode == 3 and "another campaign process is using this workspace" in second.stderr
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    assert_as_uninterrupted(ws, reference)


@pytest.fixture
def finished(tmp_path, reference_ws) -> Path:
    """A finished campaign of the slow sweep for one test to damage: a copy of the reference workspace
    (relative links kept), so each test has its own without running the campaign again."""
    ws = tmp_path / "ws"
    shutil.copytree(reference_ws, ws, symlinks=True)
    return ws


def test_a_corrupt_status_file_means_not_done_and_the_run_is_redone(finished, slow_sweep, reference):
    victim = sorted((finished / "impacts").iterdir())[0]
    (victim / "status.json").write_text('{"state": "do')
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert "pending" in status.stdout
    again = campaign("run", str(slow_sweep), "--workspace", str(finished))
    assert again.returncode == 0, again.stderr
    assert json.loads((victim / "status.json").read_text())["state"] == "done"
    assert_as_uninterrupted(finished, reference)


def _cut_at_half(path: Path) -> None:
    lines = path.read_text().splitlines(keepends=True)
    starts = [i for i, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP")]
    path.write_text("".join(lines[:starts[len(starts) // 2]]))


DAMAGE = {
    "motion cut at a snapshot boundary": lambda d: _cut_at_half(d / "dump.motion"),
    "full cut at a snapshot boundary": lambda d: _cut_at_half(d / "dump.full"),
    "motion cut mid-line": lambda d: (d / "dump.motion").write_bytes((d / "dump.motion").read_bytes()[:-37]),
    "motion deleted": lambda d: (d / "dump.motion").unlink(),
}


@pytest.mark.parametrize("damage", list(DAMAGE), ids=list(DAMAGE))
def test_damaged_dumps_are_reported_left_out_and_redone(finished, slow_sweep, reference, damage):
    victim = sorted((finished / "impacts").iterdir())[1]
    DAMAGE[damage](victim)
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert status.returncode == 1 and "damaged" in status.stdout and victim.name in status.stdout
    report = campaign("report", str(slow_sweep), "--workspace", str(finished), "--tables-only")
    assert report.returncode == 1 and "damaged outputs" in report.stderr
    assert victim.name not in set(pd.read_csv(finished / "tables" / "runs.csv").run_id)
    again = campaign("run", str(slow_sweep), "--workspace", str(finished))
    assert again.returncode == 0, again.stderr
    assert_as_uninterrupted(finished, reference)


@pytest.fixture
def small_disk(tmp_path):
    mount = tmp_path / "disk"
    mount.mkdir()
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=600k", "tmpfs", str(mount)], capture_output=True)
    if ok.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here ({ok.stderr.decode().strip()}); needs root")
    yield mount
    subprocess.run(["umount", "-l", str(mount)], capture_output=True)


def test_a_full_disk_stops_the_campaign_cleanly(small_disk, slow_sweep):
    ws = small_disk / "ws"
    result = campaign("run", str(slow_sweep), "--workspace", str(ws), "-j", "1")
    assert result.returncode == 3, result.stderr
    assert "no space left" in result.stderr and "Traceback" not in result.stderr
    for name, st in statuses(ws).items():
        assert st["state"] != "done" or (ws / "beds" / name / "bed.restart").exists() or \
            (ws / "impacts" / name / "splash.json").exists(), name


def test_a_read_only_or_file_workspace_is_refused_up_front(small_disk, slow_sweep, tmp_path):
    subprocess.run(["mount", "-o", "remount,ro", str(small_disk)], check=True)
    ro = campaign("run", str(slow_sweep), "--workspace", str(small_disk / "ws"))
    assert ro.returncode == 3 and "cannot write into the workspace" in ro.stderr and "Traceback" not in ro.stderr
    a_file = tmp_path / "file"
    a_file.write_text("x")
    for ws in (a_file, a_file / "below"):
        bad = campaign("run", str(slow_sweep), "--workspace", str(ws))
        assert bad.returncode == 3 and "Traceback" not in bad.stderr, bad.stderr
        assert "is a file" in bad.stderr or "a file stands where a folder must be" in bad.stderr


def test_a_binary_that_is_not_liggghts_is_refused_before_anything_runs(tmp_path, slow_sweep):
    result = campaign("run", str(slow_sweep), "--workspace", str(tmp_path / "ws"),
                      env={**os.environ, "CAMPAIGN_LIGGGHTS": shutil.which("false")})
    assert result.returncode == 3 and "is not a LIGGGHTS binary" in result.stderr
    assert not (tmp_path / "ws").exists()
