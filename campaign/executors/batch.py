"""The batch executor: a plan's unfinished runs as job arrays, handed to a scheduler.

`campaign run SWEEP --executor <scheduler>` (and `campaign converge`) writes the arrays into
<workspace>/<scheduler>/ (executors/arrays.py) and, with --submit, submits them; with --wait it follows
them until none is active, then says what the run folders say. Whatever the scheduler, a run is done
exactly when its status.json says so: a second submission writes arrays for what did not finish, and
`campaign report` builds the tables from whatever finished. Arrays chain "after any" (a failed bed must
not hold every other run pending forever): run-one of an impact whose bed failed refuses, exit 1, and
records that reason, as the local executor does. Only validated numbers, enumerations and paths the tool
made (shell-quoted) go into the scripts.

Waiting is written once, here: the scheduler is asked which jobs are active at most once per `poll_s`
(CAMPAIGN_<NAME>_POLL_S or CAMPAIGN_POLL_S, default 10 s), and after `MISSES` unanswered asks in a row
the executor stops waiting (the jobs may still run).
"""

from __future__ import annotations

import os
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, TextIO

from ..errors import EnvironmentProblem, UsageError, WorkspaceBusy
from ..integrity import is_done
from ..plan import Plan
from ..workspace import DONE, FAILED, Workspace, atomic_write_json
from .arrays import ArrayFiles, runs_per_task_problem
from .base import CampaignOutcome
from .display import hms
from .locks import workspace_lock
from .scheduler import Scheduler
from .scripts import write_scripts
from .snapshot import check_snapshot, snapshot_text

MISSES = 6
"""Unanswered asks in a row after which waiting stops."""


def poll_seconds(name: str) -> float:
    """Seconds between two asks of the scheduler while waiting."""
    return float(os.environ.get(f"CAMPAIGN_{name.upper()}_POLL_S") or os.environ.get("CAMPAIGN_POLL_S") or 10)


@dataclass
class BatchExecutor:
    """Runs a plan as job arrays of `scheduler`: writes them and, with `submit`, submits them; their tasks
    call `campaign run-one`, which executes one run as the local executor does."""

    scheduler: Scheduler
    sweep_file: Path
    submit: bool = False
    wait: bool = False
    tables_command: str = "report"
    """The campaign command that builds the tables once the jobs are done: `report` after `run`,
    `converge --no-run` after `converge` (printed as the next step)."""
    runs_per_task: int = 1
    """Impacts one task of the impacts array runs one after the other (--runs-per-task)."""
    python: str = sys.executable
    bed_store: str | None = None
    """--bed-store as given on the command line, passed on to every task (None: each task reads
    CAMPAIGN_BED_STORE, which the schedulers pass on, else the default)."""
    out: TextIO | None = None
    err: TextIO | None = None
    poll_s: float | None = None
    in_process: ClassVar[bool] = False

    def run(self, plan: Plan, ws: Workspace) -> CampaignOutcome:
        out, err = self.out or sys.stdout, self.err or sys.stderr
        root = Path(os.path.abspath(ws.root))
        ws = Workspace(root)
        files = self._write(plan, ws, err)
        check_snapshot(plan, files.sweep)
        describe(self.scheduler, plan, files, self.sweep_file, root, out, self.tables_command)
        if not files.jobs:
            return outcome_of(plan, ws)
        if not self.submit:
            print(f"submit:   bash {shlex.quote(str(files.submit))}   (or add --submit)", file=out)
            return CampaignOutcome(finished=False)
        if (why := self.scheduler.submit_problem(files)) is not None:
            raise EnvironmentProblem(why)
        job_ids = self.scheduler.submit(files, out, err)
        if not self.wait:
            return CampaignOutcome(finished=False)
        poll_s = self.poll_s if self.poll_s is not None else poll_seconds(self.scheduler.name)
        follow(self.scheduler, job_ids, plan, ws, poll_s, err)
        return outcome_of(plan, ws)

    def _write(self, plan: Plan, ws: Workspace, err: TextIO) -> ArrayFiles:
        """The scripts, written under the workspace's lock held alone; every problem refused first."""
        problems = self.scheduler.problems(ws.root)
        if (why := runs_per_task_problem(self.runs_per_task)) is not None:
            problems.append(why)
        if not self.python:
            problems.append("the Python interpreter's path is unknown (sys.executable is empty)")
        if problems:
            raise UsageError([f"cannot write the {self.scheduler.title} job scripts:",
                              *[f"  - {line}" for line in problems]])
        with workspace_lock(ws, True, err) as free:
            if not free:
                raise WorkspaceBusy(f"{ws.root}: another campaign process (a local `campaign run`, or array tasks "
                                    "of an earlier submission) is using this workspace")
            atomic_write_json(ws.root / "sweep.json", plan.sweep.model_dump())
            return write_scripts(plan, ws, snapshot_text(Path(self.sweep_file)), self.scheduler, self.python,
                                 query=self.submit, tables_command=self.tables_command,
                                 runs_per_task=self.runs_per_task, bed_store=self.bed_store)


def outcome_of(plan: Plan, ws: Workspace) -> CampaignOutcome:
    """What the run folders say once nothing runs any more: the failed beds and impacts, the done impacts
    (a run that is not done, whatever its status says, counts as failed)."""
    outcome = CampaignOutcome()
    for run in [*plan.beds, *plan.impacts]:
        outcome.book(run, is_done(ws, run))
    return outcome


@dataclass
class _Waiting:
    """The state of one wait: how long, and how many asks in a row the scheduler did not answer."""

    start: float = field(default_factory=time.monotonic)
    misses: int = 0


def follow(scheduler: Scheduler, job_ids: list[str], plan: Plan, ws: Workspace, poll_s: float,
           err: TextIO) -> None:
    """Wait until none of the submitted jobs is active, showing progress from the run folders."""
    total = len(plan.beds) + len(plan.impacts)
    waiting = _Waiting()
    while True:
        left = scheduler.active(job_ids)
        by_kind = {kind: [ws.status(r.folder(ws)).get("state") for r in runs]
                   for kind, runs in (("beds", plan.beds), ("impacts", plan.impacts)) if runs}
        states = [state for kind in by_kind.values() for state in kind]
        kinds = "; ".join(_kind_counts(kind, of_kind) for kind, of_kind in by_kind.items())
        print(f"{scheduler.name}: {states.count(DONE)}/{total} done, {states.count(FAILED)} failed, "
              f"{states.count('running')} running ({kinds}); jobs active: {len(left) if left is not None else '?'}; "
              f"elapsed {hms(time.monotonic() - waiting.start)}", file=err, flush=True)
        waiting.misses = waiting.misses + 1 if left is None else 0
        if left == set() or waiting.misses >= MISSES:
            if waiting.misses:
                print(f"campaign: {scheduler.title} does not answer; stopped waiting (the jobs may still run)",
                      file=err)
            return
        time.sleep(poll_s)


def _kind_counts(kind: str, states: list) -> str:
    """One kind's share of a poll's line: beds take minutes and impacts seconds, so they are told apart."""
    return f"{kind} {states.count(DONE)}/{len(states)} done, {states.count('running')} running"


def describe(scheduler: Scheduler, plan: Plan, files: ArrayFiles, sweep_file: Path, root: Path, out: TextIO,
             tables_command: str = "report") -> None:
    """What was written, what each array waits for, where the logs go, and the next steps."""
    report = f"campaign {tables_command} {shlex.quote(str(sweep_file))} --workspace {shlex.quote(str(root))}"
    total = len(plan.beds) + len(plan.impacts)
    if not files.jobs:
        print(f"nothing to submit: all {total} runs of '{plan.sweep.name}' are done in {root}", file=out)
        print(f"tables: {report}", file=out)
        return
    todo = sum(len(j.ids) for j in files.jobs)
    print(f"{scheduler.name}: {len(files.jobs)} job arrays for {todo} unfinished runs (of {total}) in "
          f"{files.folder}/", file=out)
    width = max(12, *(len(j.name) + 3 for j in files.jobs))
    for job in files.jobs:
        waits = f", after {' and '.join(job.after)} (afterany)" if job.after else ""
        batched = f" ({len(job.ids)} runs, up to {job.per_task} a task)" if job.per_task > 1 else ""
        print(f"  {job.name + '.sh':{width}} {job.tasks:5d} task(s){batched}: {job.title}{waits}; ids in {job.name}.ids",
              file=out)
    print(f"logs:     {files.logs}/<array>_<jobid>_<task>.out", file=out)
    print(f"progress: campaign status {shlex.quote(str(sweep_file))} --workspace {shlex.quote(str(root))}", file=out)
    print(f"then:     {report}   (builds the tables from the finished runs, as after a local run)", file=out)
    if scheduler.notes:
        print(scheduler.notes, file=out)
