"""The local executor's order: beds first, then the plan's order, also for runs whose bed finishes late;
and its stop on a Ctrl-C."""

from __future__ import annotations

import io
import signal
import threading
from types import SimpleNamespace

import pytest

from campaign import process
from campaign.api import Campaign
from campaign.errors import Interrupted
from campaign.executors import local
from campaign.executors.local import _Schedule
from campaign.workspace import FAILED, RUNNING, Workspace
from tests.conftest import SWEEPS


def run(id_: str, kind: str, needs=None):
    return SimpleNamespace(id=id_, kind=kind, needs=needs)


def test_an_impact_released_late_by_its_bed_keeps_its_place_in_the_plan():
    dry, wet = run("dry", "bed"), run("wet", "bed")
    # a convergence study's order: repeat 1 on both beds before repeat 2
    plan = [dry, wet, run("dry r1", "impact", dry), run("wet r1", "impact", wet), run("dry r2", "impact", dry),
            run("dry r3", "impact", dry)]
    schedule = _Schedule.of(plan)
    assert [schedule.next_ready().id, schedule.next_ready().id] == ["dry", "wet"]
    schedule.ready.extend(schedule.waiting.pop("dry"))  # the dry bed is done first
    assert schedule.next_ready().id == "dry r1"
    schedule.ready.extend(schedule.waiting.pop("wet"))  # then the wet one, while dry r1 runs
    assert [schedule.next_ready().id for _ in range(3)] == ["wet r1", "dry r2", "dry r3"]


def test_beds_go_first_whatever_their_place():
    bed, late_bed = run("b", "bed"), run("late", "bed")
    schedule = _Schedule.of([bed, run("i", "impact", bed), late_bed])
    schedule.ready.extend(schedule.waiting.pop("b"))
    schedule.next_ready()  # b itself was taken first
    assert schedule.next_ready().id == "late"


def test_a_ctrl_c_taken_by_a_worker_thread_stops_the_campaign_and_records_the_run_in_flight(tmp_path, monkeypatch):
    """A signal sent to the process may land in any thread that does not block it (a worker starting a
    process unblocks signals), and Python runs the handler only when the main thread next runs: the
    campaign must answer it while its runs are still in flight, and a run stopped before its LIGGGHTS
    started (launch already wrote "running") is recorded as terminated, not left "running"."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signal handlers can be set only from the main thread")
    plan, ws = Campaign(SWEEPS / "smoke.yaml", workspace=tmp_path / "ws").runs, Workspace(tmp_path / "ws")
    seen: dict[str, object] = {}

    def execute(ws_, run_):
        folder = run_.folder(ws_)
        folder.mkdir(parents=True, exist_ok=True)
        ws_.set_status(folder, state=RUNNING, attempt=1)
        seen["folder"] = folder
        signal.pthread_kill(threading.get_ident(), signal.SIGINT)  # this worker thread takes the Ctrl-C
        seen["stopped"] = process._STOPPING.wait(10)  # the campaign stops while this run is in flight
        raise Interrupted("the campaign was interrupted before this run started")  # as run_liggghts does

    monkeypatch.setattr(local, "execute", execute)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            local.LocalExecutor(jobs=1, stream=io.StringIO()).run(plan, ws)
    finally:
        signal.signal(signal.SIGINT, previous)
        process.reset_stop()
    assert seen["stopped"], "the Ctrl-C was answered only after the run in flight ended"
    status = ws.status(seen["folder"])
    assert status["state"] == FAILED and status["reason"] == "terminated", status
    assert "interrupted" in status["error"] and "pid" not in status
