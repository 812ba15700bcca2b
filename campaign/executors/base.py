"""What every executor is: something that runs the unfinished runs of a plan in a workspace.

As submitit's `Executor`: the local executor (a thread pool of LIGGGHTS processes, executors/local.py)
and the batch executor (job arrays handed to a scheduler, executors/batch.py, with one module per
scheduler: slurm.py, shell.py) implement `Executor.run`; each asks a run what it needs and lets it
execute itself (campaign/runs.py). What an executor does differently with a bed and an impact is in
one table here, `ROLES`, so that no executor tests a run's kind.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar, Protocol

from ..derive import bed_step_problems, numerics_problems
from ..errors import SpecError
from ..integrity import is_done
from ..liquid import bridge_volume_problems
from ..lubrication import viscous_timestep_problems
from ..runs import Run

if TYPE_CHECKING:
    from ..plan import Plan
    from ..workspace import Workspace


@dataclass(frozen=True)
class Role:
    """What an executor does with one kind of run, so that none tests `run.kind` itself."""

    order: int
    """Runs of a lower order go first: impacts wait on beds."""
    failed: str
    """The CampaignOutcome list a failed run of this kind goes to."""
    counted: bool
    """Whether a done run counts in CampaignOutcome.impacts_done."""
    waiting: str
    """What a run of this kind is called when it waits for a bed (`campaign run-one`'s refusal)."""


ROLES = {"bed": Role(0, "beds_failed", False, "wet bed"),
         "impact": Role(1, "impacts_failed", True, "impact")}


def role(run) -> Role:
    return ROLES[run.kind]


@dataclass
class CampaignOutcome:
    """How one `Executor.run` went. `finished` is false when the runs were handed to a scheduler that
    runs them later (SLURM without --wait): then nothing can be said about them yet."""

    beds_failed: list[str] = field(default_factory=list)
    impacts_failed: list[str] = field(default_factory=list)
    impacts_done: int = 0
    tool_time_s: float = 0.0
    """Wall seconds the tool spent preparing, checking and analysing the runs it ran (not LIGGGHTS)."""
    finished: bool = True
    beds_settled: int = 0
    """Beds LIGGGHTS made in this run."""
    beds_from_store: int = 0
    """Beds taken from the bed store instead of settled (campaign/bedstore.py)."""

    @property
    def ok(self) -> bool:
        return not self.beds_failed and not self.impacts_failed

    def book(self, run, ok: bool, from_store: bool = False) -> None:
        """Count one run that ended: done (a bed settled or taken from the store), or failed into the
        list of its kind."""
        if not ok:
            getattr(self, role(run).failed).append(run.id)
        elif role(run).counted:
            self.impacts_done += 1
        else:
            self.beds_from_store += from_store
            self.beds_settled += not from_store


class Executor(Protocol):
    in_process: ClassVar[bool]
    """True: the runs run in this process, under the command's lock of the workspace (local threads);
    False: they are handed to a scheduler whose tasks lock the workspace themselves."""

    def run(self, plan: Plan, ws: Workspace) -> CampaignOutcome:
        """Run every unfinished bed and impact of the plan; finished runs are left alone."""
        ...


def preflight(plan: Plan) -> None:
    """Every point must be runnable before the first process starts; all reasons at once: each impact's
    numerics (derive.numerics_problems), then each bed deck's step counts (derive.bed_step_problems: a
    bed point has its own time step, and a bed relaxed from a parent goes through its stiffness stages), and
    each wet run's time step against its bridges' viscous drag (lubrication.viscous_timestep_problems)."""
    problems: list[str] = []
    for run in plan.impacts:
        for line in (numerics_problems(run.point) + bridge_volume_problems(run.point)
                     + viscous_timestep_problems(run.point)):
            if line not in problems:
                problems.append(line)
    for bed in plan.beds:
        parent = None if bed.parent is None else bed.parent.point
        for line in (bed_step_problems(bed.point, relaxed=bed.parent is not None, parent_point=parent)
                     + bridge_volume_problems(bed.point)
                     + viscous_timestep_problems(bed.point, relaxed=bed.parent is not None)):
            if line not in problems:
                problems.append(line)
    if problems:
        raise SpecError(problems)


def unfinished(plan: Plan, ws: Workspace) -> list[Run]:
    """The runs still to do, beds first (in plan order), then impacts."""
    return [r for r in [*plan.beds, *plan.impacts] if not is_done(ws, r)]
