"""Does a deposited bed give the splash of a dropped one? bed.preparation deposit against drop.

`sweeps/bed_preparation.yaml` makes 10 bed seeds by each method (the same seeded diameters) and hits
each with the same seeded impact points, dry, at 1, 4 and 7 m/s. The two methods give different
packings, so nothing pairs but the impact point: each splash number is compared unpaired, the mean
over beds and points of each method and their difference with a Welch 95% interval, per V_in and over
all three. The packing of the beds the impacts ran on (porosity, coordination, roughness, depth, size
segregation with depth: analysis/packing.py, recomputed from each bed.data so that beds recorded
before a measure existed have it) and the CPU of each bed's whole chain (its base bed and the
relaxation to the impact's E) are given per method, mean [95%] over beds, and each stage's CPU and
steps. Markdown to stdout or --out.

    python -m studies.bed_preparation runs/bed_preparation [--out FILE]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from analysis.claims import mean_estimate
from analysis.files import BED_DATA, STATEPOINT, read_json
from analysis.packing import bed_file_packing
from analysis.tables import read_table
from studies import emit
from studies.bed_check import impact_beds
from studies.campaign_shift import welch

METHODS = ("drop", "deposit")
PACKING = {"porosity": "porosity", "coordination": "coordination",
           "surface_roughness_diameters": "roughness (<d>)", "depth_diameters": "depth (<d>)",
           "size_depth_slope": "size-depth slope (1/<d>)", "surface_size_ratio": "surface / bulk size"}
SPLASH = {"e_r": "e_r", "n_ej": "N_ej", "v_ej": "V_ej (m/s)", "crater_area_m2": "crater area (m2)",
          "crater_excavated_area_m2": "excavated area (m2)"}


def _cell(values: pd.Series, beds: pd.Series | None = None) -> str:
    """mean [95%] n; with `beds`, the interval is over the beds' means (points on one bed share it)."""
    est = mean_estimate(values, None if beds is None else beds.to_numpy())
    if not est.estimable:
        return f"{est.value:.4g} (n={est.n})"
    over = "" if beds is None else f" on {est.points} beds"
    return f"{est.value:.4g} [{est.low:.4g}, {est.high:.4g}] n={est.n}{over}"


def bed_packing(ws: Path, bed_id: str) -> dict[str, float]:
    """packing_stats of one bed from its bed.data (the statepoint gives its geometry and size)."""
    point = (read_json(ws / "beds" / bed_id / STATEPOINT) or {})["point"]
    dmean = point["grains"]["diameter_mean_m"]
    geometry = point.get("shortcuts", {}).get("geometry", "monolayer")
    return bed_file_packing(ws / "beds" / bed_id / BED_DATA, geometry, dmean,
                            point["bed"]["length_diameters"] * dmean)["packing"]


def impacted_beds(ws: Path, beds: pd.DataFrame) -> pd.DataFrame:
    """One row per dry bed impacts ran on, with its method, packing and chain CPU seconds."""
    leaves = impact_beds(beds).reset_index()
    packing = pd.DataFrame([bed_packing(ws, b) for b in leaves.bed_id])
    return pd.concat([leaves[["bed_id", "bed_index", "preparation", "chain_cpu_s"]], packing], axis=1)


def packing_table(leaves: pd.DataFrame) -> str:
    """Per method: each packing measure and the chain's CPU, mean [95%] over its beds."""
    head = ["method", *PACKING.values(), "CPU s per bed (chain)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for method in METHODS:
        sub = leaves[leaves.preparation == method]
        cells = [method, *(_cell(sub[c]) for c in PACKING), _cell(sub.chain_cpu_s)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def stage_costs(ws: Path, beds: pd.DataFrame) -> str:
    """Per method and stage (base bed, relaxation to the impact's E): CPU s and steps (status.json),
    mean [95%] over every finished bed of that stage, impacted or not."""
    steps = [((read_json(ws / "beds" / b / "status.json") or {}).get("cost") or {}).get("steps") for b in beds.bed_id]
    beds = beds.assign(stage=beds.parent_bed_id.notna().map({False: "base", True: "relaxation"}),
                       steps=pd.to_numeric(pd.Series(steps, index=beds.index), errors="coerce"))
    lines = ["| method | stage | CPU s | steps |", "|---|---|---|---|"]
    for (method, stage), sub in beds.groupby(["preparation", "stage"]):
        lines.append(f"| {method} | {stage} | {_cell(sub.cpu_time_s)} | {_cell(sub.steps)} |")
    return "\n".join(lines) + "\n"


def splash_rows(runs: pd.DataFrame) -> list[dict]:
    """Per observable and V_in (and all V_in): both methods' means, deposit - drop and its interval."""
    rows = []
    groups = [(v, runs[runs.incident_velocity == v]) for v in sorted(runs.incident_velocity.unique())]
    for obs in SPLASH:
        for v, sub in [*groups, ("all", runs)]:
            est = {m: mean_estimate(sub.loc[sub["bed.preparation"] == m, obs],
                                    sub.loc[sub["bed.preparation"] == m, "bed_id"].to_numpy()) for m in METHODS}
            a, b = est["drop"], est["deposit"]
            diff, half, _ = welch(a.value, a.se, a.points or 0, b.value, b.se, b.points or 0)
            rows.append({"observable": obs, "v_in": v, "drop": a, "deposit": b, "diff": diff, "half": half})
    return rows


def splash_table(runs: pd.DataFrame) -> str:
    lines = ["| observable | V_in (m/s) | drop mean [95%] n | deposit mean [95%] n | deposit - drop [95%] "
             "| excludes 0 |", "|---|---|---|---|---|---|"]
    for r in splash_rows(runs):
        sub = runs if r["v_in"] == "all" else runs[runs.incident_velocity == r["v_in"]]
        mine = [sub["bed.preparation"] == m for m in METHODS]
        cells = [_cell(sub.loc[k, r["observable"]], sub.loc[k, "bed_id"]) for k in mine]
        shift = f"{r['diff']:+.3g} [{r['diff'] - r['half']:+.3g}, {r['diff'] + r['half']:+.3g}]"
        lines.append(f"| {SPLASH[r['observable']]} | {r['v_in']} | {cells[0]} | {cells[1]} | {shift} | "
                     f"{'yes' if abs(r['diff']) > r['half'] else 'no'} |")
    return "\n".join(lines) + "\n"


def report(ws: Path) -> str:
    runs, beds = read_table(ws / "tables", "runs"), read_table(ws / "tables", "beds")
    if runs is None or beds is None:
        raise ValueError(f"{ws}: no tables/runs or tables/beds (run `campaign report` first)")
    runs = runs[runs.moisture == 0]
    return ("## Bed preparation: deposit against drop\n\n"
            f"Workspace `{ws}`. Beds the impacts ran on, mean [95%] over beds:\n\n"
            + packing_table(impacted_beds(ws, beds[beds.moisture == 0]))
            + "\nWhat each stage of a bed chain cost, mean [95%] over its beds:\n\n"
            + stage_costs(ws, beds[beds.moisture == 0])
            + "\nSplash numbers, unpaired (the packings differ), mean [95%] over beds and points (the "
            "interval over the beds' means: points on one bed share its packing); the difference with a "
            "Welch 95% interval:\n\n" + splash_table(runs))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("workspace", type=Path)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    return emit(report(args.workspace), args.out)


if __name__ == "__main__":
    sys.exit(main())
