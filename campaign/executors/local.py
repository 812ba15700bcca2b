"""The local executor: LIGGGHTS processes on this machine, `jobs` at a time, from a thread pool.

A run starts as soon as what it needs is done (an impact its bed, a wet bed its dry bed), the one with
the longest chain of work below it first (executors/ordering.py), so no core idles while work remains. At most `jobs` runs are handed to the pool
at once, so a Ctrl-C leaves no queue behind: the runs in flight are killed and marked as not done.
"""

from __future__ import annotations

import errno
import sys
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, TextIO

from ..bedstore import FROM_STORE
from ..errors import Interrupted, WorkspaceUnusable
from ..execution import execute, fail_preparation, fail_unrun
from ..process import kill_running, reset_stop
from ..runs import Run
from ..workspace import DONE, os_reason
from .base import CampaignOutcome, unfinished
from .display import display_for
from .ordering import estimates, longest_first, work_kind
from .progress import Progress
from .stepping import step_fraction

if TYPE_CHECKING:
    from ..plan import Plan
    from ..workspace import Workspace


WORKSPACE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS}
"""Errors of the workspace itself, not of one run: the campaign stops instead of failing every run."""

WAKE_S = 0.2
"""How often the main thread wakes while it waits for the runs in flight. A Ctrl-C (or SIGTERM) sent to
the process may be taken by a worker thread (one starting a process blocks and unblocks signals), and
Python then runs the handler only when the main thread next runs: a wait without a timeout would leave
the interrupt unanswered until some run ended, and the runs in flight would end as if none came."""


@dataclass
class _Schedule:
    """Which runs wait for which bed, and which can start now: the longest remaining chain of work first
    (executors/ordering.py), ties in the plan's order.

    The plan's order holds also for runs released late by their bed: a convergence study orders its
    impacts by repeat so that a study stopped early holds whole pairs on the first impact points, and an
    impact on a bed finished late (a wet faithful bed) must not wait behind every later repeat of the
    beds finished first."""

    waiting: dict[str, list[Run]] = field(default_factory=dict)
    ready: list[Run] = field(default_factory=list)
    key: Callable[[Run], tuple] = lambda run: (0,)

    @classmethod
    def of(cls, runs: list[Run], seconds: dict[str, float] | None = None) -> _Schedule:
        """`seconds`: the estimate of each kind of work (ordering.estimates; default its priors)."""
        per_kind = seconds or estimates([])
        schedule = cls(key=longest_first(runs, lambda run: per_kind[work_kind(run)]))
        pending = {r.id for r in runs}
        for run in runs:
            need = run.needs
            if need is not None and need.id in pending:
                schedule.waiting.setdefault(need.id, []).append(run)
            else:
                schedule.ready.append(run)
        return schedule

    def next_ready(self) -> Run:
        self.ready.sort(key=self.key)
        return self.ready.pop(0)


@dataclass
class LocalExecutor:
    jobs: int = 1
    stream: TextIO | None = None
    in_process: ClassVar[bool] = True

    def run(self, plan: Plan, ws: Workspace) -> CampaignOutcome:
        """Run every unfinished bed and impact of the plan with `jobs` LIGGGHTS processes at a time.

        The stop flag of an earlier interrupted run in this process (a notebook's kernel) is cleared
        first: a Ctrl-C stops one campaign run, not every later one."""
        reset_stop()
        stream = self.stream or sys.stderr  # looked up now: tests swap sys.stderr
        todo = unfinished(plan, ws)
        progress = Progress(jobs=self.jobs, fraction_of=lambda run: step_fraction(run.folder(ws)), work_of=work_kind)
        progress.plan([*plan.beds, *plan.impacts], todo)
        pending = {r.id for r in todo}
        schedule = _Schedule.of(todo, estimates((r, ws.status(r.folder(ws))) for r in [*plan.beds, *plan.impacts]
                                                if r.id not in pending))
        outcome = CampaignOutcome()
        futures: dict[Future, Run] = {}
        pool = ThreadPoolExecutor(max_workers=self.jobs)
        try:
            with display_for(progress, stream):
                self._fill(pool, futures, schedule, ws, progress)
                while futures:
                    finished, _ = wait(list(futures), timeout=WAKE_S, return_when=FIRST_COMPLETED)
                    for fut in finished:
                        self._settle(fut, futures.pop(fut), ws, schedule, outcome, progress)
                    self._fill(pool, futures, schedule, ws, progress)
        except KeyboardInterrupt:
            killed = self._stop(pool, schedule, futures, ws, "interrupted (Ctrl-C, SIGTERM or SIGHUP)")
            print(f"campaign: interrupted; stopped {killed} LIGGGHTS run(s), which the next `campaign run` "
                  "starts again", file=stream)
            raise
        except OSError as exc:  # the workspace itself failed (full disk, gone read-only): stop cleanly
            killed = self._stop(pool, schedule, futures, ws, f"stopped, its workspace failing ({os_reason(exc)})")
            raise WorkspaceUnusable(f"{ws.root}: {os_reason(exc)}; stopped the campaign ({killed} run(s) in flight "
                                    "killed): every finished run is kept, the others run again next time") from None
        pool.shutdown(wait=True)
        return outcome

    @staticmethod
    def _stop(pool: ThreadPoolExecutor, schedule: _Schedule, futures: dict[Future, Run], ws: Workspace,
              why: str) -> int:
        """Kill the LIGGGHTS processes in flight, wait for their runs to record how they ended, and record
        the runs stopped before their LIGGGHTS started, which raised instead (`why`: how the campaign
        ended, for their status); how many were killed."""
        schedule.ready.clear()
        killed = kill_running()
        pool.shutdown(wait=True, cancel_futures=True)
        for fut, run in futures.items():
            if not fut.cancelled() and fut.exception() is not None:
                _record_stopped(ws, fut, run, why)
        return killed

    def _fill(self, pool: ThreadPoolExecutor, futures: dict[Future, Run], schedule: _Schedule,
              ws: Workspace, progress: Progress) -> None:
        while schedule.ready and len(futures) < self.jobs:
            run = schedule.next_ready()
            progress.began(run)
            futures[pool.submit(execute, ws, run)] = run

    @staticmethod
    def _settle(fut: Future, run: Run, ws: Workspace, schedule: _Schedule, outcome: CampaignOutcome,
                progress: Progress) -> None:
        """Book one finished run, and release (or fail) the runs that waited for it."""
        try:
            status: dict[str, Any] = fut.result()
        except OSError as exc:
            if exc.errno in WORKSPACE_ERRNOS:
                raise
            status = fail_preparation(ws, run.folder(ws), exc)
        except Exception as exc:  # preparation itself failed (a bad bed file...)
            status = fail_preparation(ws, run.folder(ws), exc)
        ok = status.get("state") == DONE
        outcome.tool_time_s += status.get("tool_time_s") or 0.0
        progress.ended(run, ok, status.get("wall_time_s"))
        dependants = schedule.waiting.pop(run.id, [])
        outcome.book(run, ok, from_store=FROM_STORE in status)
        if ok:
            schedule.ready.extend(dependants)
            return
        _fail_dependants(ws, dependants, schedule, f"bed {run.id} failed: {status.get('error')}", outcome, progress)


def _record_stopped(ws: Workspace, fut: Future, run: Run, why: str) -> None:
    """Record a run in flight that raised while the campaign stopped, which no _settle books: one stopped
    before its LIGGGHTS started (its status says "running": campaign/execution.py's launch wrote it) as
    terminated, any other failure as _settle would. A workspace that cannot be written is left as it is
    (the next `campaign run` starts every unfinished run again)."""
    try:
        try:
            fut.result()
        except (Interrupted, InterruptedError) as exc:
            fail_preparation(ws, run.folder(ws), exc, reason="terminated", error=(
                f"stopped before its LIGGGHTS started: the campaign was {why}; the next `campaign run` runs "
                "it again"))
        except Exception as exc:
            fail_preparation(ws, run.folder(ws), exc)
    except OSError:
        pass


def _fail_dependants(ws: Workspace, dependants: list[Run], schedule: _Schedule, reason: str,
                     outcome: CampaignOutcome, progress: Progress) -> None:
    for run in dependants:
        progress.ended(run, False)
        fail_unrun(run.folder(ws), reason)
        outcome.book(run, False)
        _fail_dependants(ws, schedule.waiting.pop(run.id, []), schedule, reason, outcome, progress)
