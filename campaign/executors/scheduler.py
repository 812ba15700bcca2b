"""The scheduler interface: what a batch system must do for the batch executor (executors/batch.py).

As row's `Scheduler` and snakemake's `RemoteExecutor`: a scheduler makes the scripts (the header of an
array's script and submit.sh, from templates/<name>/; the task itself is templates/arrays/task.sh.j2,
the same for all), submits them each after the arrays it waits for, lists which of its jobs are still
active, and cancels them. Writing the arrays, waiting, polling and its rate, and what the run folders
say at the end are the batch executor's, written once for every scheduler.

A scheduler is registered by name in executors/registry.py; its settings dataclass (executors/settings.py)
makes its `--<name>-*` flags.
"""

from __future__ import annotations

import re
import subprocess
import tempfile
from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, TextIO

from ..errors import EnvironmentProblem

if TYPE_CHECKING:
    from .arrays import ArrayFiles, ArrayJob


@dataclass(frozen=True)
class NoSettings:
    """A scheduler with nothing to set on the command line."""

    def problems(self) -> list[str]:
        return []


SUBMITTED = re.compile(r"^submitted \S+: job (\S+)$", re.M)
"""The line submit.sh prints for each array it submitted: the job ids `active` and `cancel` take."""


class Scheduler(ABC):
    name: ClassVar[str]
    """The --executor value, the folder of the scripts (<workspace>/<name>/), the flags' prefix."""
    title: ClassVar[str]
    summary: ClassVar[str]
    """What --executor <name> does, for --help."""
    Settings: ClassVar[type] = NoSettings
    task_variable: ClassVar[str]
    """The environment variable that holds an array task's index in its script."""
    job_variable: ClassVar[str]
    notes: ClassVar[str] = ""
    """What the user must know once the scripts are written (printed last)."""

    def __init__(self, settings: Any = None, jobs: int = 1):
        self.settings = self.Settings() if settings is None else settings
        self.jobs = jobs

    # ------------------------------------------------------------------------------ making the scripts

    def problems(self, root: Path) -> list[str]:
        """Why the scripts cannot be written for this workspace with these settings (each a line)."""
        return self.settings.problems()

    def max_tasks(self, query: bool) -> int | None:
        """The most tasks one array may have (None: no limit); `query`: may ask the cluster."""
        return None

    def context(self) -> dict[str, Any]:
        """What this scheduler's templates read besides the arrays."""
        return {"options": self.settings, "task_variable": self.task_variable, "job_variable": self.job_variable}

    def array_context(self, files: ArrayFiles, job: ArrayJob) -> dict[str, Any]:
        """What one array's script reads besides the array."""
        return {}

    def dependency(self, after: list[str]) -> str | None:
        """How submit.sh says "after these arrays" (their job ids in shell variables of their names)."""
        return None

    # ------------------------------------------------------------------------------------- submitting

    def submit_problem(self, files: ArrayFiles) -> str | None:
        """Why the arrays cannot be submitted from this machine, or None."""
        return None

    def submit(self, files: ArrayFiles, out: TextIO, err: TextIO) -> list[str]:
        """Run submit.sh, its output shown as it comes; the ids of the jobs it submitted."""
        with tempfile.TemporaryFile("w+") as errors, subprocess.Popen(
                ["bash", str(files.submit)], stdout=subprocess.PIPE, stderr=errors, text=True) as proc:
            shown = []
            for line in proc.stdout:
                out.write(line)
                out.flush()
                shown.append(line)
            proc.wait()
            errors.seek(0)
            if proc.returncode != 0:
                err.write(errors.read())
                raise EnvironmentProblem(f"submit.sh failed (exit {proc.returncode}); arrays submitted before "
                                         "the failure stay submitted")
        return SUBMITTED.findall("".join(shown))

    @abstractmethod
    def active(self, job_ids: list[str]) -> set[str] | None:
        """Which of the jobs are still pending or running; None if the scheduler cannot answer."""

    @abstractmethod
    def cancel(self, job_ids: list[str]) -> None:
        """Cancel the jobs (their running tasks get SIGTERM: run-one marks them terminated)."""
