"""The claims of each cohesion variant, per wet regime, and what each campaign cost.

A variant sweep (sweeps/bond_scan_constant_ca.yaml, ..._inviscid.yaml, ..._washino_paper.yaml) holds
one or two Bond numbers; `campaign report` judges its claims on every wet run at once, each paired with
its dry run. This study reads a reported workspace and judges them per wet regime (one Bond number,
with every dry run), counts the verdicts, lists the rows a wet statement decides with their interval and
minimum detectable effect, and sums the CPU seconds of the workspace's finished beds and impacts (from
their status.json) by kind. It writes Markdown (stdout or --out).

    python -m studies.cohesion_variants runs/report_constant_ca [more workspaces] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.claims import VERDICTS, claims_table
from analysis.figures.escape import ejected_speeds, regime_filter
from analysis.figures.escape import regimes as escape_regimes
from analysis.files import TABLES
from analysis.tables import read_table
from studies import emit

ROWS = ("e_r_falls_with_w", "n_ej_falls_with_w", "v_ej_wet_drop_launch", "v_ej_wet_range_launch",
        "n_ej_wet_nonlinear_margin", "n_ej_wet_nonlinear_lack_of_fit", "p_low_v_rises_with_w_sign",
        "crater_area_falls_with_w", "rose_pulled_back_fraction_rises_with_w")
"""The wet statements shown row by row (the others are counted)."""


def regimes(runs: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """(label, the regime's wet runs with every dry run) for each wet regime: one per Bond number."""
    dry = runs[runs.moisture == 0]
    wet = runs[runs.moisture > 0]
    key = "capillary.bond_number"
    out = []
    for bond, group in wet.groupby(wet[key].round(3) if key in wet else np.zeros(len(wet))):
        model = group["capillary.model"].iloc[0] if "capillary.model" in group else ""
        out.append((f"{model}, Bo = {bond:g}", pd.concat([dry, group])))
    return out


def costs(workspace: Path) -> dict[str, tuple[int, float]]:
    """(runs, CPU s) of the workspace's finished runs by kind: dry/wet beds and impacts."""
    out: dict[str, list[float]] = {}
    for kind in ("beds", "impacts"):
        for folder in sorted((workspace / kind).glob("*")):
            status, point = (json.loads((folder / name).read_text()) for name in ("status.json", "statepoint.json"))
            if status.get("state") != "done":
                continue
            wet = (point.get("point", {}).get("liquid", {}).get("moisture") or 0) > 0
            out.setdefault(f"{'wet' if wet else 'dry'} {kind}", []).append(float(status.get("cpu_time_s") or 0))
    return {k: (len(v), sum(v)) for k, v in sorted(out.items())}


def _row(r: pd.Series) -> str:
    interval = f"[{r.ci95_low:.3g}, {r.ci95_high:.3g}]" if math.isfinite(r.ci95_low) else "(no interval)"
    points = "" if not math.isfinite(r.n_points) else f"{int(r.n_points)}"
    mde = "" if not math.isfinite(r.min_detectable_effect) else f"{r.min_detectable_effect:.3g}"
    return f"| {r.id} | {r.measured:.3g} {interval} | {points} | {r.verdict} | {mde} |"


def regime_text(label: str, runs: pd.DataFrame) -> list[str]:
    table = claims_table(runs)
    counts = table.verdict.value_counts()
    lines = [f"#### {label}", "", ", ".join(f"{v}: {int(counts.get(v, 0))}" for v in VERDICTS), "",
             "| claim | measured [95%] | points | verdict | detectable |", "|---|---|---|---|---|"]
    lines += [_row(r) for _, r in table[table.id.isin(ROWS)].iterrows()]
    return lines + [""]


def escape_text(runs: pd.DataFrame, ejecta: pd.DataFrame | None) -> list[str]:
    """The escape filter's numbers per wet regime: the bridge work, the escape speeds of 1 and 2 bridges,
    the share of the dry ejecta above each and the V_ej left, against the wet ejecta's mean speed."""
    if ejecta is None or ejecta.empty:
        return []
    dry = ejected_speeds(ejecta, runs.run_id[runs.moisture == 0])
    lines = ["| regime | W (J) | v_1, v_2 (m/s) | dry pass 1, 2 | predicted V_ej 1, 2 (m/s) | wet V_ej (m/s), n | wet/dry N |",
             "|---|---|---|---|---|---|---|"]
    for regime, group in escape_regimes(runs):
        wet = ejected_speeds(ejecta, group.run_id)
        result = regime_filter(group, regime, dry)
        f1, f2 = result["filters"]
        measured = f"{wet.mean():.3g}, {wet.size}" if wet.size else "none, 0"
        lines.append(f"| Bo = {regime.get('capillary.bond_number', math.nan):.3g} | {result['work_j']:.3g} | "
                     f"{f1.escape_speed_m_s:.3g}, {f2.escape_speed_m_s:.3g} | {f1.passing_fraction:.2f}, "
                     f"{f2.passing_fraction:.2f} | {f1.mean_speed_m_s:.3g}, {f2.mean_speed_m_s:.3g} | {measured} | "
                     f"{wet.size}/{dry.size} |")
    return lines + [f"(dry: {dry.size} ejected grains, mean {dry.mean():.3g} m/s)" if dry.size else "", ""]


def workspace_text(workspace: Path) -> list[str]:
    runs = read_table(workspace / TABLES, "runs")
    lines = [f"### {workspace.name}", ""]
    if runs is None or runs.empty:
        return lines + ["no tables/runs", ""]
    lines += ["| runs | n | CPU s |", "|---|---|---|"]
    lines += [f"| {k} | {n} | {s:.0f} |" for k, (n, s) in costs(workspace).items()] + [""]
    lines += escape_text(runs, read_table(workspace / TABLES, "ejecta"))
    for label, sub in regimes(runs):
        lines += regime_text(label, sub)
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("workspaces", type=Path, nargs="+")
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args(argv)
    lines: list[str] = []
    for ws in args.workspaces:
        lines += workspace_text(ws)
    return emit("\n".join(lines) + "\n", args.out)


if __name__ == "__main__":
    sys.exit(main())
