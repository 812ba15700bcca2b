"""The escape-filter figure: the dry ejection speeds' distribution with the escape speeds of one and two
bridges marked, against the wet V_ej measured and the V_ej the filter predicts (analysis/escape.py).

One panel per wet regime (moisture, Bond number, law, viscosity: every capillary setting that differs),
all V_in pooled, against the dry ejecta of the same campaign. It says whether a wet verdict on V_ej is the
liquid slowing the grains or the bridges letting only the fast ones go.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from .. import escape
from .style import SERIES_COLOURS, message_axes, new_figure, save, styled

REGIME_COLUMNS = ("moisture", "capillary.model", "capillary.bond_number", "capillary.viscosity_pa_s",
                  "capillary.bridge_volume_mean_m3")
"""What tells one wet regime from another in the runs table (the capillary block as the runs recorded it)."""

BRIDGES = (1, 2)
"""The numbers of bridges whose escape speed the figure marks."""


def ejected_speeds(ejecta: pd.DataFrame, run_ids) -> np.ndarray:
    rows = ejecta[ejecta.run_id.isin(set(run_ids)) & ejecta.ejected.astype(bool)]
    return pd.to_numeric(rows.ejection_speed_m_s, errors="coerce").dropna().to_numpy(float)


def regimes(runs: pd.DataFrame) -> list[tuple[dict, pd.DataFrame]]:
    """(the regime's capillary numbers, its runs) for every wet regime, in ascending moisture and Bond."""
    wet = runs[pd.to_numeric(runs.moisture, errors="coerce") > 0]
    keys = [c for c in REGIME_COLUMNS if c in wet.columns]
    if wet.empty or "capillary.bridge_volume_mean_m3" not in keys:
        return []
    return [(dict(zip(keys, key if isinstance(key, tuple) else (key,))), group)
            for key, group in wet.groupby(keys, sort=True, dropna=False)]


def regime_filter(runs: pd.DataFrame, regime: dict, dry: np.ndarray) -> dict:
    """The escape speeds and the filtered dry speeds of one regime (mean grain, its recorded bridge)."""
    first = runs.iloc[0]
    d, rho = float(first["grains.diameter_mean_m"]), float(first["grains.density_kg_m3"])
    geometry = str(first.get("geometry", first.get("shortcuts.geometry", "monolayer")))
    angle = math.radians(float(first.get("capillary.contact_angle_deg", 0.0)))
    work = escape.rupture_work_j(str(regime["capillary.model"]), d / 2, float(regime["capillary.bridge_volume_mean_m3"]),
                                 float(first["capillary.surface_tension_n_m"]), angle)
    mass = escape.grain_mass_kg(d, rho, geometry)
    return {"work_j": work, "filters": [escape.filtered(dry, escape.escape_speed_m_s(work, mass, k)) for k in BRIDGES]}


def regime_label(regime: dict) -> str:
    bits = [f"w = {regime['moisture']:g}"]
    if "capillary.bond_number" in regime:
        bits.append(f"Bo = {regime['capillary.bond_number']:.3g}")
    bits += [str(regime.get("capillary.model", ""))]
    if "capillary.viscosity_pa_s" in regime:
        bits.append(f"eta = {regime['capillary.viscosity_pa_s']:.2g} Pa s")
    return ", ".join(b for b in bits if b)


def _draw_panel(ax, dry: np.ndarray, wet: np.ndarray, regime: dict, result: dict) -> None:
    top = max(np.nanmax(dry) if dry.size else 1.0, np.nanmax(wet) if wet.size else 0.0)
    ax.hist(dry, bins=np.linspace(0, top * 1.02, 30), density=True, color="#bbbbbb",
            label=f"dry ejection speeds (n = {dry.size})")
    styles = ("--", "-.")
    for k, f, ls in zip(BRIDGES, result["filters"], styles):
        ax.axvline(f.escape_speed_m_s, color="k", ls=ls, lw=1.2,
                   label=f"escape, {k} bridge{'s' if k > 1 else ''}: {f.escape_speed_m_s:.3g} m/s "
                         f"({100 * f.passing_fraction:.0f}% pass, predicted V_ej {f.mean_speed_m_s:.3g})")
    if wet.size:
        ax.axvline(wet.mean(), color=SERIES_COLOURS[2], lw=2.0,
                   label=f"wet V_ej measured {wet.mean():.3g} m/s (n = {wet.size}; {wet.size}/{dry.size} of the dry count)")
    else:
        ax.text(0.98, 0.5, "no wet ejecta", transform=ax.transAxes, ha="right")
    ax.set_title(f"{regime_label(regime)}: bridge work {result['work_j']:.3g} J", fontsize=9)
    ax.set_ylabel("density  (s/m)")
    ax.legend(fontsize=7, loc="upper right")


def fig_escape_filter(runs: pd.DataFrame | None, ejecta: pd.DataFrame | None, out_path: Path | str) -> Path:
    """The figure (module docstring); a message panel when the campaign has no dry ejecta or no wet runs."""
    found = [] if runs is None or ejecta is None or ejecta.empty else regimes(runs)
    dry_ids = [] if runs is None else runs.run_id[pd.to_numeric(runs.moisture, errors="coerce") == 0]
    dry = np.array([]) if ejecta is None or ejecta.empty else ejected_speeds(ejecta, dry_ids)
    with styled():
        fig = new_figure((7.5, 2.8 * max(len(found), 1) + 0.6))
        axes = fig.subplots(max(len(found), 1), 1, squeeze=False, sharex=True).ravel()
        fig.suptitle("Escape filter: dry ejection speeds against the wet V_ej (all V_in pooled)")
        if not found or not dry.size:
            message_axes(axes[0], "needs dry ejecta and wet runs with a capillary block")
            return save(fig, out_path)
        for ax, (regime, group) in zip(axes, found):
            _draw_panel(ax, dry, ejected_speeds(ejecta, group.run_id), regime, regime_filter(group, regime, dry))
        axes[-1].set_xlabel("speed as the grain cleared h_ej  (m/s)")
        return save(fig, out_path)
