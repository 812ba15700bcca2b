"""The calibration figure: where the posterior puts the calibrated settings, and where the sets ran.

One panel per pair of calibrated parameters (one panel of the weights along the axis for a single
parameter): the candidate cloud coloured by posterior weight (darker: more weight), the sets run
marked by round, and the MAP as a star. Axes are in the settings' own units.
"""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def calibration_figure(candidates: np.ndarray, weights: np.ndarray, sets: pd.DataFrame, keys: list[str],
                       path: Path) -> Path:
    """figures/calibration.png; `candidates` in the settings' units (one column per key), `sets` is
    tables/calibration.csv. Returns the path."""
    pairs = list(combinations(range(len(keys)), 2)) or [(0, None)]
    fig = Figure(figsize=(max(4.6 * len(pairs), 6.4), 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    order = np.argsort(weights)
    best = candidates[int(np.argmax(weights))]
    for k, (i, j) in enumerate(pairs):
        ax = fig.add_subplot(1, len(pairs), k + 1)
        if j is None:
            ax.scatter(candidates[order, i], weights[order], s=4, c="0.3")
            ax.set_ylabel("posterior weight", fontsize=8)
            for r, part in sets.groupby("round"):
                ax.plot(part[keys[i]], np.zeros(len(part)), "|", ms=12, label=f"round {r} sets")
        else:
            sc = ax.scatter(candidates[order, i], candidates[order, j], c=weights[order], s=4, cmap="Greys")
            fig.colorbar(sc, ax=ax, label="posterior weight")
            for r, part in sets.groupby("round"):
                ax.plot(part[keys[i]], part[keys[j]], "o", mfc="none", ms=6, label=f"round {r} sets")
            ax.plot([best[i]], [best[j]], "*", color="tab:red", ms=12, label="MAP")
            ax.set_ylabel(keys[j], fontsize=8)
        ax.set_xlabel(keys[i], fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=6, loc="best")
    fig.suptitle("Calibration: the posterior over the calibrated settings\n(uniform prior on the screened ranges; "
                 "darker = more weight)", fontsize=9)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    return path
