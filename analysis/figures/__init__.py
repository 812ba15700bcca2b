"""Figures of a splash campaign: analogues of Dun et al. 2022 (Processes 10, 52), Figures 4-10.

* :mod:`.summary`   -- Figures 7-10 against V_in from ``tables/summary`` (one line per moisture w,
  95 % intervals; open markers where there is none) and the ejection-speed histogram
* :mod:`.snapshot`  -- one impact at one time (Figures 4-6): grains by speed, contact forces,
  compression / tension chains, each drawable into a given Axes
* :mod:`.selection` -- which run(s) Figures 4-6 show: one panel per moisture level at V_in = 5 m/s,
  all of one repeat, each 10 ms after its own impact
* :mod:`.bridges`   -- a Figure 6 companion: the bridges pulling between grains that do not touch
* :mod:`.escape`    -- the escape filter: dry ejection speeds against the wet V_ej, with the escape
  speeds of one and two bridges
* :mod:`.ruptures`  -- when each ejected grain's last bridge broke, against when it cleared h_ej
* :mod:`.style`     -- rc style, resolution, colours, save helpers

:func:`draw_all` writes all of them into ``<workspace>/figures/`` and records in
``figures/figures.json`` (:data:`META_FILE`) which runs and times Figures 4-6 show.  Every ``fig*``
function returns the path written, or ``None`` (with a logged warning) when its input does not
exist.  This package must not import the ``campaign`` package.
"""

from __future__ import annotations

import logging
import sys
import types
from pathlib import Path
from typing import Any

import pandas as pd

from ..contacts import PAIR_KEYWORDS, contact_frame
from ..files import FIGURES, TABLES, atomic_write_json
from ..tables import read_table
from . import bridges, style  # noqa: F401  (bridges registers the separated_bridges kind of plot_scenes)
from .escape import fig_escape_filter
from .ruptures import fig_bridge_ruptures
from .selection import SPLASH_VIEW_DELAY_S, V_TARGET_M_S, Panel, choose_run, select_panels, view_time
from .snapshot import (
    ColourScale,
    RunView,
    Scene,
    WidthScale,
    Window,
    chain_scale,
    crater_window,
    draw_contact_forces,
    draw_force_chains,
    draw_grains_speed,
    fig04_grains_speed,
    fig05_contact_forces,
    fig06_force_chains,
    force_scale,
    load_contacts,
    load_run,
    plot_contact_forces,
    plot_force_chains,
    plot_grains_speed,
    plot_scenes,
    run_contacts,
    run_scene,
    run_window,
    shared_window,
    speed_scale,
)
from .style import COMPRESSION_COLOUR, SERIES_COLOURS, SERIES_MARKERS, STYLE, TENSION_COLOUR, fmt_ms, fmt_w
from .summary import (
    G_M_S2,
    OPEN_MARKER_NOTE,
    Series,
    draw_ejecta_hist,
    draw_vs_velocity,
    extra_axes,
    fig07_energy_ratio,
    fig08_restitution,
    fig09_ejection_speed,
    fig10_ejected_number,
    fig_ejecta_speed_hist,
    mean_diameter,
    plot_vs_velocity,
)

__all__ = [
    "G_M_S2", "FIGURE_FILES", "META_FILE", "PAIR_KEYWORDS", "DPI", "STYLE", "COMPRESSION_COLOUR",
    "TENSION_COLOUR", "SPLASH_VIEW_DELAY_S", "V_TARGET_M_S", "OPEN_MARKER_NOTE",
    "Window", "RunView", "Scene", "Panel", "Series", "ColourScale", "WidthScale",
    "plot_vs_velocity", "draw_vs_velocity", "fig07_energy_ratio", "fig08_restitution",
    "fig09_ejection_speed", "fig10_ejected_number", "fig_ejecta_speed_hist", "draw_ejecta_hist",
    "load_run", "crater_window", "run_window", "shared_window", "contact_frame", "load_contacts",
    "run_contacts", "run_scene", "speed_scale", "force_scale", "chain_scale",
    "draw_grains_speed", "draw_contact_forces", "draw_force_chains", "plot_scenes",
    "plot_grains_speed", "plot_contact_forces", "plot_force_chains",
    "fig04_grains_speed", "fig05_contact_forces", "fig06_force_chains",
    "choose_run", "select_panels", "view_time", "draw_all", "extra_axes", "mean_diameter", "fmt_w", "fmt_ms",
]

log = logging.getLogger(__name__)

# names of the single-module figures.py, kept for their users
_SERIES_COLOURS = SERIES_COLOURS
_SERIES_MARKERS = SERIES_MARKERS
_mean_diameter = mean_diameter
_extra_axes = extra_axes
_fmt_w = fmt_w

#: File names written by :func:`draw_all`, in the order of the paper.
FIGURE_FILES: dict[str, str] = {
    "grains_speed": "fig04_grains_speed.png",
    "contact_forces": "fig05_contact_forces.png",
    "force_chains": "fig06_force_chains.png",
    "energy_ratio": "fig07_energy_ratio.png",
    "e_r": "fig08_restitution.png",
    "v_ej": "fig09_ejection_speed.png",
    "n_ej": "fig10_ejected_number.png",
    "ejecta_hist": "fig_ejecta_speed_hist.png",
    "separated_bridges": "fig06_separated_bridges.png",
    "escape_filter": "fig_escape_filter.png",
    "bridge_ruptures": "fig_bridge_ruptures.png",
}

META_FILE = "figures.json"
"""Written by :func:`draw_all` next to the figures: ``panels`` (run, case, repeat, bed, the time
shown after launch and after the impact, contacts time, window of each panel of Figures 4-6, by
ascending w), ``figures`` (the run ids each of Figures 4-6 shows), ``run`` (the panel of the highest
moisture, as before the panels), ``selection`` and ``skipped`` (figures not drawn, with the reason).
Read by analysis.report for the captions."""

_SUMMARY_FIGURES = (("energy_ratio", fig07_energy_ratio), ("e_r", fig08_restitution),
                    ("v_ej", fig09_ejection_speed), ("n_ej", fig10_ejected_number))
_IMPACT_KINDS = ("grains_speed", "contact_forces", "force_chains", "separated_bridges")
_PAIR_KINDS = ("contact_forces", "force_chains", "separated_bridges")
"""The impact figures drawn from the pair dump."""


class _Package(types.ModuleType):
    """The package's ``DPI`` is :data:`style.DPI`, read and set there (the resolution of the PNGs)."""

    DPI = property(lambda self: style.DPI, lambda self, value: setattr(style, "DPI", value))


sys.modules[__name__].__class__ = _Package


# --------------------------------------------------------------------------- Figures 7-10, histogram


def _draw_summary_figures(out: Path, runs, cases, ejecta, skipped: dict[str, str]) -> list[Path]:
    """Figures 7-10 from the summary table ``cases``, the histogram from the ejecta."""
    written = []
    if cases is not None:
        d = mean_diameter(runs)
        written += [fn(cases, out / FIGURE_FILES[obs], d_mean_m=d) for obs, fn in _SUMMARY_FIGURES]
    else:
        log.warning("%s: no summary table: Figures 7-10 skipped", out.parent / "tables")
        skipped.update({FIGURE_FILES[obs]: "no summary table in tables/" for obs, _ in _SUMMARY_FIGURES})
    if ejecta is not None or runs is not None:
        levels = runs["moisture"].dropna().unique() if runs is not None and "moisture" in runs.columns else None
        written.append(fig_ejecta_speed_hist(ejecta, out / FIGURE_FILES["ejecta_hist"], moisture_levels=levels))
    else:
        skipped[FIGURE_FILES["ejecta_hist"]] = "no ejecta or runs table in tables/"
    return written


def _draw_diagnostics(workspace: Path, out: Path, runs, ejecta, skipped: dict[str, str]) -> list[Path]:
    """The figures that explain a wet verdict (the escape filter, the bridge-rupture times), where the
    campaign has wet runs with a capillary block."""
    wet = runs is not None and "capillary.bridge_volume_mean_m3" in runs.columns and (runs.moisture > 0).any()
    if not wet or ejecta is None or ejecta.empty:
        for key in ("escape_filter", "bridge_ruptures"):
            skipped[FIGURE_FILES[key]] = "no wet runs or no ejecta in tables/"
        return []
    return [fig_escape_filter(runs, ejecta, out / FIGURE_FILES["escape_filter"]),
            fig_bridge_ruptures(workspace, runs, ejecta, out / FIGURE_FILES["bridge_ruptures"])]


# --------------------------------------------------------------------------- Figures 4-6


def _panel_title(panel: Panel, view: RunView, several: bool) -> str:
    if not several:
        return view.describe(panel.impact_time_s)
    after = "" if panel.impact_time_s is None else f" ({fmt_ms(view.time_s - panel.impact_time_s)} after impact)"
    w = "" if panel.moisture is None else f"w = {fmt_w(panel.moisture)} kg/kg,  "
    return f"{w}t = {fmt_ms(view.time_s)}{after}\nrun {panel.run_id}"


def _common_title(panels: list[Panel], time_s: float | None) -> str:
    p = panels[0]
    bits = [] if p.incident_velocity is None else [f"$V_{{in}}$ = {p.incident_velocity:g} m/s"]
    bits += [] if p.repeat is None else [f"repeat {p.repeat}"]
    bits += [] if p.bed_index is None else [f"bed {p.bed_index}"]
    if time_s is not None:
        bits.append(f"t = {fmt_ms(time_s)} after launch")
    elif all(q.delay_s is not None for q in panels):
        bits.append(f"{fmt_ms(p.delay_s)} after each run's impact")
    return ",  ".join(bits)


def _panel_meta(panel: Panel, view: RunView, window: Window, contacts) -> dict[str, Any]:
    return {
        "run_id": panel.run_id, "case_id": view.statepoint.get("case_id"),
        "incident_velocity_m_s": panel.incident_velocity, "moisture": panel.moisture,
        "repeat": view.statepoint.get("repeat", panel.repeat), "bed_index": panel.bed_index,
        "requested_time_s": panel.time_s, "time_s": view.time_s, "timestep": view.snapshot.timestep,
        "impact_time_s": panel.impact_time_s,
        "after_impact_s": None if panel.impact_time_s is None else view.time_s - panel.impact_time_s,
        "contacts_time_s": None if contacts is None else contacts[1],
        "window_m": {"x_impact": window.xc, "x0": window.x0, "x1": window.x1, "z0": window.z0, "z1": window.z1},
    }


def _load_panels(panels: list[Panel]) -> list[tuple[Panel, RunView, Any]]:
    """(panel, view at its time, contacts or None) of each panel."""
    loaded = []
    for p in panels:
        view = load_run(p.run_dir, p.time_s)
        loaded.append((p, view, run_contacts(p.run_dir, view)))
    return loaded


def _draw_impact_figures(out: Path, panels: list[Panel], time_s: float | None, meta: dict) -> list[Path]:
    """Figures 4-6, one panel per selected run (one window size for all), and their records."""
    loaded = _load_panels(panels)
    several = len(loaded) > 1
    windows = [run_window(view) for _, view, _ in loaded]
    windows = shared_window(windows) if several else windows
    title = _common_title(panels, time_s) if several else None
    scenes = [run_scene(view, w, None, _panel_title(p, view, several), f"w = {fmt_w(p.moisture)}"
                        if p.moisture is not None else p.run_id) for (p, view, _), w in zip(loaded, windows)]
    written = [plot_scenes("grains_speed", scenes, out / FIGURE_FILES["grains_speed"], title=title)]
    meta["figures"] = {FIGURE_FILES["grains_speed"]: [p.run_id for p in panels]}
    paired = [(sc, view, c) for sc, (_, view, c) in zip(scenes, loaded) if c is not None]
    if paired:
        pair_scenes = [run_scene(view, sc.window, c, sc.title, sc.name) for sc, view, c in paired]
        for kind in _PAIR_KINDS:
            written.append(plot_scenes(kind, pair_scenes, out / FIGURE_FILES[kind], title=title))
            meta["figures"][FIGURE_FILES[kind]] = [view.run_dir.name for _, view, _ in paired]
    else:
        reason = "; ".join(f"run {p.run_id} has no dump.pairs (contact forces)" for p in panels)
        meta["skipped"].update({FIGURE_FILES[k]: reason for k in _PAIR_KINDS})
    meta["panels"] = [_panel_meta(p, view, w, c) for (p, view, c), w in zip(loaded, windows)]
    meta["run"] = meta["panels"][-1]
    return written


def _selection_meta(panels: list[Panel], runs: pd.DataFrame | None, case_run_id, time_s, delay_s) -> dict:
    """How the panels were chosen, and the moisture levels at their V_in that none shows."""
    levels: list[float] = []
    if runs is not None and {"moisture", "incident_velocity"} <= set(runs.columns) and panels and case_run_id is None:
        v = panels[0].incident_velocity
        at_v = runs if v is None else runs[pd.to_numeric(runs["incident_velocity"], errors="coerce").sub(v).abs() < 1e-9]
        shown = {round(p.moisture, 12) for p in panels if p.moisture is not None}
        levels = sorted({round(float(w), 12) for w in pd.to_numeric(at_v["moisture"], errors="coerce").dropna()} - shown)
    return {"case_run_id": case_run_id, "v_target_m_s": V_TARGET_M_S, "explicit_time_s": time_s,
            "delay_after_impact_s": None if time_s is not None else delay_s, "moisture_not_shown": levels}


# --------------------------------------------------------------------------- everything


def draw_all(workspace: Path, case_run_id: str | None = None, time_s: float | None = None, *,
             delay_s: float = SPLASH_VIEW_DELAY_S) -> list[Path]:
    """Write every figure into ``<workspace>/figures/`` and return the paths written.

    Figures 7-10 and the ejecta histogram come from ``tables/``.  Figures 4-6 show the runs of
    :func:`select_panels`: one panel per moisture level, all of one repeat at the V_in closest to
    5 m/s, each ``delay_s`` after its own impact (clipped to its end; the last snapshot without a
    splash.json), on one colour scale; or the run ``case_run_id`` alone.  An explicit ``time_s``
    is a time after launch, for every panel.  Figures whose inputs are missing (no tables, no
    dumps, no ``dump.pairs``) are skipped with a logged warning, and an older file of that name is
    removed.  ``figures/figures.json`` (:data:`META_FILE`) records the runs and times shown and
    why any figure was skipped.  An unknown ``case_run_id`` raises FileNotFoundError before
    anything is drawn."""
    workspace = Path(workspace)
    out = workspace / FIGURES
    out.mkdir(parents=True, exist_ok=True)
    tables = workspace / TABLES
    runs, cases, ejecta = (read_table(tables, name) for name in ("runs", "summary", "ejecta"))
    panels = select_panels(workspace, runs, case_run_id, time_s, delay_s=delay_s)  # a wrong id fails first
    meta: dict[str, Any] = {"skipped": {}}
    written = _draw_summary_figures(out, runs, cases, ejecta, meta["skipped"])
    written += _draw_diagnostics(workspace, out, runs, ejecta, meta["skipped"])
    if panels:
        meta["selection"] = _selection_meta(panels, runs, case_run_id, time_s, delay_s)
        written += _draw_impact_figures(out, panels, time_s, meta)
    else:
        log.warning("%s: no run with a dump.full: Figures 4-6 skipped", workspace)
        meta["skipped"].update({FIGURE_FILES[k]: "no run folder with a dump.full" for k in _IMPACT_KINDS})
    _write_meta(out, meta)
    return written


def _write_meta(out: Path, meta: dict) -> None:
    """Write figures.json; remove skipped figures' files so no stale one (of another run or
    an older table) is left to be mistaken for the current one."""
    for name in meta.get("skipped", {}):
        (out / name).unlink(missing_ok=True)
    atomic_write_json(out / META_FILE, meta)
