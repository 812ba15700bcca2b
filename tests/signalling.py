"""Catching a campaign with LIGGGHTS in flight, for the tests that signal it.

A status of "running" is not enough to aim at: it is written before the deck is rendered and kept
while the dumps are parsed, so a signal sent on it may find no LIGGGHTS to kill, and on a fast machine
every run that has a status is then legitimately done. The tests aim at a live LIGGGHTS process of
an impact instead, and judge the campaign by the impacts it finished against the plan.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest


def liggghts_in(ws: Path) -> list[int]:
    """The processes (LIGGGHTS, in practice) whose working directory is inside the workspace."""
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if Path(os.readlink(proc / "cwd")).is_relative_to(ws):
                    pids.append(int(proc.name))
            except OSError:
                pass
    return pids


def liggghts_gone(ws: Path, within_s: float = 10.0) -> bool:
    """No LIGGGHTS of this workspace left, waiting a moment: a loaded machine reaps children late."""
    gone_by = time.monotonic() + within_s
    while liggghts_in(ws) and time.monotonic() < gone_by:
        time.sleep(0.1)
    return liggghts_in(ws) == []


def wait_for_an_impact_liggghts(proc: subprocess.Popen, ws: Path, timeout_s: float = 300) -> None:
    """Return as soon as a LIGGGHTS process of one of the campaign's impacts is alive."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            pytest.fail(f"the campaign ended (code {proc.returncode}) before an impact was seen running")
        if (ws / "impacts").is_dir() and liggghts_in(ws / "impacts"):
            return
        time.sleep(0.02)
    proc.kill()
    pytest.fail("no impact's LIGGGHTS was ever seen running")


def signal_while_an_impact_runs(proc: subprocess.Popen, ws: Path, sig: signal.Signals) -> None:
    """Send `sig` to the campaign as soon as a LIGGGHTS process of one of its impacts is alive."""
    wait_for_an_impact_liggghts(proc, ws)
    proc.send_signal(sig)


def impacts_done(ws: Path) -> int:
    """How many impacts of the workspace are recorded as done."""
    done = 0
    for path in ws.glob("impacts/*/status.json"):
        try:
            done += json.loads(path.read_text()).get("state") == "done"
        except ValueError:
            pass
    return done
