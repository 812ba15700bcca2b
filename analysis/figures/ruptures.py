"""The bridge-rupture times of ejecta: when each ejected grain's last liquid bridge broke
(analysis/bridge_times.py), after its impact, against when it cleared h_ej.

One panel per wet regime (analysis/figures/escape.py's grouping), all V_in pooled. A bridge that breaks
before the grain clears h_ej held it only during its launch, so the wet V_ej measured at h_ej already
carries the work the bridge took; one still held at h_ej is pulled on after it is counted. The times are
written next to the figure as a CSV (`RUPTURE_TABLE`), one row per ejected grain.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pandas as pd

from ..bridge_times import rupture_times
from ..files import impacts_dir
from ..observables.context import ImpactContext
from .escape import regime_label, regimes
from .style import SERIES_COLOURS, message_axes, new_figure, save, styled

log = logging.getLogger(__name__)

RUPTURE_TABLE = "bridge_ruptures.csv"
"""Per ejected grain of every wet run: run_id, id, rupture_time_s, never_free, ejection_time_s,
impact_time_s (s after launch)."""


def run_ruptures(workspace: Path, runs: pd.DataFrame, ejecta: pd.DataFrame) -> pd.DataFrame:
    """The rupture times of the ejected grains of every wet run in `runs`, with their ejection and impact times."""
    frames = []
    for run in runs.itertuples():
        ej = ejecta[(ejecta.run_id == run.run_id) & ejecta.ejected.astype(bool)]
        if ej.empty:
            continue
        try:
            times = rupture_times(ImpactContext(impacts_dir(workspace) / run.run_id), ej.id)
        except (OSError, ValueError) as exc:  # a run whose dumps are gone or cut short: left out, said
            log.warning("%s: no bridge-rupture times (%s)", run.run_id, exc)
            continue
        times = times.merge(ej[["id", "ejection_time_s"]], on="id")
        frames.append(times.assign(run_id=run.run_id, impact_time_s=float(run.impact_time_s)))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def _draw_panel(ax, table: pd.DataFrame, regime: dict) -> None:
    rupture = (table.rupture_time_s - table.impact_time_s).to_numpy(float) * 1e3
    ejected = (table.ejection_time_s - table.impact_time_s).to_numpy(float) * 1e3
    top = np.nanmax(np.concatenate([rupture, ejected, [1.0]]))
    bins = np.linspace(0, top * 1.02, 30)
    held = int(table.never_free.sum())
    ax.hist(ejected[np.isfinite(ejected)], bins=bins, color="#bbbbbb", label=f"cleared h_ej (n = {len(table)})")
    ax.hist(rupture[np.isfinite(rupture)], bins=bins, histtype="step", lw=2.0, color=SERIES_COLOURS[2],
            label=f"last bed bridge broke (n = {int(np.isfinite(rupture).sum())}; never free of bridges: {held})")
    before = np.isfinite(rupture) & (rupture <= ejected)
    ax.set_title(f"{regime_label(regime)}: {int(before.sum())} of {len(table)} ejecta free of bridges by h_ej", fontsize=9)
    ax.set_ylabel("ejected grains")
    ax.legend(fontsize=7, loc="upper right")


def fig_bridge_ruptures(workspace: Path, runs: pd.DataFrame | None, ejecta: pd.DataFrame | None,
                        out_path: Path | str) -> Path:
    """The figure (module docstring) and its CSV beside it; a message panel without wet ejecta."""
    found = [] if runs is None or ejecta is None or ejecta.empty else regimes(runs)
    tables = [(regime, run_ruptures(Path(workspace), group, ejecta)) for regime, group in found]
    tables = [(r, t) for r, t in tables if len(t)]
    if tables:
        rows = pd.concat([t.assign(regime=regime_label(r)) for r, t in tables], ignore_index=True)
        rows.to_csv(Path(out_path).with_name(RUPTURE_TABLE), index=False)
    with styled():
        fig = new_figure((7.5, 2.6 * max(len(tables), 1) + 0.6))
        axes = fig.subplots(max(len(tables), 1), 1, squeeze=False, sharex=True).ravel()
        fig.suptitle("Bridge-rupture times of the ejected grains, after their impact (all V_in pooled)")
        if not tables:
            message_axes(axes[0], "no ejected grain in a wet run")
            return save(fig, out_path)
        for ax, (regime, table) in zip(axes, tables):
            _draw_panel(ax, table, regime)
        axes[-1].set_xlabel("time after the impact  (ms)")
        return save(fig, out_path)
