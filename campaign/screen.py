"""A screen sweep as an ordinary Plan: every design row's runs, deduplicated by id.

Each design row (campaign/screen_design.py) is the sweep with the row's settings over its base, planned
as any sweep (campaign/plan.py). Bed seeds derive from the bed index and impact seeds from the repeat
alone, so every row hits the same seeded beds at the same impact points (paired); rows that differ only
in settings that shape no bed (roles NOT_BED) have the same bed ids and so share the beds themselves, and
runs two rows share (a wet-only setting on a dry point) are one run. The executors, `campaign status`,
resume and the failure records then work on the screen as on any campaign.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from .plan import BedRun, ImpactRun, Plan, make_plan
from .screen_design import DesignRow, design
from .spec import Sweep, rung_sweep


@dataclass
class ScreenPlan:
    plan: Plan
    membership: pd.DataFrame
    """One line per (design row, impact): row, run_id, repeat, incident_velocity_m_s, moisture."""
    rows: list[DesignRow]


def screen_plan(sweep: Sweep) -> ScreenPlan:
    """The union of every design row's plan (screen_plan_of)."""
    rows = design(sweep)
    return ScreenPlan(*screen_plan_of(sweep, rows), rows)


def screen_plan_of(sweep: Sweep, rows: list[DesignRow]) -> tuple[Plan, pd.DataFrame]:
    """The union of the rows' plans and the membership (one line per row and impact); impacts ordered
    by repeat, then row, so a screen stopped early holds whole impact points across the rows rather
    than whole rows."""
    beds: dict[str, BedRun] = {}
    impacts: dict[str, tuple[tuple[int, int], ImpactRun]] = {}
    members = []
    for row in rows:
        plan = make_plan(rung_sweep(sweep, row.settings))
        for bed in plan.beds:
            beds.setdefault(bed.id, bed)
        for run in plan.impacts:
            key = (run.repeat, row.index)
            if run.id not in impacts or key < impacts[run.id][0]:
                impacts[run.id] = (key, run)
            members.append({"row": row.index, "run_id": run.id, "repeat": run.repeat,
                            "incident_velocity_m_s": run.point["impact"]["incident_velocity_m_s"],
                            "moisture": run.point["liquid"]["moisture"]})
    ordered = [run for _, run in sorted(impacts.values(), key=lambda item: item[0])]
    merged = Plan(sweep=sweep, beds=list(beds.values()), impacts=ordered, axes={})
    return merged, pd.DataFrame(members)


def design_frame(rows: list[DesignRow]) -> pd.DataFrame:
    """tables/screen_design.csv: one line per parameter set, its part, trajectory and settings."""
    return pd.DataFrame([{"row": r.index, "part": r.part, "trajectory": r.group, **r.settings} for r in rows])
