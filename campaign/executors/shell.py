"""The shell scheduler: the same job arrays, run on this machine by bash, each after those it waits for.

As row's bash scheduler: `--executor shell` writes <workspace>/shell/ (executors/arrays.py) with
templates/shell/, and submit.sh runs the arrays in their order (an array comes after every array it
waits for), each array's tasks -j at a time (xargs -P), every task `campaign run-one` as on a cluster.
A failed task does not stop the arrays after it (SLURM's afterany). Submitting runs the arrays to their
end before it returns, so no job of this scheduler is ever active afterwards and there is nothing left
to cancel: it is how a scheduler's scripts are run and tested without a cluster.
"""

from __future__ import annotations

from typing import Any

from .scheduler import Scheduler


class ShellScheduler(Scheduler):
    name = "shell"
    title = "shell"
    summary = ("write the same job arrays into <workspace>/shell/ (and, with --submit, run them here with bash, "
               "-j tasks at a time)")
    task_variable = "CAMPAIGN_TASK_ID"
    job_variable = "CAMPAIGN_JOB_ID"

    def context(self) -> dict[str, Any]:
        return {**super().context(), "parallel": self.jobs}

    def active(self, job_ids: list[str]) -> set[str] | None:
        """None of them: submit.sh ran every array to its end before submitting returned."""
        return set()

    def cancel(self, job_ids: list[str]) -> None:
        """Nothing to cancel once submitting has returned (a Ctrl-C while it runs stops the tasks)."""
