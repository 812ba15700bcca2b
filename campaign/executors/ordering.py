"""The order the local executor starts ready runs in: longest remaining path first, so no core idles.

A campaign's runs form a forest: a base bed's drop, the beds made from it (relaxed, wetted), the
impacts on each bed. With `jobs` slots, starting the ready run whose longest chain of remaining work
(its own time plus the longest chain below it: its *level*) is the longest keeps every slot busy to the
end wherever the work allows: a long drop starts at once instead of behind short beds the plan lists
first, and when no bed's chain is longer than an impact's, the impacts of a ready bed go before the next
bed (list scheduling by level, HLFET). Ties go to the run with more work below it, then to the plan's
order (a convergence study orders its impacts by repeat, so that a study stopped early holds whole
pairs).

The times are estimates: the mean wall time of the workspace's finished runs of the same kind of work
(drop, relax, wet, impact) where there are any, else PRIOR_S. Only their ratios matter.

`simulate` plays an order through on given durations (what `make bench` projects, and what the tests
compare): the makespan and the idle core-seconds.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from .base import role

PRIOR_S = {"drop": 160.0, "relax": 35.0, "wet": 6.0, "impact": 4.4}
"""Wall seconds of each kind of work in the dun2022 campaign at -j 2 (issue 30, measured on 1b83e09:
drops 142-181 s, relaxations 22-48 s, wettings 5-7 s, impacts 4.4 s): the order's estimate until the
workspace has finished runs of that kind."""


def work_kind(run: Any) -> str:
    """What a run does, which sets its cost: impact, or a bed's drop (from its loose packing), relax
    (a settled bed brought to another stiffness) or wet (a dry bed given its liquid)."""
    return "impact" if role(run).counted else bed_work(run)


def bed_work(bed: Any) -> str:
    """What a bed run does: drop, relax or wet (work_kind of a bed)."""
    point = getattr(bed, "point", None) or {}
    if (point.get("liquid") or {}).get("moisture", 0) > 0:
        return "wet"
    return "relax" if getattr(bed, "parent", None) is not None else "drop"


def estimates(finished: Iterable[tuple[Any, dict]]) -> dict[str, float]:
    """Seconds per kind of work: the mean wall time of the finished runs given (run, status) of each
    kind (those taken from the bed store ran elsewhere and are left out), else PRIOR_S."""
    walls: dict[str, list[float]] = {}
    for run, status in finished:
        if status.get("wall_time_s") is not None and "from_store" not in status:
            walls.setdefault(work_kind(run), []).append(float(status["wall_time_s"]))
    return {kind: sum(walls[kind]) / len(walls[kind]) if walls.get(kind) else prior
            for kind, prior in PRIOR_S.items()}


def longest_first(runs: list[Any], duration: Callable[[Any], float]) -> Callable[[Any], tuple]:
    """The sort key of the order: longest level first, then the most work below, then the plan's order."""
    position = {r.id: i for i, r in enumerate(runs)}
    children: dict[str, list[Any]] = {}
    for run in runs:
        if run.needs is not None and run.needs.id in position:
            children.setdefault(run.needs.id, []).append(run)
    level: dict[str, float] = {}
    work: dict[str, float] = {}
    for run in reversed(_parents_first(runs, children)):
        below = children.get(run.id, [])
        level[run.id] = duration(run) + max((level[c.id] for c in below), default=0.0)
        work[run.id] = duration(run) + sum(work[c.id] for c in below)
    return lambda run: (-level[run.id], -work[run.id], position[run.id])


def plan_order(runs: list[Any]) -> Callable[[Any], tuple]:
    """The order before: beds first, then the plan's order (the makespan `simulate` compares against)."""
    position = {r.id: i for i, r in enumerate(runs)}
    return lambda run: (role(run).order, position[run.id])


def _parents_first(runs: list[Any], children: dict[str, list[Any]]) -> list[Any]:
    """The runs with every run before the runs that need it."""
    ids = {r.id for r in runs}
    out: list[Any] = []
    stack = [r for r in reversed(runs) if r.needs is None or r.needs.id not in ids]
    while stack:
        run = stack.pop()
        out.append(run)
        stack.extend(reversed(children.get(run.id, [])))
    return out


@dataclass(frozen=True)
class Simulated:
    makespan_s: float
    idle_core_s: float
    """Slot-seconds with no run in them before the last run ends: jobs x makespan - the runs' seconds."""
    starts: dict[str, float]


def simulate(runs: list[Any], duration: Callable[[Any], float], jobs: int,
             key: Callable[[Any], tuple]) -> Simulated:
    """Play the runs through `jobs` slots: whenever a slot is free, the ready run of the smallest key
    starts (a run is ready when what it needs is done or not among the runs)."""
    ids = {r.id for r in runs}
    waiting: dict[str, list[Any]] = {}
    ready: list[tuple[tuple, int, Any]] = []
    for i, run in enumerate(runs):
        if run.needs is not None and run.needs.id in ids:
            waiting.setdefault(run.needs.id, []).append(run)
        else:
            heapq.heappush(ready, (key(run), i, run))
    running: list[tuple[float, int, Any]] = []
    starts: dict[str, float] = {}
    now, count = 0.0, len(runs)
    while ready or running:
        while ready and len(running) < jobs:
            _, i, run = heapq.heappop(ready)
            starts[run.id] = now
            heapq.heappush(running, (now + duration(run), i, run))
        now, _, done = heapq.heappop(running)
        for child in waiting.pop(done.id, []):
            count += 1
            heapq.heappush(ready, (key(child), count, child))
    return Simulated(now, jobs * now - sum(duration(r) for r in runs), starts)
