"""How many impact points a paired rung comparison needs, from the spread of the pairs a ladder already has.

A convergence study (`campaign converge`) says whether two rungs agree at the n it ran; before running
more of an expensive rung, the question is the n that would tell a given change. This reads a study's
tables/convergence_runs table, pairs a rung's impacts with its reference's (same `pair_key`: bed, impact
point, V_in, w), expresses each difference in % of the reference mean over the pairs, and gives per
observable the spread per pair and per impact point (the mean over a point's pairs: pairs on one point
share its surface), the points at which a change of `--effect` is found in 80% of studies by a two-sided
5% t-test, and the smallest change a study of `--points` points finds so:

    python -m studies.ladder_sizing runs/convergence_disks/tables/convergence_runs.parquet \\
        --rung kn1e-2 --moisture 0 --effect 0.05 --points 8

It prints one Markdown row per observable. A spread from two values is a rough one; the row says its n.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.stats import detectable_factor

MAX_POINTS = 100_000
"""Beyond this many points the answer is NaN: no study of this tool would run it."""


def paired_frame(rows: pd.DataFrame, rung: str, reference: str, observable: str) -> pd.DataFrame:
    """The rung's and the reference's values of one observable on the pairs where both define it, with
    each pair's point_key."""
    def side(name: str) -> pd.DataFrame:
        own = rows[rows.rung == name].drop_duplicates("pair_key").set_index("pair_key")
        return own[["point_key", observable]].rename(columns={observable: name})

    mine, ref = side(rung), side(reference)
    paired = mine.join(ref[[reference]], how="inner")
    values = paired[[rung, reference]].apply(pd.to_numeric, errors="coerce").replace([np.inf, -np.inf], np.nan)
    return paired.assign(**{rung: values[rung], reference: values[reference]}).dropna(subset=[rung, reference])


def points_for_effect(sd: float, effect: float) -> float:
    """The smallest n >= 3 with (t_{0.975,n-1} + t_{0.80,n-1}) sd / sqrt(n) <= effect: the points at which a
    true change `effect` is found in 80% of studies by a two-sided 5% test (3 for pairs that do not
    scatter); NaN without a spread."""
    if not (math.isfinite(sd) and sd >= 0 and effect > 0):
        return math.nan
    n = max(3, math.ceil((2.8016 * sd / effect) ** 2))  # the normal bound, never above the t answer
    while detectable_factor(n - 1) * sd / math.sqrt(n) > effect:
        n += 1
        if n > MAX_POINTS:
            return math.nan
    return float(n)


def detectable_at(sd: float, points: int) -> float:
    """The change a study of `points` points finds in 80% of studies (two-sided 5%), in sd's units."""
    return detectable_factor(points - 1) * sd / math.sqrt(points) if points >= 2 else math.nan


def sizing_row(paired: pd.DataFrame, rung: str, reference: str, effect: float, points: int) -> dict:
    """One observable's spreads (in fractions of the reference mean) and what they imply."""
    ref_mean = float(paired[reference].mean()) if len(paired) else math.nan
    scale = abs(ref_mean) if ref_mean else math.nan
    diff = (paired[rung] - paired[reference]) / scale
    per_point = diff.groupby(paired.point_key.to_numpy()).mean()
    sd_pair = float(diff.std(ddof=1)) if len(diff) >= 2 else math.nan
    sd_point = float(per_point.std(ddof=1)) if len(per_point) >= 2 else math.nan
    return {"n_pairs": len(diff), "n_points": len(per_point), "reference_mean": ref_mean,
            "mean_diff": float(diff.mean()) if len(diff) else math.nan,
            "sd_pair": sd_pair, "sd_point": sd_point,
            "points_needed": points_for_effect(sd_point, effect),
            "detectable_at_points": detectable_at(sd_point, points)}


def sizing_table(rows: pd.DataFrame, rung: str, reference: str | None, observables: list[str],
                 effect: float, points: int) -> pd.DataFrame:
    """One row per observable (sizing_row) for a rung against its reference (the rows' own if None)."""
    if reference is None:
        reference = str(rows.loc[rows.rung == rung, "reference"].iloc[0])
    out = [{"observable": obs, **sizing_row(paired_frame(rows, rung, reference, obs), rung, reference,
                                             effect, points)} for obs in observables]
    return pd.DataFrame(out)


def _pct(x: float) -> str:
    return f"{100 * x:.1f}%" if math.isfinite(x) else "-"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", type=Path, help="a study's tables/convergence_runs.parquet (or .csv)")
    p.add_argument("--rung", required=True, help="the rung compared")
    p.add_argument("--reference", default=None, help="the rung it is compared with (default: its own)")
    p.add_argument("--moisture", type=float, default=None, help="only the pairs at this w (default: all)")
    p.add_argument("--effect", type=float, default=0.05, help="the change to tell, a fraction of the mean")
    p.add_argument("--points", type=int, default=8, help="the study size whose detectable change to print")
    p.add_argument("--observables", default="e_r,n_ej,v_ej_launch", help="comma-separated observables")
    args = p.parse_args(argv)
    rows = pd.read_parquet(args.runs) if args.runs.suffix == ".parquet" else pd.read_csv(args.runs)
    if args.moisture is not None:
        rows = rows[np.isclose(rows.moisture, args.moisture)]
    table = sizing_table(rows, args.rung, args.reference, args.observables.split(","), args.effect, args.points)
    print(f"| observable | pairs / points | mean diff | SD per pair | SD per point | points for "
          f"{_pct(args.effect)} | detectable at {args.points} points |")
    print("|---|---|---|---|---|---|---|")
    for r in table.itertuples():
        need = f"{r.points_needed:.0f}" if math.isfinite(r.points_needed) else "-"
        print(f"| {r.observable} | {r.n_pairs} / {r.n_points} | {_pct(r.mean_diff)} | {_pct(r.sd_pair)} | "
              f"{_pct(r.sd_point)} | {need} | {_pct(r.detectable_at_points)} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
