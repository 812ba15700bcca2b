"""The headline of a convergence study: one short Markdown table a README can show as it is.

`convergence.md` holds every observable's cell with its marks and point intervals, too wide to read at
a glance. This table keeps the readings a user of the splash statistics checks first, per moisture
and pooled: the reference rung's means with their n, and each other rung's paired difference in % of
that mean, bold where it meets the criterion (analysis/convergence.py's `verdict` "within"). It is
written from the study's own table, so a README that includes it cannot drift from the study's
numbers (scripts/splice_block.py puts it between two markers).
"""

from __future__ import annotations

import math

import pandas as pd

from .convergence import TOLERANCE
from .observables import get, names
from .observables.base import DIMENSIONLESS

HEADLINE_OBSERVABLES = {name: (get(name).label, "" if get(name).unit == DIMENSIONLESS else get(name).unit)
                        for name in names("headline")}
"""Observable -> (column title, SI unit of the reference mean): restitution, ejecta count and launch
speed, the energy ratio and the kinetic energy left at t_end, the crater, and the force network where
every rung integrates every grain (the whole-bed sums are not comparable under frozen grains,
analysis/splash.py)."""

NEGLIGIBLE_SI = {"tension_near_crater_n": 2e-7}
"""Reference means below these (SI) are shown as ~0, and a difference in % of them is not computed:
2e-7 N is 1% of one liquid bridge's largest force between two mean grains (2 pi R gamma = 2.0e-5 N at
R = 125 um, gamma = 0.025 N/m). A dry bed's tension under the crater (~4e-9 N, the viscous part of
unloading contacts) is no tension at all."""


def _cost(seconds: float) -> str:
    return f"{seconds:.0f}" if seconds >= 100 else f"{seconds:.3g}"


def speedup_text(ratio: float) -> str:
    """A speed-up as the table shows it: two significant figures below 10 (1.4x, 0.60x: a rung 43% faster
    is not "1x", nor is a slower one), whole numbers from 10 (320x: a third digit would claim a precision
    the CPU times of shared machines do not have)."""
    if not math.isfinite(ratio) or ratio <= 0:
        return f"{ratio:.0f}x"
    two = f"{ratio:#.2g}"
    return two + "x" if float(two) < 10 else f"{ratio:.0f}x"  # 9.96 rounds to "10.", shown as 10x


def _number(x: float) -> str:
    if x == 0 or 0.01 <= abs(x) < 1000:
        return f"{x:.3g}"
    return f"{x:.1e}".replace("e-0", "e-").replace("e+0", "e+")


def _percent(x: float) -> str:
    v = 100 * x
    return (f"{v:+.0f}" if abs(v) >= 100 else f"{v:+.1f}").replace("-", "−")


def _n_suffix(n: int, n_group: int) -> str:
    return f" (n = {n})" if n != n_group else ""


def reference_cell(row: pd.Series, unit: str, n_group: int, negligible: bool) -> str:
    if negligible:
        return "~0"
    return _number(row.reference_mean) + (f" {unit}" if unit else "") + _n_suffix(int(row.n_pairs), n_group)


def difference_cell(row: pd.Series, n_group: int, negligible: bool) -> str:
    """`+1.9 ± 4.7%`, bold when within the criterion; `(n = k)` where fewer pairs define it than the
    group has; no interval below three pairs."""
    if negligible:
        return "(reference ~0)"
    n = int(row.n_pairs)
    if not math.isfinite(row.rel_half_width):
        return f"{_percent(row.rel_diff)}% (n = {n}, no interval)"
    half = 100 * row.rel_half_width
    text = f"{_percent(row.rel_diff)} ± {half:.0f}%" if half >= 100 else f"{_percent(row.rel_diff)} ± {half:.1f}%"
    if row.verdict == "within":
        text = f"**{text}**"
    return text + _n_suffix(n, n_group)


def _label(group: str) -> str:
    return group[2:] if group.startswith("w=") else ("pooled" if group == "all" else group)


def headline_groups(table: pd.DataFrame) -> list[str]:
    """Each moisture's group and then the pooled one; the pooled one alone for a single moisture."""
    moistures = [g for g in dict.fromkeys(table.group) if g.startswith("w=")]
    return (moistures + ["all"]) if len(moistures) > 1 else ["all"]


def headline_table(table: pd.DataFrame, order: list[str],
                   observables: dict[str, tuple[str, str]] | None = None) -> str:
    """Per group, the reference row (its means, its CPU per impact over all its impacts, and the pairs
    and points behind them) and each rung's row; the pooled group shows the rungs only (its reference
    means mix moistures). Below the table, what each speed-up is over: the pairs whose two impacts ran
    on one machine, which may be fewer than the pairs and then cost the reference a little more or
    less than its row says."""
    observables = observables or HEADLINE_OBSERVABLES
    if not table.empty:
        table = table[table.observable.isin(observables)]
    if table.empty:
        return "(no pairs yet)\n"
    head = ["w", "rung", "CPU s per impact", "speed-up (same impacts)", *(t for t, _ in observables.values())]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    cost_note = []
    groups = headline_groups(table)
    for group in groups:
        rows = table[table.group == group]
        pooled_of_several = group == "all" and len(groups) > 1
        for rung in order:
            mine = rows[rows.rung == rung]
            if mine.empty:
                continue
            first = mine.iloc[0]
            n_group = int(first.impacts_paired)
            by_obs = {row.observable: row for _, row in mine.iterrows()}
            tiny = {o: o in by_obs and abs(by_obs[o].reference_mean) < NEGLIGIBLE_SI.get(o, 0.0)
                    for o in observables}
            if rung == first.reference:
                if pooled_of_several:
                    continue
                points = int(mine.n_points.max()) if mine.n_points.notna().any() else None
                where = f" on {points} points" if points else ""
                cells = [f"{rung} (reference, n = {n_group}{where})", _cost(first.reference_cpu_s_per_impact), "1"]
                cells += [reference_cell(by_obs[o], u, n_group, tiny[o]) if o in by_obs else ""
                          for o, (_, u) in observables.items()]
            else:
                cells = [f"{rung} (n = {n_group})" if pooled_of_several else rung, _cost(first.cpu_s_per_impact),
                         speedup_text(first.speedup_cpu)]
                cells += [difference_cell(by_obs[o], n_group, tiny[o]) if o in by_obs else ""
                          for o in observables]
                if not pooled_of_several:
                    where = f" at w = {_label(group)}" if group.startswith("w=") else ""
                    cost_note.append(f"{rung}{where}: {int(first.cost_pairs)} of {n_group} pairs, "
                                     f"{_cost(first.reference_cpu_s_per_impact)} against "
                                     f"{_cost(first.cpu_s_per_impact)} CPU s")
            lines.append(f"| {_label(group)} | " + " | ".join(cells) + " |")
    note = ("\nThe speed-ups are CPU ratios over the pairs whose two impacts ran on one machine ("
            + "; ".join(cost_note) + "); the differences over every pair, ± the 95% t interval of the mean "
            "paired difference in % of the reference mean; bold: within the criterion (an interval "
            "containing zero with a half-width of at most "
            f"{100 * TOLERANCE:.0f}%).\n")
    return "\n".join(lines) + "\n" + note
