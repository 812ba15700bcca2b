"""`campaign run-one`: one bed or impact of the plan, what every array task of every scheduler calls.

It runs exactly that run as the local executor would (campaign/runs.py), under the workspace's shared
lock and the run's own; a run already done is left alone, one whose bed is not done is refused, and a
SIGTERM (a time limit, a cancel, a preemption) marks the run failed as terminated, never done.

A batched array task (--runs-per-task) gives several ids: they run one after the other (run_several);
each one's failure is recorded in its own folder and the next one runs, except after a SIGTERM, which
ends the task (the runs not started stay pending, and the next `campaign run` runs them).
"""

from __future__ import annotations

import signal
import sys
from pathlib import Path
from typing import TextIO

from ..binary import liggghts_path
from ..errors import EXIT_ENVIRONMENT, EXIT_OK, EXIT_RUN_FAILED, UsageError
from ..execution import execute, fail_preparation, fail_unrun
from ..integrity import is_done
from ..plan import Plan
from ..runs import Run
from ..workspace import DONE, FAILED, Workspace
from .base import role
from .locks import run_lock, workspace_lock


class Terminated(BaseException):
    """SIGTERM: a scheduler's time limit, its cancel, or a preemption."""


def _on_sigterm(signum, frame):
    raise Terminated()


def _state_text(ws: Workspace, run_dir: Path) -> str:
    st = ws.status(run_dir)
    state = st.get("state", "pending")
    return f"{state}: {st['error']}" if st.get("error") else state


def run_one(plan: Plan, ws: Workspace, bed_id: str | None = None, impact_id: str | None = None,
            out: TextIO | None = None, err: TextIO | None = None) -> int:
    """Settle one bed or run one impact of the plan; 0 done, 1 failed or not runnable yet, 2 unknown id.

    A run that is already done is left alone (exit 0). A run whose bed (an impact's bed, a wet bed's dry
    parent) is not done is refused, exit 1, with a message naming that bed; if that bed failed, the
    refusal is recorded in this run's status.json as the local executor records it.
    """
    out, err = out or sys.stdout, err or sys.stderr
    if (bed_id is None) == (impact_id is None):
        raise ValueError("give exactly one of bed_id and impact_id")
    run = _find(plan, bed_id, impact_id)
    with workspace_lock(ws, False, err) as free:
        if not free:
            print(f"campaign: {ws.root}: a local `campaign run` is using this workspace", file=err)
            return EXIT_ENVIRONMENT
        with run_lock(ws, run.id, err) as free:
            if not free:
                print(f"campaign: {run.kind} {run.id} is being run by another process", file=err)
                return EXIT_ENVIRONMENT
            if is_done(ws, run):
                print(f"{run.kind} {run.id}: already done, nothing to run", file=out)
                return EXIT_OK
            if (refused := _refuse_without_bed(ws, run, err)) is not None:
                return refused
            liggghts_path()
            print(f"{run.kind} {run.id}: running in {run.folder(ws)}", file=out, flush=True)
            status = _execute_terminable(ws, run)
    wall = f", {status['wall_time_s']:.1f} s" if status.get("wall_time_s") is not None else ""
    if status.get("state") == DONE:
        print(f"{run.kind} {run.id}: done{wall}", file=out)
        return EXIT_OK
    print(f"campaign: {run.kind} {run.id} failed{wall}: {status.get('error')}", file=err)
    return EXIT_RUN_FAILED


def run_several(plan: Plan, ws: Workspace, bed_ids: list[str] | None = None, impact_ids: list[str] | None = None,
                out: TextIO | None = None, err: TextIO | None = None) -> int:
    """run_one for each id in turn; the worst exit code (0 every run done, 1 some failed or was refused,
    3 some could not start here). Every id is looked up first: an unknown one runs nothing (exit 2)."""
    out, err = out or sys.stdout, err or sys.stderr
    if (bed_ids is None) == (impact_ids is None):
        raise ValueError("give exactly one of bed_ids and impact_ids")
    runs = [_find(plan, i, None) for i in bed_ids] if bed_ids is not None else [_find(plan, None, i) for i in impact_ids]
    codes: dict[str, int] = {}
    for k, run in enumerate(runs):
        one = {"bed_id": run.id} if run.kind == "bed" else {"impact_id": run.id}
        before = ws.status(run.folder(ws)).get("finished")
        codes[run.id] = run_one(plan, ws, **one, out=out, err=err)
        after = ws.status(run.folder(ws))
        if after.get("reason") == "terminated" and after.get("finished") != before and k + 1 < len(runs):
            print(f"campaign: the task was terminated; {len(runs) - k - 1} run(s) not started (pending: the next "
                  "`campaign run` runs them)", file=err)
            break
    if len(runs) > 1:
        bad = {i: c for i, c in codes.items() if c != EXIT_OK}
        print(f"this task: {len(codes) - len(bad)} of {len(runs)} runs done"
              + "".join(f"; {i} exit {c}" for i, c in bad.items()), file=out)
    return max(codes.values()) if len(codes) == len(runs) else max(EXIT_RUN_FAILED, *codes.values())


def _find(plan: Plan, bed_id: str | None, impact_id: str | None) -> Run:
    if bed_id is not None:
        kind, run_id, runs = "bed", bed_id, plan.beds
        listing = f"{len(plan.beds)} beds; `campaign status SWEEP` lists them"
    else:
        kind, run_id, runs = "impact", impact_id, plan.impacts
        listing = f"{len(plan.impacts)} impacts; `campaign plan SWEEP` lists their run_id"
    run = next((r for r in runs if r.id == run_id), None)
    if run is None:
        raise UsageError(f"no {kind} {run_id!r} in the plan of sweep '{plan.sweep.name}' ({listing}); "
                         "was the sweep file changed after the jobs were written?")
    return run


def _refuse_without_bed(ws: Workspace, run: Run, err: TextIO) -> int | None:
    """Exit 1 (recording why, when the bed failed) if the bed this run needs is not done."""
    needed = run.needs
    if needed is None or is_done(ws, needed):
        return None
    state = _state_text(ws, needed.folder(ws))
    print(f"campaign: {role(run).waiting} {run.id} needs bed {needed.id}, which is not done ({state}); not run",
          file=err)
    if ws.status(needed.folder(ws)).get("state") == FAILED:
        fail_unrun(run.folder(ws), f"bed {needed.id} failed: {ws.status(needed.folder(ws)).get('error')}")
    return EXIT_RUN_FAILED


def _execute_terminable(ws: Workspace, run: Run) -> dict:
    """Execute the run; SIGTERM (a time limit, a cancel, a preemption) marks it failed with that reason."""
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return execute(ws, run)
    except Terminated as exc:
        return fail_preparation(ws, run.folder(ws), exc, reason="terminated",
                                error="terminated by SIGTERM (a scheduler's time limit or cancel, or a preemption)")
    except Exception as exc:  # preparation itself failed (bad bed file, disk full...)
        return fail_preparation(ws, run.folder(ws), exc)
    finally:
        signal.signal(signal.SIGTERM, previous)
