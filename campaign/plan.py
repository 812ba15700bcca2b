"""From a validated sweep to the runs it means: settled beds, and impacts on them, with stable ids.

A *point* is one full set of scalar settings (a nested dict, section -> field -> value); its id is the
hash of its identity (campaign/identity.py), so a changed setting is a new run and an unchanged one is
never run twice. Beds depend only on the settings that shape a bed, so impacts that differ in V_in (or
anything else of the impact) share beds.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from analysis.sequential import SequentialRule

from .derive import base_bed_characteristic_velocity_m_s, simulated_youngs_pa
from .identity import derived_seed, point_id
from .roles import NOT_BASE_BED, NOT_BED, NOT_RUN, SLEEP_ONLY, WET_ONLY
from .runs import BedRun, ImpactRun
from .settings import as_point
from .spec import SECTIONS, Sweep, adaptive_rule, fields_with, sections_with

DRY_UNUSED_FIELDS = fields_with(WET_ONLY)
"""Settings only a wet bed uses: a dry point drops them, so setting them re-keys no dry bed or impact
(a dry point's liquid block is w = 0 alone)."""

SLEEPLESS_UNUSED_FIELDS = fields_with(SLEEP_ONLY)
"""Settings only grains that fall asleep use: a point where none sleep drops them, so adding one re-keys no
run without sleep."""

DRY_UNUSED_BED_FIELDS = tuple(f for s, f in DRY_UNUSED_FIELDS if s == "bed")

BED_SECTIONS = tuple(s for s in SECTIONS if s not in sections_with(NOT_BED))
"""Settings a settled bed depends on (the impact, output and analysis blocks do not shape it)."""

BED_EXCLUDED_FIELDS = set(fields_with(NOT_BED, BED_SECTIONS))
"""Settings that select or use beds without changing one: impacts that differ only in these share beds."""

IMPACT_SEED_STREAM = 1
BED_SEED_STREAM = 2


@dataclass
class Plan:
    sweep: Sweep
    beds: list[BedRun] = field(default_factory=list)
    impacts: list[ImpactRun] = field(default_factory=list)
    axes: dict[str, list[Any]] = field(default_factory=dict)
    planning_s: float = 0.0
    """Wall seconds make_plan took (part of the tool's own work in a campaign)."""

    def impacts_on(self, bed_id: str) -> list[ImpactRun]:
        return [i for i in self.impacts if i.bed.id == bed_id]


def _sections(sweep: Sweep) -> dict[str, dict[str, Any]]:
    return {s: getattr(sweep, s).model_dump() for s in SECTIONS}


def sweep_axes(sweep: Sweep) -> dict[str, list[Any]]:
    """Every setting given as a list of two or more values, as 'section.field' -> values."""
    axes = {}
    for section, block in _sections(sweep).items():
        for name, value in block.items():
            if isinstance(value, list) and len(value) > 1:
                axes[f"{section}.{name}"] = value
    return axes


def _scalar_base(sweep: Sweep) -> dict[str, dict[str, Any]]:
    return {
        section: {k: (v[0] if isinstance(v, list) else v) for k, v in block.items()}
        for section, block in _sections(sweep).items()
    }


def case_points(sweep: Sweep) -> Iterator[dict[str, dict[str, Any]]]:
    """The Cartesian product of the axes, then the explicit extra cases, each as a scalar point."""
    base = _scalar_base(sweep)
    axes = sweep_axes(sweep)
    for combo in itertools.product(*axes.values()):
        point = {s: dict(b) for s, b in base.items()}
        for key, value in zip(axes, combo):
            section, name = key.split(".")
            point[section][name] = value
        yield point
    for case in sweep.extra_cases:
        point = {s: dict(b) for s, b in base.items()}
        for key, value in case.items():
            section, name = key.split(".")
            point[section][name] = value
        yield point


def dry_point(point: dict[str, Any]) -> dict[str, Any]:
    """The point's dry form: its liquid block is `moisture = 0` alone and its wet-only settings are left
    out, so dry runs that differ only in what acts on a wet bed are one run (campaign/settings.py reads
    what is left out as its default)."""
    dry = {s: ({k: v for k, v in b.items() if (s, k) not in DRY_UNUSED_FIELDS} if isinstance(b, dict) else b)
           for s, b in point.items()}
    dry["liquid"] = {"moisture": 0.0}
    return dry


def _resolve(point: dict[str, dict[str, Any]], largest_velocity: float) -> dict[str, dict[str, Any]]:
    """Fill the settings whose null means 'derived from the others', so the id sees real numbers; a dry
    point in its dry form (dry_point); a point where no grain sleeps without its sleep-only settings."""
    if point["liquid"]["moisture"] == 0:
        point = dry_point(point)
    if point["shortcuts"]["sleep_after_impact_s"] is None:
        point["shortcuts"] = {k: v for k, v in point["shortcuts"].items()
                              if ("shortcuts", k) not in SLEEPLESS_UNUSED_FIELDS}
    numerics, impact = point["numerics"], point["impact"]
    if numerics["characteristic_velocity_m_s"] is None:
        numerics["characteristic_velocity_m_s"] = largest_velocity
    if impact["incident_diameter_m"] is None:
        impact["incident_diameter_m"] = point["grains"]["diameter_mean_m"]
    return point


RUN_EXCLUDED_FIELDS = {(s, f) for s, f in fields_with(NOT_RUN) if s not in sections_with(NOT_RUN)}
"""Settings that do not change what one impact computes: more repeats keep the finished ones."""

RUN_EXCLUDED_SECTIONS = set(sections_with(NOT_RUN))
"""Analysis definitions are applied to finished dumps; changing them reruns no simulation."""


def run_defining(point: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {
        s: {k: v for k, v in block.items() if (s, k) not in RUN_EXCLUDED_FIELDS}
        for s, block in point.items() if s not in RUN_EXCLUDED_SECTIONS
    }


def bed_point(point: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {
        s: {k: v for k, v in point[s].items() if (s, k) not in BED_EXCLUDED_FIELDS}
        for s in BED_SECTIONS
    }


BASE_BED_UNUSED_FIELDS = (*DRY_UNUSED_BED_FIELDS, *(f for _, f in fields_with(NOT_BASE_BED, ("bed",))))
"""Bed settings a base bed, dropped dry and never relaxed, does not use: rungs that differ only in
them share one base bed (one drop, one packing) instead of dropping the same grains again."""


def settle_numerics(point: dict[str, Any]) -> dict[str, Any]:
    """The numerics of the base bed a soft-settled point's beds are relaxed from: the settle stiffness and
    what the spring also depends on, so every impact stiffness (every rung) starts from one packing."""
    settings = as_point(point)
    out = {"stiffness_policy": "reduced", "reduced_youngs_modulus_pa": settings.bed.settle_youngs_modulus_pa,
           "characteristic_velocity_m_s": base_bed_characteristic_velocity_m_s(settings)}
    # the base bed settles under the point's own contact law (hooke's, the default, left out as ids leave it)
    if settings.numerics.contact_law != "hooke":
        out["contact_law"] = settings.numerics.contact_law
    return out


def settle_point(point: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """The dry point of the base bed a point's beds are relaxed from, when the sweep settles soft: its
    numerics are settle_numerics, its bed settings what a base bed uses."""
    base = dry_point(point)
    base["bed"] = {k: v for k, v in base["bed"].items() if k not in BASE_BED_UNUSED_FIELDS}
    base["numerics"] = settle_numerics(point)
    return base


def _add_bed(beds: dict[str, BedRun], sweep: Sweep, bed_index: int, point: dict[str, Any]) -> str:
    """Register the bed this point and bed index use (and the beds it is made from); return its id.

    A wet bed prepared by relax_dry is made from the dry bed of the same seed and stiffness; with a
    settle stiffness, a dry bed at another stiffness is relaxed from the soft-settled base bed, and a
    dry bed at the settle stiffness is the base bed itself.
    """
    settings = as_point(point)
    wet, settle_e = settings.wet, settings.bed.settle_youngs_modulus_pa
    is_base = settle_e is not None and point["numerics"] == settle_numerics(point)
    if not wet and settle_e is not None and not is_base:
        same_spring = (simulated_youngs_pa(settings) == settle_e and settings.numerics.characteristic_velocity_m_s
                       == base_bed_characteristic_velocity_m_s(settings))
        if same_spring:
            return _add_bed(beds, sweep, bed_index, settle_point(point))
    bpoint = {"sweep_seed": sweep.seed, "bed_index": bed_index, **bed_point(point)}
    bid = point_id(bpoint)
    if bid in beds:
        return bid
    parent = None
    if wet and settings.bed.wet_preparation == "relax_dry":
        parent = beds[_add_bed(beds, sweep, bed_index, dry_point(point))]
    elif not wet and settle_e is not None and not is_base:
        parent = beds[_add_bed(beds, sweep, bed_index, settle_point(point))]
    beds[bid] = BedRun(id=bid, index=bed_index, seed=derived_seed(sweep.seed, BED_SEED_STREAM, bed_index),
                       point=bpoint, parent=parent)
    return bid


def largest_velocity_m_s(sweep: Sweep) -> float:
    """The largest V_in of any point (the axis's values and the extra cases'): the default spring's."""
    key = "impact.incident_velocity_m_s"
    return max([*sweep.impact.incident_velocity_m_s, *(c[key] for c in sweep.extra_cases if key in c)])


def _sequential(repeats: Any) -> SequentialRule | None:
    rule = adaptive_rule(repeats)
    return None if rule is None else SequentialRule(rule.max_points, rule.rounds)


def bed_index_of(repeat: int, bed_count: int, repeats: Any) -> int:
    """The bed a case's impact point `repeat` lands on: repeat mod bed.count; under an adaptive rule each
    round's new points go to bed.count beds of their own (points on one bed share its surface, so a
    round that reused round 1's beds would add less information than its count says)."""
    rule = _sequential(repeats)
    if rule is None:
        return repeat % bed_count
    round_ = next(k for k in range(1, rule.rounds + 1) if repeat < rule.points_after(k))
    return bed_count * (round_ - 1) + (repeat - rule.points_after(round_ - 1)) % bed_count


def points_of_case(repeats: Any, case_id: str, points: Mapping[str, int] | None) -> int:
    """How many impact points a case has in this plan: its repeats; under an adaptive rule the count its
    rounds have reached (`points`, from the workspace's adaptive.json), else the first round's."""
    rule = _sequential(repeats)
    if rule is None:
        return repeats
    return min((points or {}).get(case_id, rule.points_after(1)), rule.max_points)


def make_plan(sweep: Sweep, points: Mapping[str, int] | None = None) -> Plan:
    """All beds and impacts of a sweep, deduplicated by id, in a stable order. `points`: per case id, the
    impact points an adaptive sweep's rounds have reached (campaign/adaptive.py); ignored otherwise."""
    start = time.monotonic()
    largest_velocity = largest_velocity_m_s(sweep)
    plan = Plan(sweep=sweep, axes=sweep_axes(sweep))
    beds: dict[str, BedRun] = {}
    seen_impacts: set[str] = set()
    for point in case_points(sweep):
        point = _resolve(point, largest_velocity)
        case_identity = {"sweep_seed": sweep.seed, **run_defining(point)}
        case_id = point_id(case_identity)
        bed_ids: dict[int, str] = {}  # a case's repeats on one bed index share its bed: found once
        repeats = as_point(point).impact.repeats
        for repeat in range(points_of_case(repeats, case_id, points)):
            bed_index = bed_index_of(repeat, sweep.bed.count, repeats)
            if bed_index not in bed_ids:
                bed_ids[bed_index] = _add_bed(beds, sweep, bed_index, point)
            bid = bed_ids[bed_index]
            rid = point_id({"case_id": case_id, "repeat": repeat})
            if rid in seen_impacts:
                continue
            seen_impacts.add(rid)
            plan.impacts.append(ImpactRun(
                id=rid, case_id=case_id, repeat=repeat,
                seed=derived_seed(sweep.seed, IMPACT_SEED_STREAM, repeat),
                bed=beds[bid], point=point, case_identity=case_identity,
            ))
    plan.beds = list(beds.values())
    plan.planning_s = time.monotonic() - start
    return plan


def points_in(plan: Plan) -> dict[str, int]:
    """Per case id, the impact points a plan holds: what make_plan needs to plan them again (an adaptive
    sweep's later rounds, for an array task or a snapshot check that has only the sweep file)."""
    out: dict[str, int] = {}
    for run in plan.impacts:
        out[run.case_id] = out.get(run.case_id, 0) + 1
    return out
