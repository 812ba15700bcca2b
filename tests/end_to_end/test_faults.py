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

from ..conftest import ROOT, SWEEPS, statuses
from ..signalling import impacts_done, signal_while_an_impact_runs, wait_for_an_impact_liggghts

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


@pytest.mark.liggghts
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


@pytest.mark.liggghts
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


@pytest.mark.liggghts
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


@pytest.mark.liggghts
@pytest.mark.parametrize("damage", list(DAMAGE), ids=list(DAMAGE))
def test_damaged_dumps_are_reported_left_out_and_redone(finished, slow_sweep, reference, damage):
    victim = sorted((finished / "impacts").iterdir())[1]
    DAMAGE[damage](victim)
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert status.returncode == 1 and "damaged" in status.stdout and victim.name in status.stdout
    report = campaign("report", str(slow_sweep), "--workspace", str(finished), "--tables-only")
    assert report.returncode == 1 and "left out of the tables" in report.stderr and victim.name in report.stderr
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


@pytest.mark.liggghts
def test_a_full_disk_stops_the_campaign_cleanly(small_disk, slow_sweep):
    ws = small_disk / "ws"
    result = campaign("run", str(slow_sweep), "--workspace", str(ws), "-j", "1")
    assert result.returncode == 3, result.stderr
    assert "no space left" in result.stderr and "Traceback" not in result.stderr
    for name, st in statuses(ws).items():
        assert st["state"] != "done" or (ws / "beds" / name / "bed.restart").exists() or \
            (ws / "impacts" / name / "splash.json").exists(), name


@pytest.mark.liggghts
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


@pytest.mark.liggghts
def test_a_binary_that_is_not_liggghts_is_refused_before_anything_runs(tmp_path, slow_sweep):
    result = campaign("run", str(slow_sweep), "--workspace", str(tmp_path / "ws"),
                      env={**os.environ, "CAMPAIGN_LIGGGHTS": shutil.which("false")})
    assert result.returncode == 3 and "is not a LIGGGHTS binary" in result.stderr
    assert not (tmp_path / "ws").exists()


# ------------------------------------------------- a workspace edited or damaged: never a wrong table, exit 0
# Each case below gave a wrong or short table with exit 0 before campaign/integrity.py: the run must be
# shown damaged by `status` (exit 1), left out of `report`'s tables with its id and the reason (exit 1),
# and made again by `run`, after which the tables are those of an uninterrupted campaign.

def _edit_json(path: Path, change) -> None:
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


def _set_point(sp: dict) -> None:
    sp["point"]["impact"]["incident_velocity_m_s"] = 9.0
    sp["point"]["liquid"]["moisture"] = 0.02


def _same_size_edit(path: Path) -> None:
    """One digit of the last snapshot changed: the file keeps its size."""
    data = bytearray(path.read_bytes())
    at = data.rindex(b"0.0") + 2
    data[at:at + 1] = b"7" if data[at:at + 1] != b"7" else b"3"
    path.write_bytes(bytes(data))


EDITS = {
    "statepoint's V_in and w edited": ("V_in is 9.0", lambda d: _edit_json(d / "statepoint.json", _set_point)),
    "statepoint's identity deleted": ("no readable identity",
                                      lambda d: _edit_json(d / "statepoint.json", lambda sp: sp.pop("identity"))),
    "statepoint's case_id deleted": ("case_id is None",
                                     lambda d: _edit_json(d / "statepoint.json", lambda sp: sp.pop("case_id"))),
    "statepoint's numerics edited": ("statepoint.json changed", lambda d: _edit_json(
        d / "statepoint.json", lambda sp: sp["numerics"].update(timestep_s=1.0))),
    "statepoint deleted": ("statepoint.json is missing", lambda d: (d / "statepoint.json").unlink()),
    "statepoint unreadable": ("statepoint.json is missing or unreadable",
                              lambda d: (d / "statepoint.json").write_text('{"kind": "imp')),
    "status without outputs, dumps gone": ("records no outputs", lambda d: (
        [p.unlink() for p in d.glob("dump.*")], (d / "status.json").write_text('{"state": "done"}'))),
    "dump edited, same size": ("same size, other content", lambda d: _same_size_edit(d / "dump.full")),
}


@pytest.mark.liggghts
@pytest.mark.parametrize("edit", list(EDITS), ids=list(EDITS))
def test_an_edited_or_damaged_run_is_shown_left_out_and_redone(finished, slow_sweep, reference, edit):
    needle, apply = EDITS[edit]
    victim = sorted((finished / "impacts").iterdir())[1]
    apply(victim)
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert status.returncode == 1 and "damaged" in status.stdout and victim.name in status.stdout, status.stdout
    assert needle.replace("V_in is", "incident_velocity_m_s is") in status.stdout, status.stdout
    report = campaign("report", str(slow_sweep), "--workspace", str(finished), "--tables-only")
    assert report.returncode == 1 and "Traceback" not in report.stderr, report.stderr
    assert "left out of the tables" in report.stderr and victim.name in report.stderr
    runs = pd.read_csv(finished / "tables" / "runs.csv")
    assert victim.name not in set(runs.run_id) and len(runs) == len(reference) - 1
    assert set(zip(runs.incident_velocity, runs.moisture)) <= set(zip(reference.incident_velocity, reference.moisture))
    again = campaign("run", str(slow_sweep), "--workspace", str(finished))
    assert again.returncode == 0, again.stderr
    assert_as_uninterrupted(finished, reference)


@pytest.mark.liggghts
def test_a_folder_holding_another_run_is_damaged_and_redone(finished, slow_sweep, reference):
    first, second = sorted((finished / "impacts").iterdir())[:2]
    shutil.rmtree(second)
    shutil.copytree(first, second, symlinks=True)
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert status.returncode == 1 and f"of impact {first.name}, not of impact {second.name}" in status.stdout
    report = campaign("report", str(slow_sweep), "--workspace", str(finished), "--tables-only")
    assert report.returncode == 1 and second.name in report.stderr
    assert campaign("run", str(slow_sweep), "--workspace", str(finished)).returncode == 0
    assert_as_uninterrupted(finished, reference)


@pytest.mark.liggghts
def test_an_edited_splash_is_left_out_then_analysed_again(finished, slow_sweep, reference):
    victim = sorted((finished / "impacts").iterdir())[2]
    _edit_json(victim / "splash.json", lambda s: s.update(e_r=0.999, n_ej=999))
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert status.returncode == 0 and "no trustworthy splash.json" in status.stdout  # the dumps are whole
    tables_only = campaign("report", str(slow_sweep), "--workspace", str(finished), "--tables-only")
    assert tables_only.returncode == 1 and victim.name in tables_only.stderr
    assert 999 not in set(pd.read_csv(finished / "tables" / "runs.csv").n_ej)
    report = campaign("report", str(slow_sweep), "--workspace", str(finished))
    assert report.returncode == 0, report.stderr
    assert_as_uninterrupted(finished, reference)


def _size_only_records(run_dir: Path) -> None:
    """status.json as an earlier version wrote it: outputs by size, no checksum of splash.json."""
    def legacy(st: dict) -> None:
        st["outputs"] = {k: v["bytes"] for k, v in st["outputs"].items() if k != "statepoint.json"}
        st.pop("splash")
    _edit_json(run_dir / "status.json", legacy)


@pytest.mark.liggghts
def test_a_failed_re_analysis_keeps_the_splash_and_marks_the_run_damaged(finished, slow_sweep, reference):
    victim = sorted((finished / "impacts").iterdir())[1]
    _size_only_records(victim)  # a size-only record cannot see this edit: the re-analysis reads it
    data = (victim / "dump.full").read_text()
    (victim / "dump.full").write_text(data.replace("ITEM: ATOMS", "ITEM: ATOMZ", 1))
    splash = (victim / "splash.json").read_bytes()
    report = campaign("report", str(slow_sweep), "--workspace", str(finished), "--reanalyse-all")
    assert report.returncode == 1 and "Traceback" not in report.stderr, report.stderr
    assert f"could not re-analyse {victim.name}" in report.stderr and "left out of the tables" in report.stderr
    assert (victim / "splash.json").read_bytes() == splash
    assert victim.name not in set(pd.read_csv(finished / "tables" / "runs.csv").run_id)
    status = campaign("status", str(slow_sweep), "--workspace", str(finished))
    assert status.returncode == 1 and "re-analysis failed" in status.stdout
    assert campaign("run", str(slow_sweep), "--workspace", str(finished)).returncode == 0
    assert_as_uninterrupted(finished, reference)


@pytest.mark.liggghts
def test_legacy_size_only_records_are_still_checked_and_upgraded(finished, slow_sweep, reference):
    victim = sorted((finished / "impacts").iterdir())[3]
    _size_only_records(victim)
    assert campaign("status", str(slow_sweep), "--workspace", str(finished)).returncode == 0
    report = campaign("report", str(slow_sweep), "--workspace", str(finished))
    assert report.returncode == 0, report.stderr
    assert "sha256" in json.loads((victim / "status.json").read_text())["splash"]
    assert_as_uninterrupted(finished, reference)


@pytest.fixture
def roomy_disk(tmp_path, reference_ws):
    """A tmpfs that holds a finished slow-sweep workspace twice over, to be filled up by the test."""
    mount = tmp_path / "disk"
    mount.mkdir()
    size_kb = 2 * sum(p.stat().st_size for p in reference_ws.rglob("*") if p.is_file()) // 1024 + 8192
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_kb}k", "tmpfs", str(mount)], capture_output=True)
    if ok.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({ok.stderr.decode().strip()}); needs root")
    yield mount
    subprocess.run(["umount", "-l", str(mount)], capture_output=True)


def _fill(mount: Path, leave_kb: int) -> None:
    free_kb = shutil.disk_usage(mount).free // 1024
    (mount / "filler").write_bytes(b"\0" * max(free_kb - leave_kb, 0) * 1024)


@pytest.mark.liggghts
def test_a_full_disk_during_report_keeps_every_splash_and_table(roomy_disk, reference_ws, slow_sweep):
    ws = roomy_disk / "ws"
    shutil.copytree(reference_ws, ws, symlinks=True)
    ok = campaign("report", str(slow_sweep), "--workspace", str(ws), "--tables-only")
    assert ok.returncode == 0, ok.stderr
    before = {p.name: p.read_bytes() for p in (ws / "tables").iterdir()}
    splashes = {p.parent.name: p.read_bytes() for p in ws.glob("impacts/*/splash.json")}
    _fill(roomy_disk, leave_kb=40)
    full = campaign("report", str(slow_sweep), "--workspace", str(ws), "--reanalyse-all")
    assert full.returncode == 3 and "no space left" in full.stderr and "Traceback" not in full.stderr, full.stderr
    assert {p.parent.name: p.read_bytes() for p in ws.glob("impacts/*/splash.json")} == splashes
    assert {p.name: p.read_bytes() for p in (ws / "tables").iterdir()} == before
    (roomy_disk / "filler").unlink()
    assert campaign("status", str(slow_sweep), "--workspace", str(ws)).returncode == 0


@pytest.mark.liggghts
def test_symlinked_impacts_and_beds_folders_hold(tmp_path, slow_sweep, reference):
    ws, storage = tmp_path / "ws", tmp_path / "elsewhere"
    for name in ("impacts", "beds"):
        (storage / name).mkdir(parents=True)
    ws.mkdir()
    (ws / "impacts").symlink_to(storage / "impacts")
    (ws / "beds").symlink_to(storage / "beds")
    result = campaign("run", str(slow_sweep), "--workspace", str(ws), "-j", "2")
    assert result.returncode == 0, result.stderr
    assert_as_uninterrupted(ws, reference)


WRONG_KIND = {
    "a file for tables/": (lambda ws: (shutil.rmtree(ws / "tables"), (ws / "tables").write_text("x")),
                           "tables: a file stands where a folder must be"),
    "a folder for sweep.json": (lambda ws: ((ws / "sweep.json").unlink(), (ws / "sweep.json").mkdir()),
                                "sweep.json: a folder stands where a file must be"),
    "a folder for .lock": (lambda ws: ((ws / ".lock").unlink(), (ws / ".lock").mkdir()),
                           ".lock: a folder stands where a file must be"),
}


@pytest.mark.liggghts
@pytest.mark.parametrize("wrong", list(WRONG_KIND), ids=list(WRONG_KIND))
def test_a_wrong_kind_of_file_is_exit_3_naming_it(finished, slow_sweep, wrong):
    make, needle = WRONG_KIND[wrong]
    make(finished)
    for command in ("run", "report"):
        result = campaign(command, str(slow_sweep), "--workspace", str(finished))
        if command == "report" and wrong == "a folder for sweep.json":
            assert result.returncode == 0, result.stderr  # report does not write the sweep
            continue
        assert result.returncode == 3 and "Traceback" not in result.stderr, result.stderr
        assert needle in result.stderr, result.stderr


@pytest.mark.liggghts
def test_a_folder_where_a_table_should_be_is_replaced_by_the_new_generation(finished, slow_sweep, reference):
    (finished / "tables" / "runs.csv").unlink()
    (finished / "tables" / "runs.csv").mkdir()
    result = campaign("report", str(slow_sweep), "--workspace", str(finished), "--tables-only")
    assert result.returncode == 0, result.stderr
    assert_as_uninterrupted(finished, reference)


@pytest.mark.liggghts
def test_status_of_a_workspace_that_does_not_exist_is_exit_2(tmp_path, slow_sweep):
    result = campaign("status", str(slow_sweep), "--workspace", str(tmp_path / "nowhere"))
    assert result.returncode == 2 and "no workspace there" in result.stderr
    assert not (tmp_path / "nowhere").exists()


@pytest.mark.liggghts
def test_missing_templates_are_refused_before_any_run(tmp_path, slow_sweep):
    empty = tmp_path / "templates"
    empty.mkdir()
    result = campaign("run", str(slow_sweep), "--workspace", str(tmp_path / "ws"),
                      env={**os.environ, "CAMPAIGN_TEMPLATES": str(empty)})
    assert result.returncode == 3 and "deck template" in result.stderr and str(empty) in result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "ws").exists()
