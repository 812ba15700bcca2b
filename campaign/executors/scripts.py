"""The job scripts of one submission: the arrays of executors/arrays.py rendered for one scheduler.

Each array's script is the scheduler's header (templates/<scheduler>/array.sh.j2) around the task every
scheduler runs alike (templates/arrays/task.sh.j2: line task+1 of the .ids file, then `campaign run-one`);
submit.sh (templates/<scheduler>/submit.sh.j2) submits the arrays in order, each after those it waits for.
"""

from __future__ import annotations

import os
import shlex
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import jinja2

from ..workspace import atomic_write_text
from .arrays import ArrayFiles, plan_arrays, split_arrays

if TYPE_CHECKING:
    from ..plan import Plan
    from ..workspace import Workspace
    from .scheduler import Scheduler


def _templates(scheduler: str) -> jinja2.Environment:
    """templates/<scheduler>/ for the headers and submit.sh, templates/arrays/ for what every task does."""
    from ..render import TEMPLATE_DIR

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader([str(TEMPLATE_DIR / scheduler), str(TEMPLATE_DIR / "arrays")]),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False,
    )
    env.filters["q"] = lambda value: shlex.quote(str(value))
    return env


def write_scripts(plan: Plan, ws: Workspace, sweep_text: str, scheduler: Scheduler,
                  python: str = sys.executable, query: bool = False, tables_command: str = "report",
                  runs_per_task: int = 1, bed_store: str | None = None) -> ArrayFiles:
    """Write <workspace>/<scheduler>/ for the unfinished runs of `plan`; `ws.root` must be absolute.
    `query`: the scheduler may ask its cluster for its limits (when the arrays are submitted from here);
    `tables_command` is the campaign command submit.sh names for the tables (shell-quoted words);
    `runs_per_task`: impacts one task of the impacts array runs one after the other;
    `bed_store` the --bed-store every task gets (None: none given, each task resolves its own).

    Scripts and ids files of arrays that are not needed this time are removed, so submit.sh and the
    folder only ever describe the current set.
    """
    root = ws.root
    if not root.is_absolute():
        raise ValueError(f"{root}: the workspace must be an absolute path in job scripts")
    files = ArrayFiles(root / scheduler.name, split_arrays(plan_arrays(plan, ws, runs_per_task),
                                                                  scheduler.max_tasks(query)))
    files.logs.mkdir(parents=True, exist_ok=True)  # SLURM does not create the --output folder
    atomic_write_text(files.sweep, sweep_text)
    for stale in [*files.folder.glob("*.sh"), *files.folder.glob("*.ids")]:
        stale.unlink(missing_ok=True)
    if not files.jobs:
        return files
    env = _templates(scheduler.name)
    common = {"sweep_name": plan.sweep.name, "python": python, "sweep": files.sweep, "workspace": root,
              "tables_command": tables_command, "logs": files.logs, "bed_store": bed_store, **scheduler.context()}
    for job in files.jobs:
        atomic_write_text(files.ids(job.name), "".join(f"{i}\n" for i in job.ids))
        _executable(files.script(job.name), env.get_template("array.sh.j2").render(
            **common, job=job, ids_path=files.ids(job.name), **scheduler.array_context(files, job)))
    _executable(files.submit, env.get_template("submit.sh.j2").render(
        **common, jobs=[{"name": j.name, "script": files.script(j.name), "tasks": j.tasks, "after": j.after,
                         "dependency": scheduler.dependency(j.after)} for j in files.jobs]))
    return files


def _executable(path: Path, text: str) -> None:
    atomic_write_text(path, text)
    os.chmod(path, 0o755)
