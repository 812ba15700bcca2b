"""A one-page HTML report of a campaign workspace: ``<workspace>/report.html``.

The page is rendered from the Jinja template ``analysis/templates/report.html.j2`` (autoescape on:
every value from the workspace is escaped).  It opens from ``file://`` without a server: styles are
inline and the figures are referenced relatively (``figures/*.png``), the tables likewise
(``tables/*.csv``, ``*.parquet``), so the workspace folder can be moved or archived as a whole.  It
shows the campaign name (``sweep.json`` key ``name``), how many runs have finished, the settled beds
(``tables/beds``), the per-case summary (mean and 95 % confidence interval of each observable), the
paper's statements as checks (``tables/claims``), the dry splash numbers against laboratory measurements
(``tables/experiments``, :mod:`analysis.experiments`), the figures of :mod:`analysis.figures` with
captions naming the runs and times shown (from ``figures/figures.json``), the speed-against-error
study when there is one (``tables/convergence.md``, ``figures/convergence.png``) and links to the
tables.

This module must not import the ``campaign`` package.
"""

from __future__ import annotations

import datetime as _dt
import math
from collections import Counter
from functools import lru_cache
from pathlib import Path
from typing import Any

import jinja2
import numpy as np
import pandas as pd
from markupsafe import Markup

from .claims import CONTRADICTED, NOT_REPRODUCED, NOT_SHOWN, NOT_TESTABLE, REPRODUCED
from .convergence import TOLERANCE
from .figures import FIGURE_FILES, META_FILE, draw_all, extra_axes, fmt_ms
from .files import FIGURES, STATUS, SWEEP, TABLES, atomic_write_text, impacts_dir, read_json
from .observables import get, names
from .tables import MIN_VALUES_FOR_INTERVAL, read_table

__all__ = ["write_report", "render_report", "report_context", "summary_display_table", "claims_rows",
           "experiments_rows", "markdown_table_rows", "CAPTIONS", "TEMPLATE"]

TEMPLATE_DIR = Path(__file__).with_name("templates")
TEMPLATE = "report.html.j2"

#: Observables of the summary table: (column prefix, header with unit), those shown in "report".
_OBS_COLUMNS: list[tuple[str, str]] = [(name, get(name).header(long=True)) for name in names("report")]

_BARS = ("Markers: mean over the repeats; bars: 95% confidence interval of the mean; open markers without "
         f"a bar: no interval (fewer than {MIN_VALUES_FOR_INTERVAL} values).")

#: Caption of each figure file, HTML (the runs and times shown are added from figures.json).
CAPTIONS: dict[str, str] = {
    FIGURE_FILES["grains_speed"]: (
        "Analogue of the paper's Figure 4. The grains of one impact per moisture level, drawn as circles of "
        "their true radius (side view of the monolayer), coloured by their speed |v| in m/s on one scale for "
        "all panels, zoomed on the crater. The dashed line is the bed surface before the impact; the incident "
        "grain is outlined in red, or its position is given below the panels when it has flown out of the "
        "view. It shows the crater and the ejected grains in the air."
    ),
    FIGURE_FILES["contact_forces"]: (
        "Analogue of Figure 5. Every pair force of the same snapshots as a line between the two grain "
        "centres, coloured by its magnitude |F| in newtons on one logarithmic scale (the strongest on top "
        "and thicker). It shows how the bed carries the load of the impact, in particular around the crater."
    ),
    FIGURE_FILES["force_chains"]: (
        "Analogue of Figure 6. The same pairs split by the sign of the normal force: compression "
        "(f<sub>n</sub> &gt; 0, grains pressed together) and tension (f<sub>n</sub> &lt; 0, liquid "
        "bridges pulling grains together). On dry sand there is no tension; on wet sand tension chains "
        "hold the surface grains and the ejecta back."
    ),
    FIGURE_FILES["energy_ratio"]: (
        "Analogue of Figure 7. Energy ratio P = m<sub>in</sub>V<sub>in</sub><sup>2</sup> / "
        "&Sigma; m<sub>i</sub>V<sub>i</sub><sup>2</sup> (kinetic energy of the incident grain before "
        "the impact over that of all grains at the end; P &gt; 1 means dissipation) against the "
        "incident speed V<sub>in</sub>, one line per moisture content w. " + _BARS
        + " Top axis: V<sub>in</sub>/&radic;(g&lang;d&rang;)."
    ),
    FIGURE_FILES["e_r"]: (
        "Analogue of Figure 8. Restitution coefficient e<sub>r</sub> (rebound speed / impact speed) of "
        "the incident grain against V<sub>in</sub>, per moisture w. " + _BARS + " Impacts where the "
        "incident grain stays trapped have no e<sub>r</sub> and do not enter the mean."
    ),
    FIGURE_FILES["v_ej"]: (
        "Analogue of Figure 9. Mean ejection speed V<sub>ej</sub> (m/s) of the grains ejected by one "
        "impact against V<sub>in</sub>, per moisture w, over the impacts that ejected at least one grain. "
        + _BARS
    ),
    FIGURE_FILES["n_ej"]: (
        "Analogue of Figure 10. Number of ejected grains N<sub>ej</sub> per impact against "
        "V<sub>in</sub>, per moisture w. " + _BARS
    ),
    FIGURE_FILES["ejecta_hist"]: (
        "Distribution of the ejection speeds of all ejected grains (all incident speeds pooled), one "
        "panel per moisture w, with the maximum-likelihood log-normal fit (scipy.stats.lognorm, "
        "location 0); the legend gives its shape &sigma; (standard deviation of ln v) and median."
    ),
    FIGURE_FILES["separated_bridges"]: (
        "Companion of Figure 6. Of the same pairs, the liquid bridges that pull between grains that do not "
        "touch (overlap &delta; &lt; 0 and f<sub>n</sub> &lt; 0): a pull across a gap is a bridge's, never a "
        "contact's, so this is the bridge network the paper's tension chains stand for."
    ),
    FIGURE_FILES["escape_filter"]: (
        "Why the wet V<sub>ej</sub> is what it is. The dry ejection speeds (all V<sub>in</sub>), with the "
        "escape speeds &radic;(2kW/m) of a mean grain held by k = 1 and 2 bridges (W: the work to pull one "
        "mean pair's bridge to its rupture distance under the run's own force law), the share of the dry "
        "ejecta faster than each and the mean of &radic;(v<sup>2</sup> &minus; v<sub>k</sub><sup>2</sup>) "
        "over them (the V<sub>ej</sub> the filter predicts), against the wet V<sub>ej</sub> measured; one "
        "panel per wet regime."
    ),
    FIGURE_FILES["bridge_ruptures"]: (
        "When each ejected grain's last liquid bridge broke (the first motion sample after the last one with "
        "a grain within the pair's rupture distance), after its impact, against when it cleared h<sub>ej</sub>; "
        "one panel per wet regime, all V<sub>in</sub> pooled. figures/bridge_ruptures.csv holds the times."
    ),
}

_ORDER = ["grains_speed", "contact_forces", "force_chains", "separated_bridges", "energy_ratio", "e_r", "v_ej",
          "n_ej", "ejecta_hist", "escape_filter", "bridge_ruptures"]
_IMPACT_FIGURES = {FIGURE_FILES[k] for k in ("grains_speed", "contact_forces", "force_chains", "separated_bridges")}
_VERDICT_CLASS = {REPRODUCED: "ok", CONTRADICTED: "no", NOT_SHOWN: "open", NOT_REPRODUCED: "no", NOT_TESTABLE: "na"}
#: Columns of the beds table the report shows, with their headers.
_BED_COLUMNS = {"bed_id": "bed", "moisture": "w (kg/kg)", "youngs_modulus_pa": "E (Pa)",
                "packing.porosity": "porosity (–)", "packing.coordination": "coordination (–)",
                "packing.surface_roughness_diameters": "surface roughness (<d>)",
                "packing.depth_diameters": "depth (<d>)", "wall_time_s": "wall time (s)"}
_TABLE_LINKS = [("runs", "one row per impact, every setting as section.field"),
                ("summary", "one row per case: mean, std, sem, 95% CI and count per observable"),
                ("ejecta", "one row per ejected grain"),
                ("beds", "one row per settled bed: packing and cost"),
                ("claims", "the paper's statements: test, measured value, 95% interval, verdict"),
                ("experiments", "dry splash numbers against laboratory measurements: experiment, campaign "
                 "mean and 95% interval at the same speed, difference"),
                ("convergence", "speed against error: paired differences per rung and observable")]


# --------------------------------------------------------------------------- formatting


def _sig(x: Any, digits: int = 3) -> str:
    """A number with ``digits`` significant digits, '–' for NaN / missing."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return "–"
    if not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if -3 <= mag < 5:
        decimals = max(digits - 1 - mag, 0)
        return f"{x:.{decimals}f}"
    return f"{x:.{digits - 1}e}"


def _ms(t: Any) -> str | None:
    return None if t is None else fmt_ms(t)


def _g(x: Any) -> str | None:
    return None if x is None else f"{float(x):g}"


def summary_display_table(summary: pd.DataFrame) -> pd.DataFrame:
    """The summary as shown in the report: one row per case, units in the headers, per
    observable its mean and the 95 % confidence interval of the mean (3 significant digits;
    '–' where undefined: no value, or too few values), and the fraction of impacts where
    the incident grain rebounded."""
    keys = [("V_in (m/s)", "incident_velocity"), ("w (kg/kg)", "moisture")]
    extra = extra_axes(summary)
    s = summary.sort_values([c for _, c in keys if c in summary.columns] + extra).reset_index(drop=True)
    cols: dict[tuple[str, str], list[str]] = {}
    for header, c in keys:
        if c in s.columns:
            cols[(header, "")] = [f"{float(v):g}" if pd.notna(v) else "–" for v in s[c]]
    for c in extra:
        cols[(str(c), "")] = [str(v) for v in s[c]]
    if "impacts" in s.columns:
        cols[("impacts", "")] = [str(int(v)) if pd.notna(v) else "–" for v in s["impacts"]]
    for obs, header in _OBS_COLUMNS:
        if f"{obs}_mean" not in s.columns:
            continue
        cols[(header, "mean")] = [_sig(v) for v in s[f"{obs}_mean"]]
        lo = s.get(f"{obs}_ci95_low", pd.Series(np.nan, index=s.index))
        hi = s.get(f"{obs}_ci95_high", pd.Series(np.nan, index=s.index))
        cols[(header, "95% CI")] = [
            f"{_sig(a)} – {_sig(b)}" if pd.notna(a) and pd.notna(b) and np.isfinite(a) and np.isfinite(b) else "–"
            for a, b in zip(lo, hi)
        ]
    if "rebounded_mean" in s.columns:
        cols[("rebound fraction (–)", "")] = [_sig(v, 2) for v in s["rebounded_mean"]]
    frame = pd.DataFrame(cols)
    frame.columns = pd.MultiIndex.from_tuples(frame.columns)
    return frame


def claims_rows(claims: pd.DataFrame) -> list[dict[str, str]]:
    """The claims table as the report shows it: verdict and its cell class, the statement and its
    section, the test, the measured value with its interval and n, the paper's value, why, and what
    would decide it (detectable effect at this n; impact points needed)."""
    rows = []
    for _, c in claims.iterrows():
        value = "–"
        if pd.notna(c.measured):
            interval = f" [{_sig(c.ci95_low)}, {_sig(c.ci95_high)}]" if pd.notna(c.ci95_low) else " (no interval)"
            value = f"{_sig(c.measured)}{interval}, n = {int(c.n)}"
        rows.append({"css": _VERDICT_CLASS.get(c.verdict, "na"), "verdict": str(c.verdict),
                     "statement": str(c.statement), "section": str(c.section), "test": str(c.test),
                     "value": value, "paper": str(c.paper), "why": str(c.why), "decide": _decide_cell(c)})
    return rows


def _decide_cell(c: pd.Series) -> str:
    """The effect a campaign of this n detects (80% power, two-sided 5%) and the impact points that
    would decide the claim at the observed effect; '–' where undefined or in a claims.csv without them."""
    mde, need = c.get("min_detectable_effect"), c.get("points_needed")
    if not (pd.notna(mde) and math.isfinite(float(mde))):
        return "–"
    points = f"; {int(need)} points" if pd.notna(need) and math.isfinite(float(need)) else ""
    return f"{_sig(mde)}{points}"


def experiments_rows(experiments: pd.DataFrame) -> dict[str, Any]:
    """The experiments table as the report shows it: the labels of its values, and per row the
    source, grain class, quantity, condition, the experiment's value (+- its standard deviation),
    the campaign's mean with its interval and n, the difference and the note."""
    rows = []
    for _, r in experiments.iterrows():
        sd = f" ± {_sig(r.experiment_sd, 2)}" if pd.notna(r.experiment_sd) else ""
        campaign = "–"
        if pd.notna(r.campaign_mean):
            interval = f" [{_sig(r.campaign_ci95_low)}, {_sig(r.campaign_ci95_high)}]" \
                if pd.notna(r.campaign_ci95_low) else " (no interval)"
            campaign = f"{_sig(r.campaign_mean)}{interval}, n = {int(r.campaign_n)}"
        rows.append({"source": str(r.citation), "grain_class": str(r.grain_class), "quantity": str(r.quantity),
                     "condition": str(r.condition), "experiment": f"{_sig(r.experiment_value)}{sd}",
                     "campaign": campaign, "difference": _sig(r.difference),
                     "note": "" if pd.isna(r.note) else str(r.note)})
    labels = sorted({str(x) for x in experiments.get("label", pd.Series(dtype=str)).dropna()})
    return {"labels": labels, "rows": rows}


def markdown_table_rows(text: str) -> tuple[list[str], list[list[str]]]:
    """Header and body cells of the first pipe table of a Markdown text (the separator row left
    out); empty when there is none."""
    lines = [ln.strip() for ln in text.splitlines()]
    table = []
    for ln in lines:
        if ln.startswith("|"):
            table.append([cell.strip() for cell in ln.strip("|").split("|")])
        elif table:
            break
    table = [row for row in table if not all(cell and set(cell) <= set(":- ") for cell in row)]
    return (table[0], table[1:]) if table else ([], [])


# --------------------------------------------------------------------------- sections


def _run_states(workspace: Path) -> Counter:
    states: Counter = Counter()
    folder = impacts_dir(workspace)
    if not folder.is_dir():
        return states
    for run_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
        status = read_json(run_dir / STATUS)
        states[str(status.get("state", "unknown")) if status else "not started"] += 1
    return states


def _levels(runs: pd.DataFrame | None, col: str) -> str | None:
    if runs is None or not len(runs) or col not in runs.columns:
        return None
    return ", ".join(f"{v:g}" for v in sorted(pd.to_numeric(runs[col], errors="coerce").dropna().unique()))


def _runs_section(workspace: Path, runs: pd.DataFrame | None, summary: pd.DataFrame | None) -> dict[str, Any]:
    states = _run_states(workspace)
    per_case = None
    if runs is not None and len(runs) and "repeat" in runs.columns and summary is not None \
            and "impacts" in summary.columns and len(summary):
        imp = pd.to_numeric(summary["impacts"], errors="coerce")
        per_case = f"{int(imp.min())}" + (f"–{int(imp.max())}" if imp.max() != imp.min() else "")
    return {"finished": 0 if runs is None else len(runs), "cases": None if summary is None else len(summary),
            "folders": sum(states.values()), "folder_name": impacts_dir(workspace).name,
            "states": sorted(states.items()), "velocities": _levels(runs, "incident_velocity"),
            "moistures": _levels(runs, "moisture"), "impacts_per_case": per_case}


def _beds_section(beds: pd.DataFrame | None) -> dict[str, Any] | None:
    if beds is None or not len(beds):
        return None
    cols = [c for c in _BED_COLUMNS if c in beds.columns]
    rows = [[str(v) if c == "bed_id" else (_g(v) if c == "moisture" and pd.notna(v) else _sig(v)) for c, v in
             zip(cols, r)] for r in beds[cols].itertuples(index=False)]
    return {"columns": [_BED_COLUMNS[c] for c in cols], "rows": rows}


def _panels(name: str, meta: dict[str, Any]) -> list[dict[str, Any]]:
    """The runs and times one of Figures 4-6 shows, formatted for its caption (from figures.json;
    a file of the single-run kind gives its one run)."""
    if name not in _IMPACT_FIGURES:
        return []
    panels = meta.get("panels") or ([meta["run"]] if meta.get("run") else [])
    shown = (meta.get("figures") or {}).get(name)
    if shown is not None:
        panels = [p for p in panels if p.get("run_id") in shown]
    out = []
    for p in panels:
        t = p.get("contacts_time_s") if name != FIGURE_FILES["grains_speed"] and p.get("contacts_time_s") \
            is not None else p.get("time_s")
        after = None if t is None or p.get("impact_time_s") is None else float(t) - float(p["impact_time_s"])
        out.append({"run_id": str(p.get("run_id")), "v": _g(p.get("incident_velocity_m_s")),
                    "w": _g(p.get("moisture")), "repeat": p.get("repeat"), "t": _ms(t),
                    "after": None if after is None else f"{_ms(abs(after))} {'after' if after >= 0 else 'before'} the impact"})
    return out


def _figures_section(workspace: Path, meta: dict[str, Any]) -> list[dict[str, Any]]:
    skipped = meta.get("skipped") or {}
    not_shown = (meta.get("selection") or {}).get("moisture_not_shown") or []
    figures = []
    for key in _ORDER:
        name = FIGURE_FILES[key]
        panels = _panels(name, meta)
        figures.append({"key": key, "file": name, "src": f"{FIGURES}/{name}",
                        "exists": (workspace / FIGURES / name).exists(), "caption": Markup(CAPTIONS.get(name, "")),
                        "panels": panels, "reason": skipped.get(name, "not drawn"),
                        "not_shown": ", ".join(f"{w:g}" for w in not_shown) if panels else ""})
    return figures


def _convergence_section(workspace: Path) -> dict[str, Any] | None:
    md, csv = workspace / TABLES / "convergence.md", workspace / TABLES / "convergence.csv"
    png = workspace / FIGURES / "convergence.png"
    if not (md.exists() or csv.exists() or png.exists()):
        return None
    header, rows = markdown_table_rows(md.read_text(encoding="utf-8")) if md.exists() else ([], [])
    return {"figure": f"{FIGURES}/{png.name}" if png.exists() else None, "header": header, "rows": rows,
            "tolerance": f"{TOLERANCE:.0%}"}


def _tables_section(tables: Path) -> list[dict[str, Any]]:
    out = []
    for name, what in _TABLE_LINKS:
        files = [f"{TABLES}/{name}.{ext}" for ext in ("csv", "parquet", "md") if (tables / f"{name}.{ext}").exists()]
        if files:
            out.append({"files": files, "what": what})
    return out


# --------------------------------------------------------------------------- the page


def report_context(workspace: Path | str) -> dict[str, Any]:
    """Everything the template shows, read from the workspace (no drawing)."""
    workspace = Path(workspace)
    sweep = read_json(workspace / SWEEP) or {}
    tables = workspace / TABLES
    runs, summary, claims, beds, experiments = (read_table(tables, n) for n in
                                                ("runs", "summary", "claims", "beds", "experiments"))
    meta = read_json(workspace / FIGURES / META_FILE) or {}
    summary_html = None
    if summary is not None and len(summary):
        summary_html = Markup(summary_display_table(summary).to_html(  # to_html escapes the cells
            index=False, classes="summary", border=0, justify="center"))
    return {
        "name": str(sweep.get("name") or workspace.name), "description": sweep.get("description"),
        "written": _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z"), "workspace": str(workspace),
        "runs": _runs_section(workspace, runs, summary), "beds": _beds_section(beds),
        "summary_table": summary_html, "min_values": MIN_VALUES_FOR_INTERVAL,
        "claims": claims_rows(claims) if claims is not None and len(claims) else None,
        "experiments": experiments_rows(experiments) if experiments is not None and len(experiments) else None,
        "figures": _figures_section(workspace, meta), "convergence": _convergence_section(workspace),
        "tables": _tables_section(tables),
    }


@lru_cache(maxsize=1)
def _environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)), autoescape=True,
                              undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                              keep_trailing_newline=True)


def render_report(workspace: Path | str) -> str:
    """The report page of a workspace as HTML (the figures as they are in ``figures/``)."""
    return _environment().get_template(TEMPLATE).render(**report_context(workspace))


def write_report(workspace: Path, *, draw: bool = True, case_run_id: str | None = None,
                 time_s: float | None = None) -> Path:
    """Write ``<workspace>/report.html`` and return its path.

    With ``draw`` (default) the figures are (re)drawn first by
    :func:`analysis.figures.draw_all`, which chooses the runs of Figures 4-6 (``case_run_id``
    and ``time_s`` are passed on) and records them in figures.json, where the captions read
    them; without, the PNGs already in ``figures/`` are used.  Figures that do not exist are
    listed with the reason :func:`draw_all` recorded (e.g. no pair dump)."""
    workspace = Path(workspace)
    if draw:
        draw_all(workspace, case_run_id=case_run_id, time_s=time_s)
    out = workspace / "report.html"
    atomic_write_text(out, render_report(workspace))
    return out
