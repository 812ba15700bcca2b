"""What a setting does beyond its value: the roles the planner, the ids and the convergence ladder read.

A role is declared where the setting is (campaign/spec.py: `Field(..., json_schema_extra=roles(...))`
on a field, `section_roles` on a section), never in a list far from it: a new setting that shapes no bed
or that only a wet bed reads says so in its own declaration, and plan.py, identity and the rung checks
follow. Forgetting a role in a hand-kept list used to re-key runs or share beds wrongly, silently.
"""

from __future__ import annotations

from typing import Any

WET_ONLY = "wet_only"
"""Read only on a wet bed (w > 0): a dry point drops it, so setting it re-keys no dry bed or impact."""

SLEEP_ONLY = "sleep_only"
"""Read only when grains fall asleep (shortcuts.sleep_after_impact_s): a point where none sleep drops it,
so a new setting of the sleep re-keys no run that has no sleep."""

NOT_BED = "not_bed"
"""Selects or uses a bed without changing it: impacts that differ only in it share their beds."""

NOT_BASE_BED = "not_base_bed"
"""Unused by a base bed (dropped dry and never relaxed): rungs that differ only in it share one base bed."""

NOT_RUN = "not_run"
"""Changes nothing that one impact computes (more repeats; an analysis definition applied to dumps)."""

RUNG = "rung"
"""A numerical setting: what the rungs of a convergence ladder may differ in (how, not what, is simulated)."""

RUNG_RESTRICTABLE = "rung_restrictable"
"""A physical axis a rung may restrict, to run an expensive rung on fewer points that still pair."""

ALL_ROLES = (WET_ONLY, SLEEP_ONLY, NOT_BED, NOT_BASE_BED, NOT_RUN, RUNG, RUNG_RESTRICTABLE)


def roles(*names: str) -> dict[str, Any]:
    """A field's roles, as pydantic's json_schema_extra (so the sweep schema a user reads shows them)."""
    unknown = [n for n in names if n not in ALL_ROLES]
    if unknown:
        raise ValueError(f"unknown role(s) {unknown}; known: {ALL_ROLES}")
    return {"roles": list(names)}
