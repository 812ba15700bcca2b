"""What SLURM says about the tasks of runs whose folder says running (`campaign status`).

A run-one task records its SLURM job in the run's status.json (campaign/jobtag.py). A task killed
without SIGTERM (out of memory, a node failure, `scancel --signal=KILL`) leaves the folder saying
running; seen from another host no process can be checked, so the scheduler is asked: `sacct` (which
keeps every job the accounting database holds), else `squeue --states=all` (which forgets a job
MinJobAge seconds after it ended, 300 s by default). A job that SLURM lists in a state that has ended,
or no longer knows, is dead, and its run is shown as lost: `campaign run` runs it again.

When neither command is on PATH, or neither answers, nothing is said and status is as without SLURM.
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass

ALIVE = frozenset({"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUED", "REQUEUE_FED",
                   "REQUEUE_HOLD", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED", "RESV_DEL_HOLD"})
"""SLURM job states in which the task may still run (or will run again): its run is not lost. Every
other state (COMPLETED, FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, BOOT_FAIL, DEADLINE,
PREEMPTED, ...) has ended: a run still marked running in it was killed before it could say so."""

NOT_KNOWN = "not known"
"""What a job SLURM does not list is shown as (squeue forgets ended jobs after MinJobAge)."""

TIMEOUT_S = 30
"""How long one sacct or squeue may take before status goes on without it."""


@dataclass(frozen=True)
class TaskState:
    """What SLURM says about one recorded task."""

    job: str
    """<array job>_<task>, or a job id, as recorded (campaign/jobtag.py)."""
    state: str
    """SLURM's state (its first word: "CANCELLED by 0" is CANCELLED), or NOT_KNOWN."""
    source: str
    """The command that said it: sacct or squeue."""

    @property
    def alive(self) -> bool:
        return self.state in ALIVE

    def shown(self) -> str:
        """The line of `campaign status` about this task."""
        if self.alive:
            return f"running (slurm job {self.job} {self.state})"
        return (f"slurm says {self.state} ({self.source}, job {self.job}): the task is dead, `campaign run` "
                "will redo it")


def parse_states(text: str) -> dict[str, str]:
    """`JOBID|STATE` lines (sacct -P -o JobID,State, squeue -o '%i|%T') as {job: state}. The state's first
    word only; a job's steps (12_3.batch, 12_3.0) are left out: the job's own line says how it ended."""
    states: dict[str, str] = {}
    for line in text.splitlines():
        job, sep, state = line.strip().partition("|")
        if not sep or not job or "." in job or not state.strip():
            continue
        states.setdefault(job.strip(), state.split()[0].rstrip("+").upper())
    return states


def _ask(command: list[str]) -> str | None:
    """The command's output, or None when it is not there, fails (sacct without accounting storage
    exits 1) or does not answer in time."""
    if shutil.which(command[0]) is None:
        return None
    try:
        result = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT_S)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if result.returncode != 0:
        # squeue refuses a list of only jobs it has forgotten: then none of them is known
        return "" if command[0] == "squeue" and "Invalid job id" in result.stderr else None
    return result.stdout


def slurm_states(jobs: list[str]) -> dict[str, TaskState] | None:
    """What SLURM says about each job (<array job>_<task> or job id); None when it cannot be asked."""
    if not jobs:
        return {}
    listed = ",".join(sorted(set(jobs)))
    for source, command in (("sacct", ["sacct", "-n", "-X", "-P", "-o", "JobID,State", "-j", listed]),
                            ("squeue", ["squeue", "-h", "--states=all", "-o", "%i|%T", "-j", listed])):
        text = _ask(command)
        if text is not None:
            states = parse_states(text)
            return {job: TaskState(job, states.get(job, NOT_KNOWN), source) for job in jobs}
    return None
