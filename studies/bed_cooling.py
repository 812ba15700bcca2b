"""Beds in seconds: the in-contact cooling drag and a shorter drop against the current beds, paired by seed.

`sweeps/beds_in_seconds.yaml` makes each dun2022 bed seed twice: as the current beds are made (the
cooling drag on every grain after a drop of two free-fall times) and with the new settings
(bed.cooling_drag, bed.drop_time_factor). A seed is the same loose packing both ways and a repeat the
same impact point, and the drop is the same physics until the drag starts, so everything pairs: per
stage (base bed, relaxation to the impact's E), each seed's steps, CPU and packing (analysis/packing.py,
from bed.data) new minus reference; per V_in and over all, each splash number's paired difference over
the impact pairs (and relative to the reference's mean). Intervals are 95% t intervals over the pairs.
Markdown to stdout or --out.

    python -m studies.bed_cooling runs/beds_in_seconds [--reference all/2] [--out FILE]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from analysis.claims import Estimate, mean_estimate
from analysis.files import STATEPOINT, STATUS, read_json
from analysis.tables import read_table
from studies import emit
from studies.bed_preparation import bed_packing

REFERENCE = "all/2"
"""The current beds' method label (cooling_drag/drop_time_factor): what the others are compared to,
unless --reference names another."""
PACKING = {"porosity": "porosity", "coordination": "coordination",
           "surface_roughness_diameters": "roughness (<d>)", "depth_diameters": "depth (<d>)"}
COST = {"steps": "steps", "cpu_time_s": "CPU s"}
SPLASH = {"e_r": "e_r", "n_ej": "N_ej", "v_ej": "V_ej (m/s)", "crater_area_m2": "crater area (m2)",
          "crater_excavated_area_m2": "excavated area (m2)"}


def _fmt(est: Estimate) -> str:
    if not est.estimable:
        return f"{est.value:.4g} (n={est.n})"
    return f"{est.value:.4g} [{est.low:.4g}, {est.high:.4g}] n={est.n}"


def bed_method(ws: Path, bed_id: str) -> str:
    """cooling_drag/drop_time_factor of a bed, of its base bed for a relaxation (the statepoint's point;
    a bed made before bed.cooling_drag existed has no such field and cooled every grain)."""
    bed = (read_json(ws / "beds" / bed_id / STATEPOINT) or {}).get("point", {}).get("bed", {})
    return f"{bed.get('cooling_drag', 'all')}/{float(bed.get('drop_time_factor', 2.0)):g}"


def bed_rows(ws: Path, beds: pd.DataFrame) -> pd.DataFrame:
    """One row per finished dry bed: method, stage, seed index, steps, CPU s and packing."""
    rows = []
    for b in beds.itertuples():
        status = read_json(ws / "beds" / b.bed_id / STATUS) or {}
        rows.append({"bed_id": b.bed_id, "bed_index": b.bed_index, "method": bed_method(ws, b.bed_id),
                     "stage": "relaxation" if isinstance(b.parent_bed_id, str) else "base",
                     "steps": (status.get("cost") or {}).get("steps"), "cpu_time_s": status.get("cpu_time_s"),
                     **bed_packing(ws, b.bed_id)})
    return pd.DataFrame(rows)


def _paired(frame: pd.DataFrame, keys: list[str], column: str, method: str,
            reference: str) -> tuple[Estimate, Estimate, Estimate]:
    """(reference mean, method mean, method - reference) over the keys both have."""
    wide = frame.pivot_table(index=keys, columns="method", values=column, aggfunc="mean")
    wide = wide[[reference, method]].dropna() if method in wide and reference in wide else wide.iloc[0:0]
    if wide.empty:
        nan = mean_estimate(pd.Series(dtype=float))
        return nan, nan, nan
    return (mean_estimate(wide[reference]), mean_estimate(wide[method]),
            mean_estimate(wide[method] - wide[reference]))


def bed_table(rows: pd.DataFrame, reference: str) -> str:
    """Per method and stage: each cost and packing measure, reference, new, paired difference."""
    lines = [f"| method | stage | measure | reference ({reference}) | method | method - reference [95%] |",
             "|---|---|---|---|---|---|"]
    for method in sorted(set(rows.method) - {reference}):
        for stage in ("base", "relaxation"):
            sub = rows[rows.stage == stage]
            for col, label in {**COST, **PACKING}.items():
                ref, new, diff = _paired(sub, ["bed_index"], col, method, reference)
                lines.append(f"| {method} | {stage} | {label} | {_fmt(ref)} | {_fmt(new)} | {_fmt(diff)} |")
    return "\n".join(lines) + "\n"


def splash_table(runs: pd.DataFrame, reference: str) -> str:
    """Per method, observable and V_in (and all): the paired difference over impact pairs."""
    lines = [f"| method | observable | V_in (m/s) | reference ({reference}) mean | method - reference [95%] | "
             "relative | excludes 0 |", "|---|---|---|---|---|---|---|"]
    for method in sorted(set(runs.method) - {reference}):
        for col, label in SPLASH.items():
            for v in [*sorted(runs.incident_velocity.unique()), "all"]:
                sub = runs if v == "all" else runs[runs.incident_velocity == v]
                ref, _, diff = _paired(sub, ["incident_velocity", "repeat"], col, method, reference)
                rel = diff.value / ref.value if ref.value else float("nan")
                excl = "yes" if diff.estimable and (diff.low > 0 or diff.high < 0) else "no"
                lines.append(f"| {method} | {label} | {v} | {ref.value:.4g} | {_fmt(diff)} | {rel:+.1%} | {excl} |")
    return "\n".join(lines) + "\n"


def report(ws: Path, reference: str = REFERENCE) -> str:
    runs, beds = read_table(ws / "tables", "runs"), read_table(ws / "tables", "beds")
    if runs is None or beds is None:
        raise ValueError(f"{ws}: no tables/runs or tables/beds (run `campaign report` first)")
    beds = beds[(beds.moisture == 0) & (beds.state == "done")] if "state" in beds else beds[beds.moisture == 0]
    rows = bed_rows(ws, beds)
    methods = dict(zip(rows.bed_id, rows.method))
    runs = runs[runs.moisture == 0].assign(method=lambda r: r.bed_id.map(methods)).dropna(subset=["method"])
    return (f"## Beds in seconds: bed settings against {reference}, paired by seed\n\n"
            f"Workspace `{ws}`. Per bed seed, each method (cooling_drag/drop_time_factor) minus {reference}, "
            "mean [95%] over the seeds:\n\n" + bed_table(rows, reference)
            + "\nSplash numbers, paired by V_in and repeat (the same seeded impact point on the same seed's "
            "bed), mean [95%] over the pairs:\n\n" + splash_table(runs, reference))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("workspace", type=Path)
    parser.add_argument("--reference", default=REFERENCE,
                        help=f"the method the others are compared to, cooling_drag/drop_time_factor (default {REFERENCE})")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    return emit(report(args.workspace, args.reference), args.out)


if __name__ == "__main__":
    sys.exit(main())
