"""Speed against error: paired differences of each rung of a convergence ladder from its reference.

Input is one row per (rung, impact) with the impact's observables and cost, and a `pair_key` that
is equal for the impacts of different rungs that share a bed and an impact point. For each rung, its
reference rung (the faithful one unless said) and each observable, the pairs where both impacts define
the observable give the mean difference with a Student-t 95% interval; with fewer than three pairs the
interval is not estimated (NaN), never a t-interval with one degree of freedom. Where the rows carry a
`point_key` (the bed seed and impact point a pair sits on, shared by every V_in and w of a repeat), the
interval is also given over points (n_points, point_half_width): pairs on one point share its surface
and are not independent. The cost is a ratio on
the same pairs: CPU seconds of the reference over those of the rung, over the pairs whose two impacts
ran on one machine (`ran_on`, when the rows carry it: rows imported from another workspace keep theirs).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import pandas as pd

from .observables import names
from .stats import t_quantile_95

CONVERGENCE_OBSERVABLES = names("convergence")
"""The splash numbers a numerical setting must not move: restitution, ejecta count, each reading of
the ejection speed, the energy ratio P, the kinetic energy left at t_end and its three parts (the
incident grain's, the grains' in flight, the bed's: which of them a bias in E_end comes from), the
crater area and the excavated area (the crater without its threshold, analysis/splash.py), and the
force network at t_end: the total compression and tension, the same under the crater (the totals lack
the contacts among frozen grains, analysis/splash.py) and the tension chains' mean length (the paper's
Figures 5-6). P = E_in / E_end is heavy-tailed (an impact whose grains are all nearly at rest at t_end
has P ~ 1e4), so its mean and paired interval are ruled by a few impacts; E_end, its reciprocal up to
the fixed E_in of a pair, carries the same information with a usable interval."""

TOLERANCE = 0.10
"""A rung is accurate for an observable when the 95% interval of its paired difference contains zero
and its half-width is at most this fraction of the reference mean."""

MIN_PAIRS_FOR_INTERVAL = 3

MAX_PAIRS_PLANNED = 10_000
"""Beyond this many pairs the planning estimate gives up (NaN): the spread is then so large against the
tolerance that no study here could settle the observable."""


def paired_difference(diff: np.ndarray) -> dict[str, float]:
    """Mean of paired differences, their spread and the mean's 95% interval half-width (both NaN below
    three pairs), and n."""
    diff = diff[np.isfinite(diff)]
    n = int(diff.size)
    mean = float(diff.mean()) if n else math.nan
    sd = float(diff.std(ddof=1)) if n >= MIN_PAIRS_FOR_INTERVAL else math.nan
    half = t_quantile_95(n) * sd / math.sqrt(n) if n >= MIN_PAIRS_FOR_INTERVAL else math.nan
    return {"n_pairs": n, "diff_mean": mean, "diff_sd": sd, "diff_half_width": half,
            "diff_ci95_low": mean - half, "diff_ci95_high": mean + half}


def pairs_for_half_width(sd: float, target: float) -> float:
    """How many pairs a study needs for its 95% half-width to reach `target`, if the paired differences
    keep the spread `sd` seen so far: the smallest n >= 3 with t_{0.975, n-1} sd / sqrt(n) <= target.

    The faithful rung costs half an hour of a core per impact, so this is what tells a user whether to
    run more of it: an observable whose interval contains zero but is too wide needs this many pairs in
    all, not an open-ended "more". NaN when the spread is not estimated or the answer exceeds
    MAX_PAIRS_PLANNED."""
    if not (math.isfinite(sd) and math.isfinite(target)) or target <= 0:
        return math.nan
    if sd == 0:
        return float(MIN_PAIRS_FOR_INTERVAL)

    def enough(n: int) -> bool:
        return t_quantile_95(n) * sd / math.sqrt(n) <= target

    low = max(MIN_PAIRS_FOR_INTERVAL, math.ceil((1.959964 * sd / target) ** 2))  # the normal bound
    if low > MAX_PAIRS_PLANNED:
        return math.nan
    if enough(low):
        return float(low)
    high = low
    while not enough(high):  # the half-width falls with n: double, then bisect to the smallest
        if high >= MAX_PAIRS_PLANNED:
            return math.nan
        low, high = high, min(2 * high, MAX_PAIRS_PLANNED)
    while high - low > 1:
        mid = (low + high) // 2
        low, high = (low, mid) if enough(mid) else (mid, high)
    return float(high)


def verdict(stats: dict[str, float], rel: float) -> str:
    """The criterion's answer for one observable: `within` (the interval contains zero and is at most
    TOLERANCE of the reference mean wide), `biased` (the interval excludes zero: more pairs only sharpen
    the bias), `too wide` (contains zero, wider than the tolerance: more pairs may settle it) or
    `no interval` (fewer than three pairs, or no reference mean to scale by)."""
    half, low, high = stats["diff_half_width"], stats["diff_ci95_low"], stats["diff_ci95_high"]
    if not (math.isfinite(half) and math.isfinite(rel)):
        return "no interval"
    if not low <= 0 <= high:
        return "biased"
    return "within" if half <= TOLERANCE * rel else "too wide"


PACKING_OBSERVABLES = ["packing.porosity", "packing.coordination", "packing.surface_roughness_diameters",
                       "packing.depth_diameters"]
"""What a cheaper bed preparation must not change (analysis/packing.py): porosity, coordination number,
surface roughness and depth of the settled bed."""

GROUP_LABELS = {"incident_velocity": "V_in", "moisture": "w"}


def by_point(diff: pd.Series, point: pd.Series) -> dict[str, float]:
    """The interval over impact points: each point's mean paired difference (over its V_in and w),
    then the t-interval of those means. Pairs that share an impact point share its surface, so this is
    the interval to trust when a rung changes the packing; the per-pair one assumes independent pairs."""
    per_point = diff.groupby(point.to_numpy()).mean().to_numpy(float)
    stats = paired_difference(per_point)
    return {"n_points": stats["n_pairs"], "point_half_width": stats["diff_half_width"]}


def _groups(frame: pd.DataFrame, by: list[str]) -> Iterable[tuple[dict[str, float | str], pd.DataFrame]]:
    """All pairs, then each value of each `by` column alone (a shortcut may act on wet beds only), then
    each combination of them."""
    yield {"group": "all", **{k: math.nan for k in GROUP_LABELS}}, frame
    for key in by if len(by) > 1 else []:
        yield from _value_groups(frame, [key])
    yield from _value_groups(frame, by)


def _value_groups(frame: pd.DataFrame, by: list[str]) -> Iterable[tuple[dict[str, float | str], pd.DataFrame]]:
    for values, sub in frame.groupby(by, sort=True):
        values = values if isinstance(values, tuple) else (values,)
        label = " ".join(f"{GROUP_LABELS[k]}={v:g}" for k, v in zip(by, values))
        yield {"group": label, **{k: math.nan for k in GROUP_LABELS},
               **{k: float(v) for k, v in zip(by, values)}}, sub


def convergence_table(rows: pd.DataFrame, observables: list[str] | None = None,
                      by: tuple[str, ...] = ("incident_velocity", "moisture")) -> pd.DataFrame:
    """One row per rung x reference x observable x group (all pairs, then each V_in alone, each w alone
    and each V_in and w; or each value of `by`: beds are paired per moisture only).

    `rows` needs: rung, reference, pair_key, the `by` columns, cpu_time_s, wall_time_s and the
    observables. The reference rung's own rows compare it with itself (difference 0, speedup 1).
    """
    observables = observables or CONVERGENCE_OBSERVABLES
    out = []
    for (rung, reference), own in rows.groupby(["rung", "reference"], sort=False):
        ref = rows[rows.rung == reference].drop_duplicates("pair_key").set_index("pair_key")
        mine = own.drop_duplicates("pair_key").set_index("pair_key")
        common = mine.index.intersection(ref.index)
        paired = mine.loc[common].merge(ref.loc[common], left_index=True, right_index=True, suffixes=("", "_ref"))
        for group, sub in _groups(paired, list(by)) if len(paired) else []:
            timed = sub[sub.ran_on == sub.ran_on_ref] if "ran_on" in sub else sub
            cpu, cpu_ref = timed.cpu_time_s.sum(), timed.cpu_time_s_ref.sum()
            cost = {"impacts_paired": len(sub), "cost_pairs": len(timed),
                    "cpu_s_per_impact": float(timed.cpu_time_s.mean()),
                    "reference_cpu_s_per_impact": float(timed.cpu_time_s_ref.mean()),
                    "wall_s_per_impact": float(timed.wall_time_s.mean()),
                    "reference_wall_s_per_impact": float(timed.wall_time_s_ref.mean()),
                    "speedup_cpu": float(cpu_ref / cpu) if cpu > 0 else math.nan}
            for obs in observables:
                if obs not in sub or f"{obs}_ref" not in sub:
                    continue
                a = pd.to_numeric(sub[obs], errors="coerce").replace([np.inf, -np.inf], np.nan)
                b = pd.to_numeric(sub[f"{obs}_ref"], errors="coerce").replace([np.inf, -np.inf], np.nan)
                both = a.notna() & b.notna()
                stats = paired_difference((a[both] - b[both]).to_numpy(float))
                ref_mean = float(b[both].mean()) if both.any() else math.nan
                rel = abs(ref_mean) if ref_mean and math.isfinite(ref_mean) else math.nan
                answer = verdict(stats, rel)
                points = by_point(a[both] - b[both], sub.loc[both, "point_key"]) if "point_key" in sub else {}
                out.append({
                    "rung": rung, "reference": reference, "observable": obs, **group, **cost, **stats,
                    **points,
                    "rel_point_half_width": points.get("point_half_width", math.nan) / rel,
                    "reference_mean": ref_mean, "rung_mean": float(a[both].mean()) if both.any() else math.nan,
                    "rel_diff": stats["diff_mean"] / rel, "rel_half_width": stats["diff_half_width"] / rel,
                    "zero_in_ci": bool(stats["diff_ci95_low"] <= 0 <= stats["diff_ci95_high"]),
                    "within_tolerance": answer == "within", "verdict": answer,
                    "pairs_for_tolerance": pairs_for_half_width(stats["diff_sd"], TOLERANCE * rel),
                })
    return pd.DataFrame(out)


def markdown_table(table: pd.DataFrame, settings: dict[str, str], order: list[str], group: str = "all") -> str:
    """The pooled ('all') rows, or one group's, as one Markdown row per rung: cost, speedup and every
    observable's paired difference as % of the reference mean with its 95% half-width, and the pair count."""
    pooled = table[table.group == group]
    observables = list(dict.fromkeys(pooled.observable))
    head = ["rung", "vs", "settings", "CPU s/impact", "speedup"] + observables
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for rung in order:
        rows = pooled[pooled.rung == rung]
        if rows.empty:
            continue
        first = rows.iloc[0]
        cells = [rung, first.reference, settings.get(rung, ""), f"{first.cpu_s_per_impact:.3g}",
                 f"{first.speedup_cpu:.3g}x"]
        for obs in observables:
            r = rows[rows.observable == obs]
            cells.append(_cell(r.iloc[0]) if len(r) else "")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


LEGEND = (f"\\* the interval contains zero but is wider than ± {100 * TOLERANCE:.0f}% of the reference mean "
          "(with the pairs a study of that spread would need); \\*\\* the interval excludes zero.\n")
"""What the marks of markdown_table's cells mean, written once under a study's tables."""


def _cell(row: pd.Series) -> str:
    if row.rung == row.reference:
        return f"ref {row.reference_mean:.3g} (n={row.n_pairs})"
    if not math.isfinite(row.rel_half_width):
        return f"{100 * row.rel_diff:+.1f}% (n={row.n_pairs}, no interval)"
    mark = "" if row.within_tolerance else (" *" if row.zero_in_ci else " **")
    points = ""
    n_points = row.get("n_points", math.nan)
    if math.isfinite(n_points) and n_points < row.n_pairs:
        half = row.get("rel_point_half_width", math.nan)
        points = (f"; {int(n_points)} points: ± {100 * half:.1f}%" if math.isfinite(half)
                  else f"; {int(n_points)} points")
    needed = row.get("pairs_for_tolerance", math.nan)
    if mark == " *" and math.isfinite(needed):
        points += f"; ~{int(needed)} pairs for ± {100 * TOLERANCE:.0f}%"
    return f"{100 * row.rel_diff:+.1f} ± {100 * row.rel_half_width:.1f}%{mark} (n={row.n_pairs}{points})"
