"""The speed-against-error figure of a convergence study: one panel per observable.

x: CPU seconds per impact (log axis); y: the rung's paired difference from its reference, as a
percentage of the reference mean, with its 95% interval; the band is the study's tolerance. A rung
whose interval could not be estimated (fewer than three pairs) is drawn as an open marker without bars.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

from .convergence import TOLERANCE
from .observables import REGISTRY

LABELS = {name: o.label for name, o in REGISTRY.items()}
"""Panel titles: each observable's label (analysis/observables/)."""


def cost_tick_subs(costs: pd.Series) -> tuple[float, ...]:
    """Where the cost axis gets labelled ticks in each decade: 1, 2 and 5 where the rungs span less than
    two decades of CPU seconds (decade ticks alone would leave the axis unlabelled), over more the
    decades only (else a panel 4 cm wide prints "1000" into "2000")."""
    costs = costs[costs > 0]
    span = math.log10(costs.max() / costs.min()) if len(costs) else 0.0
    return (1.0,) if span > 2 else (1.0, 2.0, 5.0)


def cost_limits(costs: pd.Series) -> tuple[float, float] | None:
    """One cost axis for every panel, a little wider than the rungs' costs: a panel with no point would
    otherwise get matplotlib's default decade and read as another range of costs."""
    costs = costs[(costs > 0) & costs.map(math.isfinite)]
    return (float(costs.min()) / 1.6, float(costs.max()) * 1.6) if len(costs) else None


def undefined_note(sub: pd.DataFrame) -> str:
    """What an empty panel says: no relative difference is defined when the reference mean is zero
    (a wet bed at these speeds has no thresholded crater) or no pair has the observable."""
    own = sub[sub.rung == sub.reference]
    n = int(own.n_pairs.max()) if len(own) else 0
    mean = float(own.reference_mean.iloc[0]) if len(own) else math.nan
    if n and mean == 0:
        return f"reference mean 0 in all {n} pairs:\nno relative difference"
    return "no pair defines it"


def plot_convergence(table: pd.DataFrame, out_path: Path, group: str = "all") -> Path | None:
    """Draw the pooled (or one group's) rows of a convergence table; None if it holds none."""
    rows = table[table.group == group]
    if rows.empty:
        return None
    observables = list(dict.fromkeys(rows.observable))
    cols = 3
    nrows = math.ceil(len(observables) / cols)
    fig = Figure(figsize=(4.2 * cols, 3.3 * nrows + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, cols, squeeze=False)
    rungs = list(dict.fromkeys(rows.rung))
    colours = {r: f"C{i % 10}" for i, r in enumerate(rungs)}
    markers = {r: "osD^v<>ph*"[i // 10 % 10] for i, r in enumerate(rungs)}
    subs = cost_tick_subs(rows.cpu_s_per_impact)
    xlim = cost_limits(rows.cpu_s_per_impact)
    for ax, obs in zip(axes.flat, observables):
        sub = rows[rows.observable == obs]
        ax.axhspan(-100 * TOLERANCE, 100 * TOLERANCE, color="0.92", zorder=0)
        ax.axhline(0.0, color="0.5", lw=0.8)
        drawn = 0
        for _, r in sub.iterrows():
            x = r.cpu_s_per_impact
            y = 100 * r.rel_diff
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            drawn += 1
            err = 100 * r.rel_half_width
            filled = math.isfinite(err)
            ax.errorbar([x], [y], yerr=[err] if filled else None, fmt=markers[r.rung], ms=6, capsize=3,
                        color=colours[r.rung], mfc=colours[r.rung] if filled else "white")
        ax.set_xscale("log")
        if xlim:
            ax.set_xlim(*xlim)
        if not drawn:
            ax.text(0.5, 0.5, undefined_note(sub), transform=ax.transAxes, ha="center", va="center",
                    fontsize=8, color="0.3", wrap=True)
        ax.xaxis.set_major_locator(LogLocator(base=10, subs=subs))
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_title(LABELS.get(obs, obs))
        ax.set_xlabel("CPU s per impact")
        ax.set_ylabel("paired difference, % of reference")
    for ax in list(axes.flat)[len(observables):]:
        ax.set_visible(False)
    handles = [axes.flat[0].plot([], [], markers[r], color=colours[r], ls="")[0] for r in rungs]
    refs = dict(zip(rows.rung, rows.reference))
    labels = [r if refs[r] == r else f"{r} (vs {refs[r]})" for r in rungs]
    fig.legend(handles, labels, loc="outside lower center", ncol=min(4, len(rungs)), fontsize=8, frameon=False)
    fig.suptitle(f"speed against error ({group}; grey band: ±{100 * TOLERANCE:g}% of the reference mean; "
                 "bars: 95% interval of the paired mean; open: fewer than 3 pairs)", fontsize=9)
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    return out
