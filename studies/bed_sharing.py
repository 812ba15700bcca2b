"""How many beds does a campaign need? The bed-to-bed and point-to-point spread of a finished campaign.

Bed preparation is a quarter of the dun2022 campaign's CPU time (5 beds per moisture level, each
shared by 2 impact points at every V_in), so sharing one bed among all 10 repeats is the obvious cut.
It changes no packing; what it changes is the sampling: a campaign on one bed measures that bed, and
every case mean carries the same bed-specific offset. Whether that offset matters is a variance
component, measurable from the campaign that already ran on several beds: each impact point is hit at
every V_in, so an impact's residual from its case mean, averaged over V_in, is that point's effect;
points nest in beds, and a one-way analysis of variance of the point effects by bed splits the spread
into a between-point part (s_point, points on the same bed) and a between-bed part (s_bed).

The standard error of a case mean over P points on each of B beds is sqrt(s_bed^2/B + s_point^2/(B P)),
so the cost of sharing, at the same 10 impacts per case, is the ratio of that at B = 1, P = 10 to that
at the campaign's own B and P. It writes Markdown (stdout or --out).

    python -m studies.bed_sharing [--workspace runs/dun2022] [--out FILE]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd
from scipy.stats import f as f_distribution

from analysis.observables import get
from analysis.tables import read_table
from studies import emit

OBSERVABLES = {name: get(name).label for name in ("e_r", "n_ej", "v_ej_launch", "crater_area_m2", "energy_ratio")}
"""The splash numbers whose spread is split between beds and impact points: column -> label."""
CASE = ["incident_velocity", "moisture"]


def point_effects(runs: pd.DataFrame, observable: str) -> pd.DataFrame:
    """One row per impact point (bed, repeat) and moisture: its mean residual from the case means.

    Residuals, not raw values, so the V_in trend does not count as spread; a point missing a reading at
    some V_in (no ejecta, no rebound) is averaged over the speeds it has."""
    d = runs[CASE + ["bed_id", "repeat", observable]].dropna(subset=[observable])
    residual = d[observable] - d.groupby(CASE)[observable].transform("mean")
    d = d.assign(residual=residual)
    return d.groupby(["moisture", "bed_id", "repeat"], as_index=False).agg(
        effect=("residual", "mean"), impacts=("residual", "size"))


def variance_components(effects: pd.Series, beds: pd.Series) -> dict[str, float]:
    """One-way random-effects ANOVA of point effects grouped by bed (unequal group sizes allowed).

    Returns s_point and s_bed (the between-bed part floored at zero, as the method-of-moments estimate
    is), F and the p-value of "no bed effect", the number of beds and points."""
    groups = effects.groupby(beds)
    sizes, means = groups.size(), groups.mean()
    n, k = int(sizes.sum()), int(len(sizes))
    if k < 2 or n <= k:
        raise ValueError(f"need at least 2 beds and more points than beds (have {k} beds, {n} points)")
    grand = float(effects.mean())
    msb = float((sizes * (means - grand) ** 2).sum()) / (k - 1)
    msw = float(((effects - beds.map(means)) ** 2).sum()) / (n - k)
    n0 = (n - float((sizes**2).sum()) / n) / (k - 1)
    s2_bed = max((msb - msw) / n0, 0.0)
    f_stat = msb / msw if msw > 0 else math.inf
    p = float(f_distribution.sf(f_stat, k - 1, n - k)) if math.isfinite(f_stat) else 0.0
    return {"s_point": math.sqrt(msw), "s_bed": math.sqrt(s2_bed), "F": f_stat, "p": p, "beds": k, "points": n}


def sharing_penalty(s_point: float, s_bed: float, beds: int, points_per_bed: float) -> float:
    """Standard error of a case mean on one bed with all beds*points_per_bed points, over that of the
    campaign's own design with the same number of impacts (1 = sharing costs nothing)."""
    total = beds * points_per_bed
    own = s_bed**2 / beds + s_point**2 / total
    shared = s_bed**2 + s_point**2 / total
    return math.sqrt(shared / own) if own > 0 else 1.0


def sharing_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Per observable and moisture: s_point, s_bed, F, p and the standard-error penalty of one bed."""
    rows = []
    for column, label in OBSERVABLES.items():
        if column not in runs:
            continue
        eff = point_effects(runs, column)
        for w, g in eff.groupby("moisture"):
            c = variance_components(g["effect"], g["bed_id"])
            rows.append({"observable": label, "moisture": w, **c,
                         "penalty_one_bed": sharing_penalty(c["s_point"], c["s_bed"], c["beds"],
                                                            c["points"] / c["beds"])})
    return pd.DataFrame(rows)


def markdown(table: pd.DataFrame, workspace: Path) -> str:
    """The table as the README shows it, headed by the command that remakes it."""
    head = ["observable", "w", "s_point (points on one bed)", "s_bed (between beds)", "F", "p (no bed effect)",
            "beds, points", "SE on 1 bed / SE now"]
    lines = [f"Bed-to-bed spread of `{workspace}` (study: `python -m studies.bed_sharing --workspace {workspace}`)",
             "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in table.itertuples():
        lines.append(f"| {r.observable} | {r.moisture:g} | {r.s_point:.3g} | {r.s_bed:.3g} | {r.F:.2f} | {r.p:.3f} | "
                     f"{r.beds}, {r.points} | {r.penalty_one_bed:.2f} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workspace", type=Path, default=Path("runs/dun2022"))
    parser.add_argument("--out", type=Path, help="write the Markdown here instead of stdout")
    args = parser.parse_args(argv)
    text = markdown(sharing_table(read_table(args.workspace / "tables", "runs")), args.workspace)
    return emit(text, args.out)


if __name__ == "__main__":
    raise SystemExit(main())
