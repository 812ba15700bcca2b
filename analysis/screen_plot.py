"""The screening figure: mu* against sigma, one panel per quantity, each parameter labelled.

Morris's reading: a parameter far from the origin matters; high sigma against mu* means its effect
depends on where the others are (non-linear, or interacting). Bars are the 95% bootstrap intervals over
impact points. Discrete parameters (fractional factorial) have no sigma and are drawn on the mu* axis
as open squares.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def _panel(ax, part: pd.DataFrame, title: str) -> None:
    for _, r in part.iterrows():
        morris = r.design == "morris" and math.isfinite(r.sigma)
        x = r.sigma if morris else 0.0
        xerr = [[max(x - r.sigma_low, 0)], [max(r.sigma_high - x, 0)]] if morris else None
        yerr = [[max(r.mu_star - r.mu_star_low, 0)], [max(r.mu_star_high - r.mu_star, 0)]]
        ax.errorbar([x], [r.mu_star], xerr=xerr, yerr=yerr, fmt="o" if morris else "s",
                    mfc=None if morris else "none", ms=5, capsize=2, lw=0.8)
        ax.annotate(r.parameter.partition(".")[2], (x, r.mu_star), fontsize=7, xytext=(3, 3),
                    textcoords="offset points")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("sigma", fontsize=8)
    ax.set_ylabel("mu*", fontsize=8)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.tick_params(labelsize=7)


def screen_figure(table: pd.DataFrame, path: Path) -> Path:
    """figures/screen.png from tables/screen.csv; returns the path."""
    names = list(dict.fromkeys(table.quantity))
    cols = min(3, len(names))
    rows = math.ceil(len(names) / cols)
    fig = Figure(figsize=(3.6 * cols, 3.0 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    for i, name in enumerate(names):
        part = table[table.quantity == name]
        first = part.iloc[0]
        title = f"{name}: {first.statistic} of {first.observable} at w = {first.moisture:g}"
        _panel(fig.add_subplot(rows, cols, i + 1), part.dropna(subset=["mu_star"]), title)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    return path
