"""Job arrays: which unfinished runs go into which array, what each waits for, and their files.

Any scheduler runs the same arrays (executors/scheduler.py): one task per unfinished run, its id on line
task+1 of the array's `.ids` file, the task calling `campaign run-one` (executors/run_one.py). Beds go
into arrays by how many unfinished beds they wait for (dry beds, then the beds made from them), impacts
into one, and a convergence study's faithful impacts (half an hour or more each) into impacts_faithful,
which has its own time limit; an array waits for the arrays that hold the beds its runs need. What a
scheduler adds is the header of an array's script and the submit.sh that submits them in order
(executors/scripts.py).

`--runs-per-task N` batches the impacts array only: task i runs lines i*N+1 to i*N+N of impacts.ids one
after the other (schedulers rate-limit many tasks of a few seconds each). Beds are never batched (a bed
takes minutes, and the impacts it feeds are in a later array), nor are faithful impacts.

    <workspace>/<scheduler>/
        sweep.yaml                   the sweep file as submitted (executors/snapshot.py)
        beds_dry.sh  beds_dry.ids    one array task per unfinished dry bed
        beds_wet.sh  beds_wet.ids    one per unfinished wet bed; after the dry array if a parent is in it
        impacts.sh   impacts.ids     one per --runs-per-task unfinished impacts; after the bed arrays
                                     its beds are in
        impacts_faithful.sh/.ids     one per unfinished impact of a study's faithful rung
        submit.sh                    submits each array after the arrays it waits for
        logs/<array>_<jobid>_<task>.out
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from ..converge import reference_impacts
from ..integrity import is_done

if TYPE_CHECKING:
    from ..plan import Plan
    from ..runs import BedRun
    from ..workspace import Workspace

ARRAYS = ("beds_dry", "beds_wet", "impacts")
"""The array jobs of a sweep whose beds are dry, then wet; soft-settled sweeps add beds_stage<d>, a
convergence study impacts_faithful."""

GROUPS = ("beds", "impacts", "faithful")
"""What an array holds, for its time limit: beds, impacts, or a study's faithful impacts."""

MAX_RUNS_PER_TASK = 10_000
"""The most runs one batched task may hold (--runs-per-task)."""


def runs_per_task_problem(n: object) -> str | None:
    """Why `n` cannot be --runs-per-task (None: it can)."""
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_RUNS_PER_TASK:
        return (f"--runs-per-task {n!r}: how many impacts one array task runs one after the other, a whole number "
                f"from 1 to {MAX_RUNS_PER_TASK}")
    return None


@dataclass
class ArrayJob:
    """One job array: its runs (in plan order, `per_task` to a task) and the arrays it waits for."""

    name: str
    kind: str  # "bed" or "impact": the run-one flag
    title: str
    ids: list[str]
    after: list[str] = field(default_factory=list)
    group: str = "impacts"
    """One of GROUPS: which time limit the array's tasks get."""
    per_task: int = 1
    """Runs one task runs one after the other."""

    @property
    def tasks(self) -> int:
        return -(-len(self.ids) // self.per_task)


def _depth(bed: BedRun, pending: set[str]) -> int:
    """How many unfinished beds this bed waits for, one after the other (0: it can start now)."""
    need = bed.needs
    return 0 if need is None or need.id not in pending else 1 + _depth(need, pending)


def _bed_array_name(depth: int, beds: list[BedRun], taken: set[str]) -> str:
    """beds_dry or beds_wet when every bed of the array is dry or wet (the arrays of a sweep whose beds
    are dry, then wetted); beds_stage<d> for other stages (a soft-settled sweep's relaxed beds)."""
    wet = {b.settings.wet for b in beds}
    if wet == {False} and "beds_dry" not in taken:
        return "beds_dry"
    if wet == {True} and "beds_wet" not in taken:
        return "beds_wet"
    return f"beds_stage{depth}"


def plan_arrays(plan: Plan, ws: Workspace, runs_per_task: int = 1) -> list[ArrayJob]:
    """The arrays the unfinished runs of `plan` need, with their dependencies: beds by how many
    unfinished beds they wait for, then the impacts (`runs_per_task` to a task), then a study's faithful
    ones (one to a task); each array waits for the arrays its runs need."""
    beds = [b for b in plan.beds if not is_done(ws, b)]
    pending = {b.id for b in beds}
    by_depth: dict[int, list[BedRun]] = {}
    for bed in beds:
        by_depth.setdefault(_depth(bed, pending), []).append(bed)
    array_of: dict[str, str] = {}
    jobs: list[ArrayJob] = []
    for depth in sorted(by_depth):
        group = by_depth[depth]
        name = _bed_array_name(depth, group, {j.name for j in jobs})
        title = {"beds_dry": "dry beds", "beds_wet": "wet beds"}.get(name, f"beds made from stage {depth - 1}")
        jobs.append(ArrayJob(name, "bed", title, [b.id for b in group], _after(group, array_of, jobs), "beds"))
        array_of.update({b.id: name for b in group})
    faithful = reference_impacts(plan.sweep) or set()
    impacts = [r for r in plan.impacts if not is_done(ws, r)]
    for name, title, group, runs, per_task in (
            ("impacts", "impacts", "impacts", [r for r in impacts if r.id not in faithful], runs_per_task),
            ("impacts_faithful", "the faithful rung's impacts", "faithful", [r for r in impacts if r.id in faithful], 1)):
        if runs:
            jobs.append(ArrayJob(name, "impact", title, [r.id for r in runs], _after(runs, array_of, jobs), group,
                                 per_task))
    return jobs


def split_arrays(jobs: list[ArrayJob], max_tasks: int | None) -> list[ArrayJob]:
    """Arrays with more tasks than the scheduler allows, cut into parts `<name>_part<k>` with the same
    dependencies; an array that waited for a split one waits for all its parts. None: no limit."""
    parts: dict[str, list[str]] = {}
    out: list[ArrayJob] = []
    for job in jobs:
        after = [p for a in job.after for p in parts.get(a, [a])]
        if max_tasks is None or job.tasks <= max_tasks:
            parts[job.name] = [job.name]
            out.append(replace(job, after=after))
            continue
        size = max_tasks * job.per_task
        chunks = [job.ids[i:i + size] for i in range(0, len(job.ids), size)]
        names = [f"{job.name}_part{k + 1}" for k in range(len(chunks))]
        parts[job.name] = names
        out += [replace(job, name=n, title=f"{job.title} (part {k + 1} of {len(chunks)})", ids=c, after=after)
                for k, (n, c) in enumerate(zip(names, chunks))]
    return out


def _after(runs: list, array_of: dict[str, str], jobs: list[ArrayJob]) -> list[str]:
    needed = {array_of[r.needs.id] for r in runs if r.needs is not None and r.needs.id in array_of}
    return [j.name for j in jobs if j.name in needed]


@dataclass
class ArrayFiles:
    """The files of one submission: <workspace>/<scheduler name>/."""

    folder: Path
    jobs: list[ArrayJob]

    def script(self, name: str) -> Path:
        return self.folder / f"{name}.sh"

    def ids(self, name: str) -> Path:
        return self.folder / f"{name}.ids"

    @property
    def submit(self) -> Path:
        return self.folder / "submit.sh"

    @property
    def sweep(self) -> Path:
        return self.folder / "sweep.yaml"

    @property
    def logs(self) -> Path:
        return self.folder / "logs"
