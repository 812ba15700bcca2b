"""The bed store: a second workspace whose beds have the same ids settles none; a damaged entry is
settled again; two campaigns at once on one store settle each bed once; the store's setting is read
from --bed-store, CAMPAIGN_BED_STORE or the per-user cache, and a bad one is refused."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from analysis.files import HISTORY
from campaign.bedstore import FROM_STORE, BedStore, default_root, resolve_store
from campaign.errors import UsageError
from campaign.plan import make_plan
from campaign.spec import load_sweep
from tests.conftest import ROOT, SWEEPS, statuses


@pytest.fixture
def two_bed_sweep(tmp_path) -> Path:
    """The smoke scene at one V_in, dry and wet: two beds (the wet one made from the dry), two impacts."""
    sweep = yaml.safe_load((SWEEPS / "smoke.yaml").read_text())
    sweep["name"] = "store_smoke"
    sweep["impact"]["incident_velocity_m_s"] = [2.0]
    path = tmp_path / "store_smoke.yaml"
    path.write_text(yaml.safe_dump(sweep))
    return path


def _run(sweep: Path, ws: Path, store: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "campaign.cli", "run", str(sweep), "--workspace", str(ws),
                             "-j", "2", "--bed-store", store], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def campaign(sweep: Path, ws: Path, store: str) -> pd.Series:
    """One `campaign run` to its end; its history.csv row (beds_settled, beds_from_store)."""
    proc = _run(sweep, ws, store)
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, out[-2000:] + err[-2000:]
    return pd.read_csv(ws / HISTORY).iloc[-1]


def _bed_ids(sweep: Path) -> list[str]:
    return [b.id for b in make_plan(load_sweep(sweep)).beds]


@pytest.mark.liggghts
def test_a_second_workspace_takes_every_bed_from_the_store_and_without_it_settles_them(two_bed_sweep, tmp_path):
    store = tmp_path / "store"
    first = campaign(two_bed_sweep, tmp_path / "ws1", str(store))
    assert (first.beds_settled, first.beds_from_store) == (2, 0)
    second = campaign(two_bed_sweep, tmp_path / "ws2", str(store))
    assert (second.beds_settled, second.beds_from_store) == (0, 2)
    beds = statuses(tmp_path / "ws2", "beds")
    assert all(FROM_STORE in st and st["state"] == "done" for st in beds.values()) and len(beds) == 2
    shown = subprocess.run([sys.executable, "-m", "campaign.cli", "status", str(two_bed_sweep), "--workspace",
                            str(tmp_path / "ws2")], cwd=ROOT, capture_output=True, text=True)
    assert "beds from the bed store: 2 of 2 finished" in shown.stdout
    alone = campaign(two_bed_sweep, tmp_path / "ws3", "none")
    assert (alone.beds_settled, alone.beds_from_store) == (2, 0)
    assert not any(FROM_STORE in st for st in statuses(tmp_path / "ws3", "beds").values())


@pytest.mark.liggghts
def test_a_damaged_store_entry_is_removed_and_the_bed_settled_again(two_bed_sweep, tmp_path):
    store = tmp_path / "store"
    campaign(two_bed_sweep, tmp_path / "ws1", str(store))
    dry = make_plan(load_sweep(two_bed_sweep)).beds[0]
    data = store / dry.id / "bed.data"
    text = data.read_text()
    data.write_text(text[:-2] + ("0" if text[-2] != "0" else "1") + text[-1])  # same size, other content
    assert BedStore(store).problem(dry) is not None
    again = campaign(two_bed_sweep, tmp_path / "ws2", str(store))
    assert (again.beds_settled, again.beds_from_store) == (1, 1)  # the dry bed redone, the wet one taken
    assert FROM_STORE not in statuses(tmp_path / "ws2", "beds")[dry.id]
    assert BedStore(store).problem(dry) is None  # published anew, whole


@pytest.mark.liggghts
def test_two_campaigns_at_once_on_one_store_settle_each_bed_once(two_bed_sweep, tmp_path):
    store = str(tmp_path / "store")
    procs = [_run(two_bed_sweep, tmp_path / f"ws{i}", store) for i in (1, 2)]
    for proc in procs:
        out, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, out[-2000:] + err[-2000:]
    rows = [pd.read_csv(tmp_path / f"ws{i}" / HISTORY).iloc[-1] for i in (1, 2)]
    assert sum(r.beds_settled for r in rows) == 2 and sum(r.beds_from_store for r in rows) == 2
    assert all(BedStore(tmp_path / "store").problem(b) is None
               for b in make_plan(load_sweep(two_bed_sweep)).beds)
    assert not list((tmp_path / "store").glob(".tmp.*"))


def test_the_store_is_the_flag_else_the_environment_else_the_user_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("CAMPAIGN_BED_STORE", str(tmp_path / "env"))
    assert resolve_store(str(tmp_path / "flag")).root == tmp_path / "flag"
    assert resolve_store(None).root == tmp_path / "env"
    assert resolve_store("none") is None and resolve_store("None") is None
    monkeypatch.delenv("CAMPAIGN_BED_STORE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert resolve_store(None).root == tmp_path / "cache" / "campaign" / "beds" == default_root()
    monkeypatch.setenv("CAMPAIGN_BED_STORE", "none")
    assert resolve_store(None) is None


def test_an_empty_store_setting_is_refused_naming_where_it_came_from(monkeypatch):
    with pytest.raises(UsageError, match="--bed-store is empty"):
        resolve_store(" ")
    monkeypatch.setenv("CAMPAIGN_BED_STORE", "")
    with pytest.raises(UsageError, match="CAMPAIGN_BED_STORE is empty"):
        resolve_store(None)


def test_an_absent_or_partial_entry_is_not_taken(tmp_path):
    bed = make_plan(load_sweep(SWEEPS / "smoke.yaml")).beds[0]
    store = BedStore(tmp_path)
    assert store.problem(bed) == "absent"
    store.entry(bed.id).mkdir()
    (store.entry(bed.id) / "bed.data").write_text("half")
    assert "partial" in store.problem(bed)


def test_a_bed_store_given_on_the_command_line_reaches_every_array_task(tmp_path):
    from campaign.cli import main

    store = tmp_path / "my store"
    assert main(["run", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "given"), "--executor", "shell",
                 "--bed-store", str(store)]) == 0
    assert main(["run", str(SWEEPS / "smoke.yaml"), "--workspace", str(tmp_path / "not"), "--executor", "shell"]) == 0
    given = (tmp_path / "given" / "shell" / "beds_dry.sh").read_text()
    assert f"--bed-store '{store}'" in given and "--bed-store" not in (tmp_path / "not" / "shell" / "impacts.sh").read_text()
