"""The executors by name: what `--executor` may be, the flags each brings, and the executor a command
line asks for. The CLI and the commands look schedulers up here and name none themselves.

A new scheduler is one module (a Scheduler with its settings dataclass), its templates, and one entry
in `SCHEDULERS`.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import UsageError
from .scheduler import Scheduler
from .settings import add_flags, given_flags, settings_from
from .shell import ShellScheduler
from .slurm import SlurmScheduler

if TYPE_CHECKING:
    from .base import Executor

LOCAL = "local"
"""The executor that runs LIGGGHTS processes in this process's threads (executors/local.py)."""

SCHEDULERS: dict[str, type[Scheduler]] = {s.name: s for s in (SlurmScheduler, ShellScheduler)}
EXECUTORS = [LOCAL, *SCHEDULERS]


def add_executor_arguments(sp: argparse.ArgumentParser, tables: str) -> None:
    """--executor, --submit, every scheduler's own flags, --wait; `tables` is the command that builds
    the tables after a scheduler's jobs (for --help)."""
    kinds = "; ".join(f"{name}: {cls.summary}" for name, cls in SCHEDULERS.items())
    sp.add_argument("--executor", choices=EXECUTORS, default=LOCAL,
                    help=f"{LOCAL}: LIGGGHTS processes on this machine (default); {kinds}; then `{tables}` "
                    "builds the tables")
    sp.add_argument("--submit", action="store_true",
                    help=f"with --executor {' or '.join(SCHEDULERS)}: submit the arrays (SLURM needs sbatch)")
    sp.add_argument("--runs-per-task", metavar="N", type=int, default=None,
                    help="with a scheduler: each task of the impacts array runs N impacts one after the other "
                    "(default 1); a failed one is recorded and the next one runs; beds and a study's faithful "
                    "impacts keep one run a task")
    for name, cls in SCHEDULERS.items():
        add_flags(sp, name, cls.Settings)
    sp.add_argument("--wait", action="store_true",
                    help="with --submit: follow the jobs to the end, then build the tables (exit codes as a local run)")


def _refuse_misplaced(args: argparse.Namespace) -> None:
    """A scheduler's flags need that scheduler; --submit and --wait need one."""
    common = [f for f, on in (("--submit", args.submit), ("--wait", args.wait),
                              ("--runs-per-task", args.runs_per_task is not None)) if on]
    for name, cls in SCHEDULERS.items():
        given = given_flags(args, name, cls.Settings) if name != args.executor else []
        if given and args.executor == LOCAL:
            given += common
        if given:
            raise UsageError(f"{', '.join(given)} {'need' if len(given) > 1 else 'needs'} --executor {name}")
    if common and args.executor == LOCAL:
        raise UsageError(f"{', '.join(common)} {'need' if len(common) > 1 else 'needs'} a scheduler: "
                         f"--executor {' or '.join(SCHEDULERS)}")
    if args.wait and not args.submit:
        raise UsageError("--wait follows submitted jobs: it needs --submit")


def executor_for(args: argparse.Namespace, sweep_file: Path, tables_command: str = "report") -> Executor:
    """The executor the command line asks for; `tables_command` is what builds the tables once a
    scheduler's jobs are done (printed as the next step)."""
    _refuse_misplaced(args)
    if args.executor == LOCAL:
        from .local import LocalExecutor

        return LocalExecutor(jobs=args.jobs)
    from .batch import BatchExecutor

    cls = SCHEDULERS[args.executor]
    scheduler = cls(settings_from(args, cls.name, cls.Settings), jobs=args.jobs)
    return BatchExecutor(scheduler, sweep_file=sweep_file, submit=args.submit, wait=args.wait,
                         tables_command=tables_command,
                         runs_per_task=1 if args.runs_per_task is None else args.runs_per_task,
                         bed_store=getattr(args, "bed_store", None))
