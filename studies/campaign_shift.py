"""Did a change of bed preparation move a campaign's results? Two runs of one sweep, case by case.

When a cost cut changes how beds are made, the new beds are new packings of the same loose grains (the
drop is chaotic), so their impacts do not pair with the old ones: the seeded impact points land on other
spots of the surface. What can be compared is each case's mean over its repeats, unpaired: the
difference of the two means with a Welch 95% interval. Over 28 cases about 1 in 20 intervals excludes
zero by chance alone; a change that moved the physics shows as many more, all of one sign.

The earlier campaign can be a workspace (its tables/summary.csv) or, when its workspace is gone, the
monolayer table of a reproduction page that `make reproduction` wrote from it (docs/reproduction.md:
mean [95% interval] n=count per case).

    python -m studies.campaign_shift --before docs/reproduction.md --after runs/dun2022 [--out FILE]
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

import pandas as pd

from analysis.stats import t_quantile_95
from analysis.tables import read_table
from studies import emit

OBSERVABLES = {"e_r": "e_r", "n_ej": "N_ej", "v_ej": "V_ej launch (m/s)", "energy_ratio": "P"}
"""summary.csv's observables, in the order of the reproduction page's per-case table."""

CELL = re.compile(r"^\s*([-+0-9.eE]+)\s*\[\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\]\s*n=(\d+)")


def sem_from_interval(low: float, high: float, n: int) -> float:
    """The standard error a 95% Student-t interval of n values was made from."""
    return (high - low) / 2.0 / t_quantile_95(n) if n >= 2 else math.nan


def page_summary(page: Path, section: str = "### monolayer") -> pd.DataFrame:
    """One row per case of the page's section table: V_in, w and each observable's mean, sem, n.
    A cell without an interval ('n/a (n=1)') gives NaN."""
    text = page.read_text()
    start = text.find(section)
    if start < 0:
        raise ValueError(f"{page}: no section starting {section!r}")
    rows = []
    for line in text[start:].splitlines()[1:]:
        if line.startswith("#"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 3 + len(OBSERVABLES) or not re.match(r"^[0-9.]+$", cells[0]):
            continue
        row = {"incident_velocity": float(cells[0]), "moisture": float(cells[1])}
        for obs, cell in zip(OBSERVABLES, cells[3:]):
            m = CELL.match(cell)
            mean, low, high, n = (float(m[1]), float(m[2]), float(m[3]), int(m[4])) if m else (math.nan,) * 3 + (0,)
            row.update({f"{obs}_mean": mean, f"{obs}_sem": sem_from_interval(low, high, n), f"{obs}_count": n})
        rows.append(row)
    if not rows:
        raise ValueError(f"{page}: section {section!r} has no per-case table")
    return pd.DataFrame(rows)


def read_summary(source: Path) -> pd.DataFrame:
    """A campaign's per-case summary: a workspace's tables/summary, or a reproduction page's table."""
    if source.suffix == ".md":
        return page_summary(source)
    frame = read_table(source / "tables", "summary")
    if frame is None:
        raise ValueError(f"{source}: no tables/summary.csv (run `campaign report` first)")
    return frame


def welch(mean_a: float, sem_a: float, n_a: int, mean_b: float, sem_b: float,
          n_b: int) -> tuple[float, float, float]:
    """b - a, the half-width of its Welch 95% interval and the t quantile it used (Welch-Satterthwaite
    degrees of freedom)."""
    var = sem_a ** 2 + sem_b ** 2
    if not (math.isfinite(var) and var > 0 and n_a >= 2 and n_b >= 2):
        return mean_b - mean_a, math.nan, math.nan
    dof = var ** 2 / (sem_a ** 4 / (n_a - 1) + sem_b ** 4 / (n_b - 1))
    # t_quantile_95 takes a sample size: n values have n - 1 degrees of freedom
    return mean_b - mean_a, t_quantile_95(dof + 1) * math.sqrt(var), t_quantile_95(dof + 1)


def shift_table(before: pd.DataFrame, after: pd.DataFrame) -> pd.DataFrame:
    """One row per case and observable both campaigns hold: the two means, b - a and its interval."""
    both = before.merge(after, on=["incident_velocity", "moisture"], suffixes=("_a", "_b"))
    rows = []
    for _, r in both.iterrows():
        for obs in OBSERVABLES:
            if f"{obs}_mean_a" not in r or f"{obs}_mean_b" not in r:
                continue
            diff, half, t_95 = welch(r[f"{obs}_mean_a"], r[f"{obs}_sem_a"], int(r[f"{obs}_count_a"]),
                                     r[f"{obs}_mean_b"], r[f"{obs}_sem_b"], int(r[f"{obs}_count_b"]))
            rows.append({"incident_velocity": r.incident_velocity, "moisture": r.moisture, "observable": obs,
                         "before": r[f"{obs}_mean_a"], "after": r[f"{obs}_mean_b"], "diff": diff,
                         "half_width": half, "t_95": t_95, "excludes_zero": bool(math.isfinite(half) and abs(diff) > half)})
    return pd.DataFrame(rows)


def pooled_shift(sub: pd.DataFrame) -> tuple[float, float]:
    """The shift of the sum over cases, relative to the earlier sum, and its 95% half-width: the cases
    are independent samples, so the variances of their differences add (a normal interval over many
    cases). One number per observable that a whole campaign's power stands behind, where one case's
    ten repeats resolve only large shifts."""
    total = sub.before.sum()
    if not (math.isfinite(total) and total != 0):
        return math.nan, math.nan
    sd = math.sqrt(((sub.half_width / sub.t_95) ** 2).sum())
    return sub["diff"].sum() / abs(total), 1.96 * sd / abs(total)


def markdown(table: pd.DataFrame) -> str:
    """Per observable: the cases compared, how many intervals exclude zero (and their signs), the median
    relative shift and the pooled one."""
    lines = ["| observable | cases with an interval | intervals excluding zero (+ / -) | median (after - before) / before "
             "| pooled shift of the case sum [95%] |",
             "|---|---|---|---|---|"]
    for obs, label in OBSERVABLES.items():
        sub = table[(table.observable == obs) & table.half_width.notna()]
        if sub.empty:
            continue
        out = sub[sub.excludes_zero]
        rel = (sub["diff"] / sub.before.abs()).replace([math.inf, -math.inf], math.nan).dropna()
        shift, half = pooled_shift(sub)
        lines.append(f"| {label} | {len(sub)} | {len(out)} ({int((out['diff'] > 0).sum())} / "
                     f"{int((out['diff'] < 0).sum())}) | {100 * rel.median():+.1f}% "
                     f"| {100 * shift:+.1f} ± {100 * half:.1f}% |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", type=Path, required=True, help="workspace or reproduction page (.md)")
    parser.add_argument("--after", type=Path, required=True, help="workspace")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    table = shift_table(read_summary(args.before), read_summary(args.after))
    text = (f"## {args.after} against {args.before}, case by case (unpaired, Welch 95%)\n\n" + markdown(table))
    return emit(text, args.out)


if __name__ == "__main__":
    sys.exit(main())
