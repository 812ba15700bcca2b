"""A convergence study: the same impacts under a ladder of numerical settings (`campaign converge`).

Each rung is the sweep with some numerical settings changed (spec.expand_rungs). Its impacts are the
sweep's own physical points and repeats, so two rungs hit the same beds (the same packing, when the
sweep settles soft and relaxes each stiffness from one base bed) at the same seeded impact points: a
pair of impacts differs only in the rung's settings. The study is one campaign: the union of the
rungs' runs, deduplicated by id (a run two rungs share is run once), executed by the usual runner.
"""

from __future__ import annotations

import fnmatch
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from .plan import BedRun, ImpactRun, Plan, largest_velocity_m_s, make_plan
from .screen import screen_plan
from .spec import SECTIONS, Sweep, expand_rungs, is_rung_setting, rung_sweep
from .workspace import DONE, atomic_write_text

if TYPE_CHECKING:
    from .workspace import Workspace


@dataclass(frozen=True)
class RungPlan:
    name: str
    compare_to: str | None
    settings: dict[str, Any]
    plan: Plan


@dataclass
class Study:
    sweep: Sweep
    faithful: str
    rungs: list[RungPlan] = field(default_factory=list)

    def reference_of(self, rung: RungPlan) -> str:
        return rung.compare_to or self.faithful

    def selected(self, patterns: list[str]) -> Study:
        """The same study with only the rungs whose names match one of the shell patterns."""
        keep = [r for r in self.rungs
                if any(r.name == p.strip() or fnmatch.fnmatchcase(r.name, p.strip()) for p in patterns)]
        return Study(sweep=self.sweep, faithful=self.faithful, rungs=keep)

    def merged_plan(self) -> Plan:
        """Every bed and impact of every rung once; impacts ordered by repeat, then by rung, so that a
        study stopped early holds whole pairs rather than whole rungs."""
        beds: dict[str, BedRun] = {}
        impacts: dict[str, tuple[tuple[int, int], ImpactRun]] = {}
        for order, rung in enumerate(self.rungs):
            for bed in rung.plan.beds:
                beds.setdefault(bed.id, bed)
            for run in rung.plan.impacts:
                key = (run.repeat, order)
                if run.id not in impacts or key < impacts[run.id][0]:
                    impacts[run.id] = (key, run)
        ordered = [run for _, run in sorted(impacts.values(), key=lambda item: item[0])]
        return Plan(sweep=self.sweep, beds=list(beds.values()), impacts=ordered, axes={})

    def membership(self) -> pd.DataFrame:
        """One row per (rung, impact): which runs each rung holds and the key that pairs them."""
        rows = []
        for rung in self.rungs:
            for run in rung.plan.impacts:
                rows.append({"rung": rung.name, "reference": self.reference_of(rung), "run_id": run.id,
                             "pair_key": pair_key(run), "point_key": point_key(run), "bed_id": run.bed.id,
                             "settings": settings_label(rung.settings)})
        return pd.DataFrame(rows)


def pair_key(run: ImpactRun) -> str:
    """What two rungs' impacts must share to be a pair: the physical point (every setting that is not
    numerical, analysis definitions aside) and the repeat, which fixes the bed seed and impact point."""
    physical = {s: {k: v for k, v in run.point[s].items()
                    if not is_rung_setting(f"{s}.{k}") and (s, k) != ("impact", "repeats")}
                for s in SECTIONS if s != "analysis"}
    return json.dumps({"point": physical, "repeat": run.repeat}, sort_keys=True, default=str)


def point_key(run: ImpactRun) -> str:
    """The impact point a pair sits on: the bed seed's packing and the repeat's seeded target, shared by
    every V_in and moisture of that repeat. Pairs on one point are not independent (the local surface
    sets e_r and N_ej at every speed), so the tables also give the interval over points."""
    return json.dumps({"bed_index": run.bed.index, "repeat": run.repeat})


def settings_label(settings: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in settings.items()) or "(the sweep's own)"


def make_study(sweep: Sweep) -> Study:
    """The rungs of the sweep's convergence block, each planned as its own sweep.

    The characteristic velocity (which sets the hooke spring) is fixed once for the whole study from
    the sweep's largest V_in, so a rung that runs fewer speeds keeps the same contact law.
    """
    if sweep.convergence is None:
        raise ValueError("the sweep has no convergence: block (rungs and the faithful one)")
    base_speed = largest_velocity_m_s(sweep)
    study = Study(sweep=sweep, faithful=sweep.convergence.faithful)
    for name, compare_to, settings in expand_rungs(sweep):
        full = dict(settings)
        if sweep.numerics.characteristic_velocity_m_s is None:
            full.setdefault("numerics.characteristic_velocity_m_s", base_speed)
        study.rungs.append(RungPlan(name, compare_to, settings, make_plan(rung_sweep(sweep, full))))
    return study


def workspace_plan(plan: Plan) -> Plan:
    """The runs a workspace of this sweep is tabled and reported on: a convergence study's every rung
    (what `campaign converge` tables), else the sweep's own plan. `campaign report` and `campaign status`
    of a study otherwise saw only the sweep's own settings, and the report rewrote the study's runs
    table without the other rungs."""
    return make_study(plan.sweep).merged_plan() if plan.sweep.convergence is not None else plan


def runnable_plan(sweep: Sweep, points: Mapping[str, int] | None = None) -> Plan:
    """Every run a job script of this sweep may ask `campaign run-one` for: the sweep's own plan (the
    arrays of `campaign run`, with an adaptive sweep's rounds so far: `points`, see plan.points_in) and a
    study's every rung (those of `campaign converge --executor slurm`); a screen's every parameter set
    (campaign/screen.py: those of `campaign screen --executor slurm`)."""
    own = screen_plan(sweep).plan if sweep.screen is not None else make_plan(sweep, points)
    study = workspace_plan(own)
    if study is own:
        return own
    beds = {b.id: b for b in [*own.beds, *study.beds]}
    impacts = {r.id: r for r in [*own.impacts, *study.impacts]}
    return Plan(sweep=sweep, beds=list(beds.values()), impacts=list(impacts.values()), axes=own.axes)


def reference_impacts(sweep: Sweep) -> set[str] | None:
    """The run ids of a study's faithful rung; None for a sweep without a convergence block. The paper's
    statements are tested on them alone: another rung's impacts are the same impacts again, under other
    numerics, not more repeats."""
    if sweep.convergence is None:
        return None
    study = make_study(sweep)
    return {r.id for rung in study.rungs if rung.name == study.faithful for r in rung.plan.impacts}


def split_rung_patterns(text: str) -> list[str]:
    """`--rungs` split at its commas, but not at those inside a rung's brackets
    ('overlap05,fast[max_overlap_fraction=0.1,timestep_fraction=0.2]' is two names)."""
    return [p for p in re.split(r",(?![^\[\]]*\])", text) if p.strip()]


def bed_chain_cost(ws: Workspace, bed: BedRun) -> dict[str, float]:
    """CPU and wall seconds of a bed and every bed it was made from (its preparation, whole)."""
    cpu = wall = 0.0
    for node in bed.chain():
        status = ws.status(ws.bed_dir(node.id))
        cpu += float(status.get("cpu_time_s") or math.nan)
        wall += float(status.get("wall_time_s") or math.nan)
    return {"bed_cpu_s": cpu, "bed_wall_s": wall}


def bed_costs(study: Study, ws: Workspace) -> pd.DataFrame:
    """Per rung: the mean preparation cost of the beds its impacts use."""
    rows = []
    for rung in study.rungs:
        beds = {r.bed.id: r.bed for r in rung.plan.impacts}
        costs = pd.DataFrame([bed_chain_cost(ws, b) for b in beds.values()])
        rows.append({"rung": rung.name, "beds": len(beds), **costs.mean().to_dict()})
    return pd.DataFrame(rows)


def bed_rows(study: Study, ws: Workspace) -> pd.DataFrame:
    """One row per (rung, bed its impacts use): the bed's packing and its whole preparation's cost,
    paired across rungs by bed seed and moisture (a rung that prepares beds differently drops the same
    loose packing)."""
    rows = []
    for rung in study.rungs:
        for bed in {r.bed.id: r.bed for r in rung.plan.impacts}.values():
            status = ws.status(ws.bed_dir(bed.id))
            if status.get("state") != DONE:
                continue
            cost = bed_chain_cost(ws, bed)
            moisture = bed.settings.liquid.moisture
            rows.append({"rung": rung.name, "reference": study.reference_of(rung), "bed_id": bed.id,
                         "pair_key": json.dumps({"seed": bed.seed, "moisture": moisture}),
                         "moisture": moisture, "cpu_time_s": cost["bed_cpu_s"], "wall_time_s": cost["bed_wall_s"],
                         **{f"packing.{k}": v for k, v in (status.get("packing") or {}).items()}})
    return pd.DataFrame(rows)


def write_bed_convergence(study: Study, ws: Workspace, tables_dir: Path) -> str:
    """tables/convergence_beds.{csv,parquet,md}: each rung's beds against its reference's, paired by
    seed and moisture: packing measures and the preparation's CPU cost (a bed chain, not an impact)."""
    from analysis.convergence import PACKING_OBSERVABLES, convergence_table, markdown_table
    from analysis.tables import write_frame

    rows = bed_rows(study, ws)
    table = convergence_table(rows, PACKING_OBSERVABLES, by=("moisture",)) if not rows.empty else pd.DataFrame()
    write_frame(table, tables_dir, "convergence_beds")
    labels = {r.name: settings_label(r.settings) for r in study.rungs}
    order = [r.name for r in study.rungs]
    # one table per moisture: a wet bed is wetted from the dry bed of its seed, so pooling the two
    # would count one packing difference twice
    groups = [g for g in dict.fromkeys(table.group) if g != "all"] if not table.empty else []
    md = "".join(f"{g}:\n\n" + markdown_table(table, labels, order, group=g) + "\n" for g in groups) or "(no beds yet)\n"
    md = md.replace("CPU s/impact", "CPU s/bed chain")
    atomic_write_text(tables_dir / "convergence_beds.md", md)
    return md


def study_rows(study: Study, ws: Workspace, imported: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per (rung, finished impact): the membership joined with this workspace's finished runs
    and, for the runs it has not finished, the imported rows (campaign/archive.py)."""
    from analysis.tables import runs_table

    from .archive import with_imports
    from .integrity import planned_record, tableable

    members = study.membership()
    ours, _ = tableable(ws, study.merged_plan().impacts)  # a damaged run is left out, as by the tables
    runs = runs_table([r.folder(ws) for r in ours], planned={r.folder(ws): planned_record(r) for r in ours})
    if imported is not None and not imported.empty:
        imported = imported[imported.run_id.isin(set(members.run_id))]
    runs = with_imports(runs, imported)
    if runs.empty:
        return pd.DataFrame()
    return members.merge(runs.drop(columns=["bed_id"], errors="ignore"), on="run_id", how="inner")


def write_convergence(study: Study, ws: Workspace, imported: pd.DataFrame | None = None,
                      tables_dir: Path | None = None) -> dict[str, Any]:
    """tables/convergence.{csv,parquet,md} and figures/convergence.png from the finished impacts (and
    the imported ones); with more than one moisture, each moisture's own table (in convergence.md) and
    figure too; tables/convergence_summary.md, the short table a README shows (analysis/
    convergence_summary.py); tables/convergence_runs.{csv,parquet}, the rows themselves, for a later
    --import."""
    from analysis.convergence import LEGEND, convergence_table, markdown_table
    from analysis.convergence_plot import plot_convergence
    from analysis.convergence_summary import headline_table
    from analysis.tables import write_frame

    tables_dir = tables_dir or ws.tables_dir
    members = study.membership()
    beds_md = write_bed_convergence(study, ws, tables_dir)
    rows = study_rows(study, ws, imported)
    if rows.empty:
        return {"table": pd.DataFrame(), "markdown": "(no finished impacts)\n", "figure": None,
                "beds_markdown": beds_md}
    write_frame(rows, tables_dir, "convergence_runs")
    table = convergence_table(rows)
    if not table.empty:
        table = table.merge(bed_costs(study, ws), on="rung", how="left")
        table["settings"] = table.rung.map(dict(zip(members.rung, members.settings)))
    write_frame(table, tables_dir, "convergence")
    order = [r.name for r in study.rungs]
    labels = {r.name: settings_label(r.settings) for r in study.rungs}
    md = markdown_table(table, labels, order) if not table.empty else "(no pairs yet)\n"
    moistures = [g for g in dict.fromkeys(table.group) if g.startswith("w=")] if not table.empty else []
    per_moisture = moistures if len(moistures) > 1 else []  # a shortcut may act on wet beds only
    md += "".join(f"\n{g}:\n\n" + markdown_table(table, labels, order, group=g) for g in per_moisture)
    md += "\n" + LEGEND if not table.empty else ""
    atomic_write_text(tables_dir / "convergence.md", md)
    atomic_write_text(tables_dir / "convergence_summary.md", headline_table(table, order))
    figure = plot_convergence(table, ws.figures_dir / "convergence.png") if not table.empty else None
    for group in per_moisture:
        plot_convergence(table, ws.figures_dir / f"convergence_{group.replace('=', '')}.png", group=group)
    return {"table": table, "markdown": md, "figure": figure, "beds_markdown": beds_md}
