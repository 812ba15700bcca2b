"""The two kinds of run a campaign holds: what each is, what it needs, where it lives.

A bed is dropped from its loose packing, or made from its parent bed (wetted, or relaxed to another
stiffness). An impact runs on its bed. Every executor (local threads, scheduler tasks) asks a run for
its `needs` (the bed that must be done first) and its `folder`, and hands it to
campaign/execution.execute; none tests the kind. This module holds the runs as data only, so planning
(campaign/plan.py) loads neither the renderer nor the analysis.

Its statepoint.json holds the payload its id is the hash of (`identity`), and the finished run records
the checksums of what it made, so a folder whose content is not the plan's run of its name is found
(campaign/integrity.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

from analysis.files import (
    BED_DATA,
    BED_RESTART,
    DUMP_BURIED,
    DUMP_FULL,
    DUMP_INCIDENT,
    DUMP_MOTION,
    DUMP_PAIRS,
    DUMP_SLEEPER_IDS,
    DUMP_SLEEPERS,
)

from .settings import Point, as_point

if TYPE_CHECKING:
    from .workspace import Workspace


class _Settled:
    """A run's typed settings (campaign/settings.py), built on first use and kept: planning a large sweep
    never pays for a view only the runs that execute read. (functools.cached_property writes the
    instance's __dict__, which a frozen dataclass allows.)"""

    point: dict[str, Any]

    @cached_property
    def settings(self) -> Point:
        return as_point(self.point)


@dataclass(frozen=True)
class BedRun(_Settled):
    """A settled bed; `parent` is the bed it is made from (its dry bed, or its soft-settled base)."""

    id: str
    index: int
    seed: int
    point: dict[str, Any]
    parent: BedRun | None = None
    kind: ClassVar[str] = "bed"
    deck: ClassVar[str] = "in.bed"
    template: ClassVar[str] = "bed.in.j2"
    outputs: ClassVar[tuple[str, ...]] = (BED_DATA, BED_RESTART)

    @property
    def needs(self) -> BedRun | None:
        return self.parent

    def chain(self) -> list[BedRun]:
        """This bed, then every bed it is made from: what preparing it takes, whole."""
        beds: list[BedRun] = []
        node: BedRun | None = self
        while node is not None:
            beds.append(node)
            node = node.parent
        return beds

    def folder(self, ws: Workspace) -> Path:
        return ws.bed_dir(self.id)

    def identity(self) -> dict[str, Any]:
        """What the id is the hash of: the bed point (with the sweep seed and bed index)."""
        return self.point

    def deck_inputs(self) -> dict[str, Any]:
        """What campaign/render.bed_context takes: the renderer sees plain values, not the run."""
        return {"point": self.settings, "run_id": self.id, "seed": self.seed,
                "parent_point": None if self.parent is None else self.parent.settings}


@dataclass(frozen=True)
class ImpactRun(_Settled):
    """One impact: a case (every setting but the repeat) at one repeat, on its bed."""

    id: str
    case_id: str
    repeat: int
    seed: int
    bed: BedRun
    point: dict[str, Any]
    case_identity: dict[str, Any]
    kind: ClassVar[str] = "impact"
    deck: ClassVar[str] = "in.impact"
    template: ClassVar[str] = "impact.in.j2"
    outputs: ClassVar[tuple[str, ...]] = (DUMP_FULL, DUMP_MOTION, DUMP_INCIDENT, DUMP_PAIRS, DUMP_SLEEPERS,
                                          DUMP_SLEEPER_IDS, DUMP_BURIED)

    @property
    def incident_velocity(self) -> float:
        return self.settings.impact.incident_velocity_m_s

    @property
    def moisture(self) -> float:
        return self.settings.liquid.moisture

    @property
    def needs(self) -> BedRun:
        return self.bed

    def folder(self, ws: Workspace) -> Path:
        return ws.impact_dir(self.id)

    def identity(self) -> dict[str, Any]:
        """What the ids are the hashes of: the case (sweep seed and run-defining settings), the repeat."""
        return {"case": self.case_identity, "repeat": self.repeat}

    def deck_inputs(self) -> dict[str, Any]:
        """What campaign/render.impact_context takes: the renderer sees plain values, not the run."""
        return {"point": self.settings, "run_id": self.id, "bed_id": self.bed.id, "seed": self.seed}


Run = BedRun | ImpactRun
