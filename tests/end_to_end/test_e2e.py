"""The real binary end to end on the smoke sweep: run, resume, survive SIGKILL, record failures."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from campaign import provenance as P
from campaign.spec import read_yaml

from ..conftest import ROOT, SWEEPS, statuses
from ..signalling import impacts_done, liggghts_gone, signal_while_an_impact_runs


def campaign(*args: str, env: dict | None = None, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, env={**os.environ, **(env or {})}, timeout=600, **kw)


@pytest.fixture
def smoke_ws(smoke_campaign):
    return smoke_campaign


@pytest.mark.liggghts
def test_smoke_runs_end_to_end(smoke_ws):
    ws, first = smoke_ws
    runs = pd.read_parquet(ws / "tables" / "runs.parquet")
    assert len(runs) == 4 and len(pd.read_csv(ws / "tables" / "runs.csv")) == 4
    for col in ["case_id", "incident_velocity", "moisture", "repeat", "bed_id", "e_r", "n_ej", "v_ej",
                "energy_ratio", "impact.incident_angle_deg", "derived.youngs_modulus_pa",
                "shortcut.geometry", "shortcut.stiffness_policy"]:
        assert col in runs.columns, col
    assert set(runs.moisture) == {0.0, 0.03}
    summary = pd.read_csv(ws / "tables" / "summary.csv")
    assert {"e_r_mean", "e_r_std", "e_r_count", "n_ej_mean", "v_ej_mean", "energy_ratio_mean"} <= set(summary.columns)
    assert "incident_velocity" in first.stdout and "e_r" in first.stdout
    # the incident grain hits at about its launch speed and rebounds slower; P > 1 (energy is lost)
    assert (runs.impact_speed_m_s / runs.incident_velocity).between(0.98, 1.1).all()
    assert (runs.e_r.dropna() < 1).all() and (runs.energy_ratio > 1).all()
    # every run recorded what made it
    sp = json.loads(next((ws / "impacts").glob("*/statepoint.json")).read_text())
    assert sp["binary_version"].startswith("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0")
    assert sp["template_hash"] and sp["shortcuts"]["geometry"] == "monolayer"
    assert set(sp["dependencies"]) == set(P.DEPENDENCIES) and sp["dependencies"]["numpy"]
    assert len(sp["binary_sha256"]) == 64 and sp["binary_path"].startswith("/")
    assert {"campaign_commit", "campaign_dirty", "binary_package_version"} <= set(sp)
    assert (runs.binary_version == sp["binary_version"]).all() and (runs.template_hash == sp["template_hash"]).all()
    assert runs.seed.notna().all() and runs.seed.nunique() == runs.repeat.nunique()  # one a repeat: pairs share it
    # and where it ran: the machine since its boot, so costs of two machines are never made a ratio
    boot = Path("/proc/sys/kernel/random/boot_id").read_text().strip()
    assert {s.get("boot_id") for s in statuses(ws).values()} == {boot} and set(runs.ran_on) == {boot}
    # the campaign's own wall time is a record: its first line is the run that did the 4 impacts
    history = pd.read_csv(ws / "history.csv")
    first_run = history.iloc[0]
    assert first_run.impacts_done == 4 and first_run.impacts_failed == 0 and first_run.jobs == 2
    assert 0 < first_run.tool_s < first_run.wall_s


@pytest.mark.liggghts
def test_wet_runs_carry_a_bond_number_and_the_dry_do_not(smoke_ws):
    ws, _ = smoke_ws
    for sp_path in (ws / "impacts").glob("*/statepoint.json"):
        sp = json.loads(sp_path.read_text())
        if sp["point"]["liquid"]["moisture"] > 0:
            assert sp["capillary"]["bond_number"] > 1
            assert "cohesion easo/capillary/viscous" in (sp_path.parent / "in.impact").read_text()
        else:
            assert sp["capillary"] is None


@pytest.mark.liggghts
def test_second_run_reruns_nothing(smoke_ws):
    ws, _ = smoke_ws
    before = {k: (v["finished"], v["attempt"]) for k, v in statuses(ws).items()}
    again = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws))
    assert again.returncode == 0, again.stderr
    assert {k: (v["finished"], v["attempt"]) for k, v in statuses(ws).items()} == before
    assert "runs 6/6 done (6 earlier)" in again.stderr


@pytest.mark.liggghts
def test_status_and_report_without_liggghts(smoke_ws):
    ws, _ = smoke_ws
    status = campaign("status", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws))
    assert status.returncode == 0 and "done" in status.stdout
    report = campaign("report", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws),
                      env={"CAMPAIGN_LIGGGHTS": "/nonexistent/liggghts"})
    assert report.returncode == 0, report.stderr
    assert "from 4 finished impacts" in report.stdout


@pytest.mark.liggghts
def test_report_rereads_only_the_dumps_of_stale_splash_files(smoke_ws):
    """A report right after a campaign re-reads nothing; a splash.json made by other analysis code is
    made again from the dumps; --reanalyse-all re-reads every impact."""
    ws, _ = smoke_ws
    splashes = sorted((ws / "impacts").glob("*/splash.json"))
    stale, rest = splashes[0], splashes[1:]
    made = json.loads(stale.read_text())
    wrong = {**made, "analysis_code": "0" * 16, "e_r": -1.0}
    stale.write_text(json.dumps(wrong))
    untouched = {p: p.stat().st_mtime_ns for p in rest}
    try:
        report = campaign("report", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws))
        assert report.returncode == 0, report.stderr
        again = json.loads(stale.read_text())
        assert again["analysis_code"] == made["analysis_code"] and again["e_r"] == made["e_r"]
        assert {p: p.stat().st_mtime_ns for p in rest} == untouched
        everything = campaign("report", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "--reanalyse-all")
        assert everything.returncode == 0, everything.stderr
        assert all(p.stat().st_mtime_ns != untouched[p] for p in rest)
    finally:
        if json.loads(stale.read_text()).get("e_r") == -1.0:
            stale.write_text(json.dumps(made))


@pytest.mark.liggghts
def test_the_full_dump_read_once_serves_the_checks_and_the_analysis(smoke_ws):
    """The runner reads dump.full once (NaNs kept) for the blow-up checks and hands it to the analysis:
    the same splash numbers as the analysis reading the dump itself."""
    from analysis.health import read_full_dump
    from analysis.splash import analyse_impact

    ws, _ = smoke_ws
    for run_dir in sorted((ws / "impacts").iterdir()):
        frames = read_full_dump(run_dir / "dump.full")
        assert frames is not None and len(frames) >= 2
        own = json.dumps(analyse_impact(run_dir), sort_keys=True, default=str)
        assert json.dumps(analyse_impact(run_dir, full=frames), sort_keys=True, default=str) == own
    assert read_full_dump(ws / "no such dump") is None


def _slow_sweep(tmp_path: Path) -> Path:
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["impact"]["repeats"] = 3
    data["impact"]["t_end_s"] = 0.1  # seconds of LIGGGHTS per impact: long enough to be caught running
    data["liquid"]["moisture"] = 0
    path = tmp_path / "slow.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.liggghts
def test_sigkill_mid_campaign_then_resume(tmp_path):
    sweep, ws = _slow_sweep(tmp_path), tmp_path / "ws"
    proc = subprocess.Popen([sys.executable, "-m", "campaign.cli", "run", str(sweep), "--workspace", str(ws),
                             "-j", "1"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        cases = {p.parent.name: json.loads(p.read_text()) for p in ws.glob("impacts/*/status.json")}
        states = [v["state"] for v in cases.values()]
        if "done" in states and "running" in states:
            break
        time.sleep(0.05)
    else:
        proc.kill()
        pytest.fail("the campaign never had a finished impact and a running one at once")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    killed = statuses(ws)
    in_flight = [k for k, v in killed.items() if v["state"] == "running"]
    finished = {k: v["finished"] for k, v in killed.items() if v["state"] == "done"}
    assert in_flight and finished
    assert liggghts_gone(ws), "LIGGGHTS outlived the killed campaign"

    resumed = campaign("run", str(sweep), "--workspace", str(ws), "-j", "2")
    assert resumed.returncode == 0, resumed.stderr
    after = statuses(ws)
    assert all(v["state"] == "done" for v in after.values())
    assert {k: after[k]["finished"] for k in finished} == finished  # finished runs untouched
    assert all(after[k]["attempt"] == 2 for k in in_flight)
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert len(runs) == 6 and runs.run_id.is_unique  # 2 speeds x 3 repeats, none lost or doubled


@pytest.mark.liggghts
def test_failed_run_records_liggghts_error_and_others_finish(tmp_path):
    templates = tmp_path / "templates"
    shutil.copytree(ROOT / "templates", templates)
    deck = templates / "impact.in.j2"
    deck.write_text(deck.read_text().replace(
        "run {{ impact.steps }}", "{% if incident.speed_m_s > 3 %}\nfix broken all nosuchfix\n{% endif %}\nrun {{ impact.steps }}"))
    ws = tmp_path / "ws"
    result = campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws),
                      env={"CAMPAIGN_TEMPLATES": str(templates)})
    assert result.returncode == 1
    failed = {k: v for k, v in statuses(ws).items() if v["state"] == "failed"}
    assert len(failed) == 2  # V_in = 4 m/s, dry and wet
    for v in failed.values():
        assert v["error"].startswith("ERROR: Invalid fix style"), v["error"]
        assert v["returncode"] != 0
    runs = pd.read_csv(ws / "tables" / "runs.csv")
    assert sorted(runs.incident_velocity) == [2.0, 2.0]
    status = campaign("status", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws),
                      env={"CAMPAIGN_TEMPLATES": str(templates)})
    assert status.returncode == 1 and "ERROR: Invalid fix style" in status.stdout


@pytest.mark.liggghts
def test_ctrl_c_stops_the_campaign_and_its_liggghts(tmp_path):
    sweep, ws = _slow_sweep(tmp_path), tmp_path / "ws"
    # as a campaign in a terminal's foreground: SIGINT at its default, even when pytest itself was started
    # in the background of a script (which leaves SIGINT ignored, and ignored dispositions are inherited)
    proc = subprocess.Popen([sys.executable, "-m", "campaign.cli", "run", str(sweep), "--workspace", str(ws),
                             "-j", "2"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    signal_while_an_impact_runs(proc, ws, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    assert liggghts_gone(ws)
    assert impacts_done(ws) < 6  # the campaign stopped: the killed runs are not claimed as done
    killed = [s for s in statuses(ws, "impacts").values() if s["state"] == "failed"]
    assert killed and all(s["reason"] == "terminated" and "interrupted" in s["error"] for s in killed)
    resumed = campaign("run", str(sweep), "--workspace", str(ws), "-j", "2")
    assert resumed.returncode == 0, resumed.stderr
    assert len(pd.read_csv(ws / "tables" / "runs.csv")) == 6
