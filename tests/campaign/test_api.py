"""campaign.api: usable again and again in one process (a notebook's kernel), and the example notebook
executed in a real kernel."""

from __future__ import annotations

import io
import signal
from pathlib import Path
from types import SimpleNamespace

import pytest

from campaign import cli, process
from campaign.api import Campaign
from campaign.executors import local
from tests.conftest import ROOT, SWEEPS

NOTEBOOK = ROOT / "docs" / "examples" / "first_sweep.ipynb"


def test_the_plan_has_a_column_per_axis_and_the_status_a_row_per_run(tmp_path):
    c = Campaign(SWEEPS / "smoke.yaml", workspace=tmp_path / "ws")
    plan = c.plan()
    assert len(plan) == 4 and {"run_id", "case_id", "bed_id", "repeat"} <= set(plan.columns)
    assert sorted(plan["impact.incident_velocity_m_s"].unique()) == [2.0, 4.0]
    assert sorted(plan["liquid.moisture"].unique()) == [0.0, 0.03]
    assert c.tables() == {}
    (tmp_path / "ws").mkdir()
    assert set(c.status().state) == {"pending"} and len(c.status()) == 6


def test_a_local_run_after_an_interrupt_may_start_runs_again(monkeypatch):
    process.kill_running()  # what a Ctrl-C in an earlier run of this kernel left behind
    monkeypatch.setattr(local, "unfinished", lambda plan, ws: [])
    local.LocalExecutor(stream=io.StringIO()).run(SimpleNamespace(beds=[], impacts=[]), SimpleNamespace())
    assert not process._STOPPING.is_set()


def test_the_command_leaves_the_processs_signal_handlers_as_they_were():
    def mine(signum, frame):
        pass

    before = signal.signal(signal.SIGTERM, mine)
    try:
        assert cli.main(["validate", str(SWEEPS / "smoke.yaml")]) == 0
        assert signal.getsignal(signal.SIGTERM) is mine
    finally:
        signal.signal(signal.SIGTERM, before)


@pytest.mark.liggghts
def test_the_example_notebook_runs_in_a_kernel(tmp_path: Path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    parameters = next(cell for cell in nb.cells if "parameters" in cell.metadata.get("tags", []))
    parameters.source = f"sweep_file = {str(SWEEPS / 'smoke.yaml')!r}\nworkspace = {str(tmp_path / 'ws')!r}"
    nbclient.NotebookClient(nb, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}).execute()
    assert (tmp_path / "ws" / "tables" / "summary.parquet").is_file()
    outputs = "".join(o.get("text", "") for cell in nb.cells for o in cell.get("outputs", []))
    assert "runs 6/6 done (0 earlier)" in outputs and "runs 6/6 done (6 earlier)" in outputs
