"""Shared fixtures: the repository's sweeps, and a guard for tests that need the real binary."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from campaign.spec import read_yaml

ROOT = Path(__file__).resolve().parent.parent
SWEEPS = ROOT / "sweeps"

_SESSION_STORE = tempfile.mkdtemp(prefix="campaign-bed-store-")
os.environ["CAMPAIGN_BED_STORE"] = _SESSION_STORE
"""The tests never write into the user's real bed store (~/.cache/campaign/beds): every test gets an
empty store of its own (`_own_bed_store`), and so does every module- or session-scoped fixture
(pytest_fixture_setup: the smoke campaign, a module's reference workspace), so no test or fixture takes a
bed another one settled."""


@pytest.hookimpl(tryfirst=True)
def pytest_fixture_setup(fixturedef, request):
    if fixturedef.scope != "function":
        os.environ["CAMPAIGN_BED_STORE"] = tempfile.mkdtemp(dir=_SESSION_STORE)


@pytest.fixture(autouse=True)
def _own_bed_store(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("CAMPAIGN_BED_STORE", str(tmp_path_factory.mktemp("bed_store")))


def pytest_unconfigure(config):
    shutil.rmtree(_SESSION_STORE, ignore_errors=True)


def slurm_state() -> str:
    """The node states sinfo prints ('' when no SLURM controller answers)."""
    if shutil.which("sinfo") is None:
        return ""
    try:
        return subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=15).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return ""


def slurm_up(wait_s: float = 0.0) -> bool:
    """A SLURM controller answers here and lists a usable node, within `wait_s` seconds: a node still
    completing another test's cancelled or over-time job shows 'comp' for a while, then 'idle'."""
    import time

    give_up = time.monotonic() + wait_s
    while True:
        if any(s.strip() in ("idle", "mix", "alloc") for s in slurm_state().splitlines()):
            return True
        if time.monotonic() >= give_up:
            return False
        time.sleep(2.0)


IN_CI = os.environ.get("CI", "").lower() == "true"
"""In CI nothing may be skipped for want of the binary or of SLURM: .ci/run installs both."""


def binary_problem() -> str | None:
    """Why the tool would not find LIGGGHTS (the tool's own lookup, CAMPAIGN_LIGGGHTS included)."""
    from campaign.binary import liggghts_path
    from campaign.errors import BinaryMissing

    try:
        liggghts_path()
    except BinaryMissing as exc:
        return str(exc)
    return None


def pytest_collection_modifyitems(config, items):
    for item in items:  # `make test` runs pytest-xdist with --dist loadgroup: the smoke readers share a worker
        if "smoke_campaign" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("smoke_campaign"))
    problem = binary_problem()
    if problem is None:
        return
    if IN_CI and any("liggghts" in item.keywords for item in items):
        raise pytest.UsageError(f"CI=true, and tests that need LIGGGHTS would be skipped: {problem}")
    skip = pytest.mark.skip(reason=f"no LIGGGHTS binary ({problem}); make test installs it")
    for item in items:
        if "liggghts" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def smoke_campaign(tmp_path_factory):
    """sweeps/smoke.yaml run once per session through the CLI (2 V_in x dry/wet on one bed, the wet
    bed wetted from the dry one): the workspace and the finished process. Tests only read it. Under
    pytest-xdist every worker is its own session: the tests that use it are grouped on one worker
    (pytest_collection_modifyitems, `--dist loadgroup` in `make test`), so it runs once."""
    import sys

    ws = tmp_path_factory.mktemp("smoke") / "ws"
    done = subprocess.run([sys.executable, "-m", "campaign.cli", "run", str(SWEEPS / "smoke.yaml"),
                           "--workspace", str(ws), "-j", "2"], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    return ws, done


def statuses(ws: Path, runs: str = "*") -> dict[str, dict]:
    """Every run's status.json in a workspace, by run id (`runs`: "beds", "impacts" or "*" for both)."""
    import json

    return {p.parent.name: json.loads(p.read_text()) for p in ws.glob(f"{runs}/*/status.json")}


def run_single_impact(sweep: dict, tmp_path: Path, timeout_s: float = 600) -> Path:
    """Run a one-impact sweep (a dict) through the CLI in a workspace under tmp_path; every run must end
    done. Returns that impact's folder."""
    import sys

    import yaml

    path = tmp_path / f"{sweep['name']}.yaml"
    path.write_text(yaml.safe_dump(sweep))
    ws = tmp_path / "ws"
    done = subprocess.run([sys.executable, "-m", "campaign.cli", "run", str(path), "--workspace", str(ws), "-j", "1"],
                          cwd=ROOT, capture_output=True, text=True, timeout=timeout_s)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    states = statuses(ws)
    assert states and all(s["state"] == "done" for s in states.values()), states
    (run_dir,) = list((ws / "impacts").iterdir())
    return run_dir


@pytest.fixture
def sweep_dict():
    """A small valid sweep as a dict, to break in tests."""
    return read_yaml((SWEEPS / "smoke.yaml").read_text())


def smoke_ladder_file(tmp_path: Path) -> Path:
    """The smoke scene as a two-rung convergence study (dt = t_c/10 the faithful rung, t_c/5 the other;
    3 repeats at 2 m/s, dry: 3 pairs on one bed), written to tmp_path/ladder.yaml."""
    import yaml

    sweep = read_yaml((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "smoke_ladder"
    sweep["impact"].update(incident_velocity_m_s=[2.0], repeats=3)
    sweep["liquid"] = {"moisture": [0]}
    sweep["convergence"] = {"faithful": "fine", "rungs": [
        {"name": "fine", "settings": {"numerics.timestep_fraction": 0.1}},
        {"name": "coarse", "settings": {"numerics.timestep_fraction": 0.2}}]}
    path = tmp_path / "ladder.yaml"
    path.write_text(yaml.safe_dump(sweep))
    return path
