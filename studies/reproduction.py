"""The reproduction report: docs/reproduction.md, written from the finished campaign workspaces.

Dun et al. 2022 (Processes 10, 52) ran PFC 2D: disks of unit thickness, for which a liquid bridge is a
small fraction of a grain's weight. This tool runs two regimes of the same 280-impact campaign and a
cohesion scan, and this study puts them side by side:

- monolayer (sweeps/dun2022.yaml, runs/dun2022): spheres with centres in one plane, the physical
  surface tension of water (a bridge at contact pulls ~79 grain weights, Bond ~79);
- disks (sweeps/dun2022_disks.yaml, runs/dun2022_disks): the paper's own regime, 2D disks of unit
  thickness at E = 70 GPa (Bond ~0.012);
- Bond scan (sweeps/bond_scan.yaml, runs/bond_scan): the monolayer at V_in 1, 5, 7 m/s, w 0 and 0.03,
  with the surface tension scaled to Bond 0.012 ... 79; its dry impacts are shared by every Bond number,
  so each Bond number is compared paired with the same dry impacts.

It reads only what `campaign run` and `campaign report` left (tables/*, figures/*.png, history.csv) and
never runs LIGGGHTS. A workspace or table that is missing gives a line naming the command that makes it,
never an exception: the page can be regenerated at any stage of the campaigns.

    python -m studies.reproduction [--monolayer runs/dun2022] [--disks runs/dun2022_disks]
                                   [--bond-scan runs/bond_scan] [--out docs/reproduction.md]
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.claims import (
    CLAIMS,
    CONTRADICTED,
    NOT_REPRODUCED,
    NOT_SHOWN,
    NOT_TESTABLE,
    REPRODUCED,
    Claim,
    claims_table,
    mean_estimate,
    paired_differences,
)
from analysis.experiments import experiments_table
from analysis.figures import FIGURE_FILES
from analysis.figures.summary import extra_axes
from analysis.files import BEDS, DONE, FIGURES, HISTORY, SWEEP, TABLES, atomic_write_text, read_status
from analysis.observables import get
from analysis.tables import MIN_VALUES_FOR_INTERVAL, read_table
from studies.verdict_changes import changes_section, counts_block

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUT = ROOT / "docs" / "reproduction.md"
FIGURE_SUBDIR = Path("figures") / "reproduction"
"""Where the downscaled PNGs go, relative to the folder of the markdown file (links stay relative)."""

MAX_WIDTH_PX = 900
MAX_TOTAL_BYTES = 2_000_000
"""The copied PNGs are committed with the document: a budget keeps the repository small."""

BOND_COLUMN = "liquid.target_bond_number"
DIFF_OBSERVABLES = {name: "Δ" + get(name).header() for name in ("n_ej", "e_r", "v_ej_launch", "energy_ratio")}
"""The Bond scan's paired wet-minus-dry differences: runs-table column -> header."""

RESULT_OBSERVABLES = {name: get(name).header() for name in ("e_r", "n_ej", "v_ej_launch", "energy_ratio")}
"""The key results per case: summary-table column prefix -> header."""

MOISTURE_CLAIM = re.compile(r"_w(_|$)|wet|pulled_back|tension_chains|crater")
"""Claim ids that concern moisture (``_w`` as a word: ``e_r_rises_with_v`` is a dry claim)."""

VERDICTS = (REPRODUCED, CONTRADICTED, NOT_SHOWN, NOT_TESTABLE)
"""The verdicts counted; NOT_REPRODUCED, the two-way word of an older claims.csv, only where one has it."""
NOT_DECIDED_OR_AGAINST = (CONTRADICTED, NOT_SHOWN, NOT_REPRODUCED)

FIGURE_KEYS = ("energy_ratio", "e_r", "v_ej", "n_ej", "grains_speed", "force_chains")
"""Figures copied per workspace, in priority order: the budget drops the last ones first."""

FIGURE_CAPTIONS = {
    "energy_ratio": "energy ratio P against V_in, one line per moisture w (the paper's Figure 7)",
    "e_r": "restitution coefficient e_r against V_in per w (Figure 8)",
    "v_ej": "mean ejection speed V_ej against V_in per w (Figure 9)",
    "n_ej": "number of ejected grains N_ej against V_in per w (Figure 10)",
    "grains_speed": "grains coloured by speed, one impact at 5 m/s per moisture level (Figure 4)",
    "force_chains": "compression and tension chains of the same impacts (Figure 6)",
}


# --------------------------------------------------------------------------- regimes and workspaces


@dataclass(frozen=True)
class Regime:
    """One campaign of the comparison: its name in the tables, its sweep and how it was made."""
    key: str
    title: str
    sweep: str
    default: Path
    commands: tuple[str, ...]


MONOLAYER = Regime("monolayer", "monolayer of spheres, physical surface tension (Bond ~79)", "sweeps/dun2022.yaml",
                   ROOT / "runs" / "dun2022", ("make sweep",))
DISKS = Regime("disks", "2D disks of unit thickness, the paper's linear law at 1e-3 of its k_n (Bond ~0.012)",
               "sweeps/dun2022_disks.yaml",
               ROOT / "runs" / "dun2022_disks",
               ("campaign run sweeps/dun2022_disks.yaml -j 2", "campaign report sweeps/dun2022_disks.yaml"))
BOND_SCAN = Regime("bond_scan", "Bond-number scan of the monolayer (Bond 0.012 to 79)", "sweeps/bond_scan.yaml",
                   ROOT / "runs" / "bond_scan",
                   ("campaign run sweeps/bond_scan.yaml -j 2", "campaign report sweeps/bond_scan.yaml"))
REGIMES = (MONOLAYER, DISKS, BOND_SCAN)
TABLE_NAMES = ("runs", "summary", "claims", "experiments", "beds")


@dataclass
class Workspace:
    """What one campaign workspace holds: its tables (None where absent) and its run history."""
    regime: Regime
    path: Path
    tables: dict[str, pd.DataFrame | None] = field(default_factory=dict)
    history: pd.DataFrame | None = None
    ran_as: tuple[str, str] | None = None
    """(name, description) of the sweep last run in the workspace (sweep.json), when it is not the
    regime's own sweep file: a partial campaign (the disks' dry half) says so on the page."""

    @property
    def exists(self) -> bool:
        return self.path.is_dir()

    def table(self, name: str) -> pd.DataFrame | None:
        """A table with at least one row, else None (an empty table says as little as none)."""
        frame = self.tables.get(name)
        return frame if frame is not None and len(frame) else None


def read_history(workspace: Path) -> pd.DataFrame | None:
    """history.csv (one row per local `campaign run`), or None when it is absent or unreadable:
    the wall time is a record the campaign kept, never a guess."""
    path = Path(workspace) / HISTORY
    try:
        frame = pd.read_csv(path)
    except (OSError, ValueError):  # absent, empty (EmptyDataError is a ValueError) or damaged
        return None
    return frame if len(frame) else None


def load_workspace(regime: Regime, path: Path) -> Workspace:
    """Read every table the report needs; a missing workspace loads as empty rather than failing."""
    path = Path(path)
    if not path.is_dir():
        return Workspace(regime, path)
    tables = {name: read_table(path / TABLES, name) for name in TABLE_NAMES}
    return Workspace(regime, path, tables, read_history(path), ran_as(regime, path))


def ran_as(regime: Regime, path: Path) -> tuple[str, str] | None:
    try:
        sweep = json.loads((path / SWEEP).read_text())
    except (OSError, ValueError):
        return None
    name = str(sweep.get("name", ""))
    return None if name in ("", Path(regime.sweep).stem) else (name, str(sweep.get("description", "")))


# --------------------------------------------------------------------------- formatting


def sig(x, digits: int = 3) -> str:
    """A number to `digits` significant digits without exponent for everyday magnitudes; 'n/a' when
    missing or not finite (so a NaN never reads as a number)."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return "n/a"
    if not math.isfinite(x):
        return "n/a"
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if -3 <= mag < 6:
        rounded = float(f"{x:.{digits}g}")
        mag = math.floor(math.log10(abs(rounded)))  # 9.996 rounds to 10.0
        return f"{rounded:.{max(digits - 1 - mag, 0)}f}"
    return f"{x:.{digits - 1}e}"


def interval_cell(mean, low, high, n) -> str:
    """mean [low, high] n=N, or 'mean, n/a (n=N)' when there is no interval (fewer than three values):
    an interval computed from two values would mislead, so it is never shown as numbers."""
    n = int(float(n)) if _finite(n) else 0
    if n < MIN_VALUES_FOR_INTERVAL or not (_finite(low) and _finite(high)):
        head = f"{sig(mean)}, " if n and _finite(mean) else ""
        return f"{head}n/a (n={n})"
    return f"{sig(mean)} [{sig(low)}, {sig(high)}] n={n}"


def _finite(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def count(x) -> str:
    """A count as an integer ('n/a' when missing): CSV round trips make counts floats."""
    return str(int(float(x))) if _finite(x) else "n/a"


def md_cell(value) -> str:
    """A table cell: pipes escaped and newlines flattened, so free text cannot break the table."""
    return str(value).replace("|", "\\|").replace("\n", " ")


def md_table(header: list[str], rows: list[list]) -> list[str]:
    """A GitHub pipe table as lines."""
    lines = ["| " + " | ".join(md_cell(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(md_cell(c) for c in row) + " |" for row in rows]
    return lines


def duration(seconds) -> str:
    """Seconds with hours alongside: campaign times are read in hours, measured in seconds."""
    return "n/a" if not _finite(seconds) else f"{sig(seconds)} s ({sig(float(seconds) / 3600)} h)"


def shown_path(path: Path) -> str:
    """A workspace path as the page shows it: relative to the repository when inside it, so the
    committed page does not carry one machine's folders."""
    path = Path(path)
    try:
        return path.resolve().relative_to(ROOT).as_posix()
    except ValueError:
        return str(path)


def not_run_line(regime: Regime) -> str:
    """The line a missing workspace leaves: what to run to make it."""
    return f"{regime.key}: not run: " + " then ".join(f"`{c}`" for c in regime.commands)


def missing_table_line(ws: Workspace, name: str) -> str:
    """The line a workspace without one of its tables leaves (not reported yet)."""
    if not ws.exists:
        return not_run_line(ws.regime)
    return (f"{ws.regime.key}: no tables/{name}.csv in {shown_path(ws.path)} (not reported yet: "
            f"`campaign report {ws.regime.sweep}`)")


# --------------------------------------------------------------------------- 1. title


def recorded_mean(runs: pd.DataFrame | None, column: str, wet_only: bool = False) -> float:
    """The mean of a recorded setting over the runs (wet ones only for a Bond number): the title
    quotes what the campaign ran, not what the sweep file intended."""
    if runs is None or column not in runs:
        return math.nan
    sub = runs[pd.to_numeric(runs.moisture, errors="coerce") > 0] if wet_only else runs
    values = pd.to_numeric(sub[column], errors="coerce").dropna()
    return float(values.mean()) if len(values) else math.nan


def recorded_note(ws: Workspace) -> str:
    """'recorded: Bond 79.2, E 2.1e8 Pa' for a run workspace, 'not run yet' otherwise."""
    runs = ws.table("runs")
    if runs is None:
        return "not run yet"
    bond = recorded_mean(runs, "bond_number", wet_only=True)
    modulus = recorded_mean(runs, "derived.youngs_modulus_pa")
    note = f"recorded in its runs: Bond number {sig(bond)} of the wet impacts, simulated E {sig(modulus)} Pa"
    if ws.ran_as is not None:
        note += f"; last run as sweep `{ws.ran_as[0]}`: {ws.ran_as[1]}"
    return note


def title_section(workspaces: dict[str, Workspace], generated: str) -> list[str]:
    """The title and the paragraph saying what is compared and which commands made each workspace."""
    mono, disks, bond = (workspaces[r.key] for r in REGIMES)
    made = "; ".join(f"{ws.regime.key} ({shown_path(ws.path)}): " + ", then ".join(f"`{c}`" for c in ws.regime.commands)
                     for ws in (mono, disks, bond))
    return ["# Reproduction of Dun et al. 2022 (Processes 10, 52)", "",
            "This page compares two regimes of the paper's splash campaign (V_in 1–7 m/s, moisture w 0–0.03 "
            "g/g, 10 impacts per case) with the paper's statements and with laboratory measurements: the "
            "**monolayer**, spheres whose centres lie in one plane with the physical surface tension of water, "
            f"so that a liquid bridge at contact pulls about 79 grain weights (Bond ~79; {recorded_note(mono)}), "
            "and the **disks**, the paper's own PFC 2D regime of disks of unit thickness under its linear contact "
            "law at 1e-3 of its k_n, where its stiffness ladder has converged for e_r, N_ej and V_ej (sweeps/"
            "dun2022_disks.yaml gives the paired check against 1e-2), whose "
            f"disk masses make the same bridge about 1% of a grain weight (Bond ~0.012; {recorded_note(disks)}). "
            "A **Bond-number scan** of the monolayer (V_in 1, 5, 7 m/s; w 0 and 0.03; Bond 0.012, 0.1, 1, 10, "
            "79, every Bond number on the same dry impacts) asks whether any cohesion strength reproduces "
            "what the physical one does not, and its **cohesion variants** (the viscosity scaled with the "
            "surface tension, no viscosity, the paper's formation rule and bridge volume) what part of the "
            f"bridge does it. The workspaces were made by {made}; this page by "
            f"`make reproduction` (`python -m studies.reproduction`), generated {generated}.", ""]


# --------------------------------------------------------------------------- 2. cost


def history_cost(history: pd.DataFrame | None) -> dict | None:
    """The campaign's measured wall time from history.csv: summed over every `campaign run` (a resumed
    campaign is several rows), and the run that did the most impacts as 'single run'; None if not
    recorded."""
    if history is None or "wall_s" not in history:
        return None
    wall = pd.to_numeric(history.wall_s, errors="coerce")
    done = pd.to_numeric(history.get("impacts_done", pd.Series(0, index=history.index)), errors="coerce")
    single = history.loc[done.fillna(-1).idxmax()]

    def distinct(column: str) -> str:
        values = history[column].dropna().astype(str).unique() if column in history else []
        return ", ".join(values) or "n/a"

    return {"total_wall_s": float(wall.sum()), "invocations": len(history),
            "single_wall_s": float(pd.to_numeric(single.get("wall_s"), errors="coerce")),
            "single_impacts": single.get("impacts_done"), "single_jobs": single.get("jobs"),
            "single_host": single.get("host"), "single_started": single.get("started_utc"),
            "jobs": distinct("jobs"), "hosts": distinct("host")}


def count_done_beds(workspace: Path) -> int:
    """Finished beds from their status files, for a workspace whose beds table was not written."""
    folder = Path(workspace) / BEDS
    if not folder.is_dir():
        return 0
    return sum(read_status(d).get("state") == DONE for d in folder.iterdir() if d.is_dir())


def cpu_sum(frame: pd.DataFrame | None) -> float:
    """Sum of the measured CPU seconds (user + system of each LIGGGHTS process) in a table."""
    if frame is None or "cpu_time_s" not in frame:
        return math.nan
    values = pd.to_numeric(frame.cpu_time_s, errors="coerce").dropna()
    return float(values.sum()) if len(values) else math.nan


def cost_row(ws: Workspace) -> list[str]:
    """One workspace's row of the cost table."""
    runs, beds = ws.table("runs"), ws.table("beds")
    impacts = 0 if runs is None else len(runs)
    n_beds = len(beds) if beds is not None else count_done_beds(ws.path)
    hist = history_cost(ws.history)
    if hist is None:
        wall, single, jobs = "not recorded", "not recorded", "not recorded"
    else:
        wall = f"{duration(hist['total_wall_s'])} over {hist['invocations']} `campaign run`"
        single = (f"{duration(hist['single_wall_s'])}, {count(hist['single_impacts'])} impacts, "
                  f"-j {count(hist['single_jobs'])} on {hist['single_host']}, started {hist['single_started']}")
        jobs = f"-j {hist['jobs']} on {hist['hosts']}"
    return [ws.regime.key, shown_path(ws.path), str(impacts), str(n_beds), wall, single, jobs,
            duration(cpu_sum(runs)), duration(cpu_sum(beds))]


def cost_section(workspaces: dict[str, Workspace]) -> list[str]:
    """What each campaign cost, with the measured numbers said to be measured."""
    lines = ["## Cost", ""]
    present = [ws for ws in workspaces.values() if ws.exists]
    if present:
        lines += md_table(["regime", "workspace", "impacts finished", "beds finished",
                           "campaign wall time (sum of history.csv wall_s)", "single run (most impacts)",
                           "jobs and host", "CPU time of the impacts (sum of cpu_time_s)", "CPU time of the beds"],
                          [cost_row(ws) for ws in present])
        lines += ["", "Measured: the wall times (history.csv: the monotonic clock around each `campaign run`, "
                  "planning and tables included) and the CPU times (status.json of each run: user + system time "
                  "of its LIGGGHTS process, so they do not depend on what else shared the cores). Counted: "
                  "impacts and beds finished (rows of tables/runs and tables/beds). 'not recorded' means the "
                  "workspace has no history.csv (made before the tool kept one, or only reported here)."]
    lines += [f"- {not_run_line(ws.regime)}" for ws in workspaces.values() if not ws.exists]
    return lines + [""]


# --------------------------------------------------------------------------- 3. key results


def summary_cell(row: pd.Series, obs: str) -> str:
    """One observable of one case: mean, 95% interval, n (n/a when fewer than three values)."""
    if f"{obs}_mean" not in row:
        return "not recorded"
    return interval_cell(row[f"{obs}_mean"], row.get(f"{obs}_ci95_low"), row.get(f"{obs}_ci95_high"),
                         row.get(f"{obs}_count", 0))


def results_table(summary: pd.DataFrame) -> list[str]:
    """The summary as a compact table per V_in x moisture (and any other swept setting)."""
    extra = extra_axes(summary)
    s = summary.sort_values(["incident_velocity", "moisture", *extra]).reset_index(drop=True)
    header = ["V_in (m/s)", "w (g/g)", *extra, "impacts", *RESULT_OBSERVABLES.values()]
    rows = [[f"{r.incident_velocity:g}", f"{r.moisture:g}", *[str(r[c]) for c in extra],
             count(r.get("impacts")), *[summary_cell(r, obs) for obs in RESULT_OBSERVABLES]]
            for _, r in s.iterrows()]
    return md_table(header, rows)


def results_section(workspaces: dict[str, Workspace]) -> list[str]:
    """Per regime, the case means with their 95% intervals (from summary.csv)."""
    lines = ["## Key results per regime", "",
             "Mean [95% Student-t interval of the mean] n=count, per case, from each workspace's "
             f"tables/summary.csv; 'n/a (n=…)' where fewer than {MIN_VALUES_FOR_INTERVAL} impacts define the "
             "observable (e_r: impacts where the incident grain rebounded; V_ej: impacts that ejected a grain). "
             "V_ej is read at launch; P = E_in / E_end.", ""]
    for key in (MONOLAYER.key, DISKS.key):
        ws = workspaces[key]
        lines += [f"### {ws.regime.key}: {ws.regime.title}", ""]
        summary = ws.table("summary")
        lines += (results_table(summary) if summary is not None else [missing_table_line(ws, "summary")]) + [""]
    return lines


# --------------------------------------------------------------------------- 4. claims


def claims_of(ws: Workspace) -> tuple[pd.DataFrame | None, str]:
    """The workspace's claims.csv; if only the runs table exists, the claims computed from it (said so)."""
    claims = ws.table("claims")
    if claims is not None:
        return claims, ""
    runs = ws.table("runs")
    if runs is not None:
        return claims_table(runs), f"{ws.regime.key}: no claims.csv, claims computed here from tables/runs"
    return None, missing_table_line(ws, "claims")


def claim_cell(row: pd.Series | None, missing: str) -> str:
    """Measured [low, high] n, verdict; or why there is no row. A claim not testable says why (what
    the campaign lacks), since that is what would make it testable."""
    if row is None:
        return missing
    value = interval_cell(row.measured, row.ci95_low, row.ci95_high, row.n) if _finite(row.measured) else ""
    if value and _finite(row.get("n_points")):  # the interval is over these impact points
        value += f" on {int(float(row.n_points))} points"
    why = f" ({row.why})" if row.verdict == NOT_TESTABLE and isinstance(row.get("why"), str) and row.why else ""
    return f"{value + ', ' if value else ''}**{row.verdict}**{why}{would_decide(row)}"


def would_decide(row: pd.Series) -> str:
    """An undecided claim's detectable effect at its n and the impact points that would decide it (a
    claims.csv from before these columns: nothing)."""
    if row.verdict != NOT_SHOWN or not _finite(row.get("min_detectable_effect")):
        return ""
    need = f", {int(float(row.points_needed))} points to decide" if _finite(row.get("points_needed")) else ""
    return f" (detectable {float(row.min_detectable_effect):.3g}{need})"


def which_regime(verdicts: dict[str, str | None]) -> str:
    """Which regimes reproduce a claim: both / one by name / neither (tested and failed somewhere) /
    not testable (no regime could test it)."""
    reproduced = [k for k, v in verdicts.items() if v == REPRODUCED]
    if reproduced and len(reproduced) == len(verdicts) and len(verdicts) > 1:
        return "both"
    if reproduced:
        return " and ".join(reproduced)
    if any(v in NOT_DECIDED_OR_AGAINST for v in verdicts.values()):
        return "neither"
    return "not testable"


def claim_ids(tables: list[pd.DataFrame | None]) -> list[str]:
    """The union of the claim ids, in the order of analysis.claims.CLAIMS, unknown ones after."""
    present = {str(i) for t in tables if t is not None for i in t["id"]}
    known = [c.id for c in CLAIMS if c.id in present]
    return known + sorted(present - set(known))


def side_by_side(claims: dict[str, pd.DataFrame | None], missing: dict[str, str] | None = None) -> pd.DataFrame:
    """One row per claim id: section, statement, test, paper, a cell per regime and which regime
    reproduces it. A regime without the claim counts as not testable."""
    missing = missing or {}
    by_id = {k: ({} if t is None else {str(r.id): r for _, r in t.iterrows()}) for k, t in claims.items()}
    known = {c.id: c for c in CLAIMS}
    rows = []
    for cid in claim_ids(list(claims.values())):
        first = next(by_id[k][cid] for k in claims if cid in by_id[k])
        spec = known.get(cid)
        row = {"id": cid, "section": spec.section if spec else first.section,
               "statement": spec.statement if spec else first.statement,
               "test": spec.test if spec else first.test, "paper": spec.paper if spec else first.paper}
        verdicts = {}
        for key in claims:
            r = by_id[key].get(cid)
            row[key] = claim_cell(r, missing.get(key, "absent"))
            verdicts[key] = None if r is None else str(r.verdict)
        row["which regime reproduces it"] = which_regime(verdicts)
        rows.append(row)
    return pd.DataFrame(rows)


def verdict_counts(claims: dict[str, pd.DataFrame | None]) -> list[str]:
    """How many claims each regime reproduces, fails and cannot test."""
    rows = []
    older = any(t is not None and (t.verdict == NOT_REPRODUCED).any() for t in claims.values())
    for verdict in VERDICTS + ((NOT_REPRODUCED,) if older else ()):
        rows.append([verdict, *[str(0 if t is None else int((t.verdict == verdict).sum())) for t in claims.values()]])
    rows.append(["total", *[str(0 if t is None else len(t)) for t in claims.values()]])
    return md_table(["verdict", *claims], rows)


def claims_section(workspaces: dict[str, Workspace]) -> list[str]:
    """The paper's statements with the verdict of each regime side by side, then the verdict counts."""
    pairs = {key: claims_of(workspaces[key]) for key in (MONOLAYER.key, DISKS.key)}
    claims = {k: t for k, (t, _) in pairs.items()}
    notes = [note for _, note in pairs.values() if note]
    lines = ["## The paper's claims, side by side", "",
             "Each cell: measured [95% interval] n, **verdict** (analysis/claims.py: reproduced when the "
             "interval lies where the paper says, contradicted when it excludes the paper's value or direction, "
             "not shown when it holds both (undecided at this n: the effect detectable at this n and the impact "
             "points that would decide it follow), not testable here when the campaign lacks what the test "
             "needs).", ""]
    lines += [f"- {n}" for n in notes] + ([""] if notes else [])
    if all(t is None for t in claims.values()):
        return lines
    table = side_by_side(claims, {k: ("not run" if not workspaces[k].exists else "absent") for k in claims})
    columns = ["id", "section", "statement", "test", "paper", *claims, "which regime reproduces it"]
    lines += md_table(columns, table[columns].values.tolist()) + ["", "Verdicts per regime:", ""]
    lines += verdict_counts(claims) + [""]
    tally = table["which regime reproduces it"].value_counts()
    lines += ["Reproduced by: " + ", ".join(f"{k} {v}" for k, v in tally.items()) + ".", ""]
    return lines


# --------------------------------------------------------------------------- 5. Bond scan


def bond_levels(runs: pd.DataFrame) -> list[float]:
    """The target Bond numbers of the wet runs (dry runs carry none: they are shared by all)."""
    if BOND_COLUMN not in runs:
        return []
    wet = runs[pd.to_numeric(runs.moisture, errors="coerce") > 0]
    return sorted(float(b) for b in pd.to_numeric(wet[BOND_COLUMN], errors="coerce").dropna().unique())


def bond_subset(runs: pd.DataFrame, bond: float) -> pd.DataFrame:
    """The dry runs and the wet runs of one Bond number: the campaign as it would be at that cohesion."""
    moisture = pd.to_numeric(runs.moisture, errors="coerce")
    target = pd.to_numeric(runs[BOND_COLUMN], errors="coerce")
    return runs[np.isclose(moisture, 0.0) | ((moisture > 0) & np.isclose(target, bond))]


def bond_differences(runs: pd.DataFrame) -> pd.DataFrame:
    """Per Bond number, wet level and V_in: the paired wet-minus-dry difference of each observable
    (analysis.claims.paired_differences: same V_in and repeat, i.e. same bed seed and impact point)
    with its mean, 95% Student-t interval and n."""
    rows = []
    for bond in bond_levels(runs):
        sub = bond_subset(runs, bond)
        wet_levels = sorted(float(w) for w in sub.moisture.unique() if w > 0)
        for w in wet_levels:
            for v in sorted(float(x) for x in sub.incident_velocity.unique()):
                row = {"bond": bond, "moisture": w, "incident_velocity": v}
                for obs in DIFF_OBSERVABLES:
                    est = (mean_estimate(paired_differences(sub, obs, wet=w, dry=0.0, speeds=[v]))
                           if obs in sub else None)
                    row.update({f"{obs}_mean": est.value if est else math.nan,
                                f"{obs}_low": est.low if est else math.nan,
                                f"{obs}_high": est.high if est else math.nan, f"{obs}_n": est.n if est else 0})
                rows.append(row)
    return pd.DataFrame(rows)


def moisture_claims() -> list[Claim]:
    """The claims about the effect of moisture: the ones a cohesion strength could change."""
    return [c for c in CLAIMS if MOISTURE_CLAIM.search(c.id)]


def bond_claims(runs: pd.DataFrame) -> dict[float, pd.DataFrame]:
    """The moisture claims judged at each Bond number (claims_table on dry + that Bond's wet runs)."""
    return {bond: claims_table(bond_subset(runs, bond), moisture_claims()) for bond in bond_levels(runs)}


def bond_sentence(cid: str, statement: str, verdicts: dict[float, str]) -> str:
    """Whether any Bond number reproduces a claim, in one sentence generated from the verdicts."""
    def at(verdict: str) -> str:
        return ", ".join(f"{b:g}" for b, v in verdicts.items() if v == verdict)

    yes = at(REPRODUCED)
    parts = [(f"{word} at {where}" if where else "") for word, where in
             (("contradicted", at(CONTRADICTED)), ("not shown", at(NOT_SHOWN)),
              ("not reproduced", at(NOT_REPRODUCED)), ("not testable", at(NOT_TESTABLE)))]
    rest = "; ".join(p for p in parts if p)
    if yes:
        return f"`{cid}` ({statement}): reproduced at Bond {yes}" + (f"; {rest}." if rest else " (every Bond number).")
    if any(parts[:3]):
        return f"`{cid}` ({statement}): no Bond number reproduces it ({rest})."
    return f"`{cid}` ({statement}): not testable at any Bond number of the scan."


def differences_table(diffs: pd.DataFrame) -> list[str]:
    """The paired differences as a markdown table."""
    rows = [[f"{r.bond:g}", f"{r.moisture:g}", f"{r.incident_velocity:g}",
             *[interval_cell(r[f"{o}_mean"], r[f"{o}_low"], r[f"{o}_high"], r[f"{o}_n"]) for o in DIFF_OBSERVABLES]]
            for _, r in diffs.iterrows()]
    return md_table(["Bond", "w (g/g)", "V_in (m/s)", *DIFF_OBSERVABLES.values()], rows)


def bond_claims_table(per_bond: dict[float, pd.DataFrame]) -> list[str]:
    """Verdict (and measured value) of each moisture claim at each Bond number."""
    bonds = list(per_bond)
    first = per_bond[bonds[0]]
    rows = []
    for i, r in first.iterrows():
        cells = [claim_cell(per_bond[b].loc[i], "absent") for b in bonds]
        rows.append([r.id, r.statement, *cells])
    return md_table(["id", "statement", *[f"Bond {b:g}" for b in bonds]], rows)


def bond_section(ws: Workspace) -> list[str]:
    """Does any cohesion strength reproduce the moisture claims? Paired differences, then verdicts."""
    lines = ["## Bond-number scan", ""]
    runs = ws.table("runs")
    if runs is None:
        return lines + [missing_table_line(ws, "runs") if ws.exists else not_run_line(ws.regime), ""]
    if BOND_COLUMN not in runs or not bond_levels(runs):
        return lines + [f"{ws.regime.key}: the runs table of {shown_path(ws.path)} has no wet runs with {BOND_COLUMN}", ""]
    lines += ["Paired wet-minus-dry differences (a wet impact minus the dry impact of the same V_in and repeat: "
              "same bed seed and impact point), mean [95% Student-t interval] n=pairs:", ""]
    lines += differences_table(bond_differences(runs)) + [""]
    per_bond = bond_claims(runs)
    lines += ["The claims about moisture, judged on the dry impacts plus the wet impacts of one Bond number "
              "(analysis/claims.py claims_table on that subset):", ""]
    lines += bond_claims_table(per_bond) + [""]
    first = per_bond[next(iter(per_bond))]
    for i, r in first.iterrows():
        verdicts = {b: str(t.loc[i, "verdict"]) for b, t in per_bond.items()}
        lines.append(f"- {bond_sentence(r.id, r.statement, verdicts)}")
    return lines + [""]


def variant_regime(name: str, path: Path) -> Regime:
    """A cohesion variant of the Bond scan (sweeps/bond_scan_<name>.yaml) as a regime of the page."""
    sweep = f"sweeps/bond_scan_{name}.yaml"
    return Regime(name, f"Bond scan variant {name} ({sweep})", sweep, Path(path),
                  (f"campaign run {sweep} -j 2", f"campaign report {sweep}"))


def variant_claims(runs: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """The moisture claims per Bond number of a variant, or over all its wet runs when it names none
    (a variant at the physical surface tension)."""
    per_bond = bond_claims(runs) if BOND_COLUMN in runs and bond_levels(runs) else {}
    if per_bond:
        return {f"Bond {b:g}": t for b, t in per_bond.items()}
    return {"physical surface tension": claims_table(runs, moisture_claims())}


def variants_section(variants: list[Workspace]) -> list[str]:
    """The cohesion variants side by side: each variant's moisture claims, per Bond number it ran."""
    if not variants:
        return []
    lines = ["## Cohesion variants", "",
             "The Bond scan taken apart (docs/notebook/2026-12-24-cohesion-variants.md, 2026-12-24-washino.md): "
             "each variant's moisture claims, judged on its dry impacts plus the wet impacts of one Bond number.", ""]
    columns: dict[str, pd.DataFrame] = {}
    for ws in variants:
        runs = ws.table("runs")
        if runs is None:
            lines.append(f"- {ws.regime.key}: " + (missing_table_line(ws, "runs") if ws.exists else not_run_line(ws.regime)))
            continue
        points = int(pd.to_numeric(runs.repeat, errors="coerce").nunique()) if "repeat" in runs else 0
        lines.append(f"- {ws.regime.key} ({shown_path(ws.path)}): {len(runs)} impacts on {points} impact points")
        columns.update({f"{ws.regime.key}, {label}": t for label, t in variant_claims(runs).items()})
    if not columns:
        return lines + [""]
    first = next(iter(columns.values()))
    rows = [[r.id, r.statement, *[claim_cell(t.loc[i], "absent") for t in columns.values()]]
            for i, r in first.iterrows()]
    lines += ["", *md_table(["id", "statement", *columns], rows), "", "Verdicts per variant and Bond number:", ""]
    return lines + verdict_counts(columns) + [""]


# --------------------------------------------------------------------------- 6. experiments


def experiments_of(ws: Workspace) -> tuple[pd.DataFrame | None, str]:
    """The workspace's experiments.csv; if only the runs table exists, computed from it (said so)."""
    table = ws.table("experiments")
    if table is not None:
        return table, ""
    runs = ws.table("runs")
    if runs is not None:
        return experiments_table(runs), f"{ws.regime.key}: no experiments.csv, computed here from tables/runs"
    return None, missing_table_line(ws, "experiments")


def experiments_md(table: pd.DataFrame) -> list[str]:
    """The experiments table with its label column (where the experimental numbers come from)."""
    rows = []
    for _, r in table.iterrows():
        sd = f" ± {sig(r.experiment_sd)}" if _finite(r.get("experiment_sd")) else ""
        campaign = interval_cell(r.campaign_mean, r.campaign_ci95_low, r.campaign_ci95_high, r.campaign_n) \
            if _finite(r.campaign_mean) else "n/a"
        note = "" if pd.isna(r.get("note")) else r.note
        rows.append([r.source, r.label, r.quantity, r.condition, f"{sig(r.experiment_value)}{sd}", campaign,
                     sig(r.difference), note])
    return md_table(["source", "label", "quantity", "condition", "experiment", "campaign (dry)",
                     "difference", "note"], rows)


def experiments_section(workspaces: dict[str, Workspace]) -> list[str]:
    """The dry splash numbers of each regime against laboratory measurements."""
    lines = ["## Against experiments", "",
             "Dry impacts only (analysis/experiments.py): the campaign's mean [95% interval] n at the "
             "experiment's speed (interpolated between bracketing V_in, never extrapolated); difference = "
             "campaign − experiment.", ""]
    for key in (MONOLAYER.key, DISKS.key):
        ws = workspaces[key]
        table, note = experiments_of(ws)
        lines += [f"### {key}", ""] + ([note, ""] if note else [])
        if table is not None:
            lines += experiments_md(table) + [""]
    return lines


# --------------------------------------------------------------------------- 7. figures


@dataclass(frozen=True)
class FigureCopy:
    """One figure of the page: where it was copied to, or why it is not shown."""
    regime: str
    key: str
    path: Path | None
    reason: str = ""


def downscale_png(src: Path, dst: Path, max_width: int = MAX_WIDTH_PX) -> int:
    """Copy a PNG at most max_width pixels wide, flattened on white and reduced to a 256-colour palette
    (the figures are line plots and colour maps: the palette is not visible, the size drops several
    times); returns the bytes written."""
    from PIL import Image

    with Image.open(src) as img:
        img = img.convert("RGBA")
        if img.width > max_width:
            img = img.resize((max_width, max(1, round(img.height * max_width / img.width))), Image.Resampling.LANCZOS)
        flat = Image.new("RGB", img.size, "white")
        flat.paste(img, mask=img.getchannel("A"))
        dst.parent.mkdir(parents=True, exist_ok=True)
        tmp = dst.with_name(f".{dst.name}.tmp")
        flat.quantize(colors=256).save(tmp, format="PNG", optimize=True)
        os.replace(tmp, dst)
    return dst.stat().st_size


def clear_old_figures(fig_dir: Path) -> None:
    """Remove the PNGs an earlier run of this study left for the regimes: a figure no longer
    available must not be shown from a stale copy."""
    for regime in REGIMES:
        for old in fig_dir.glob(f"{regime.key}_*.png"):
            old.unlink()


def copy_figures(workspaces: dict[str, Workspace], fig_dir: Path,
                 budget: int = MAX_TOTAL_BYTES) -> list[FigureCopy]:
    """Downscaled copies of each workspace's figures, by priority (figure kind first, regime second)
    until the byte budget is spent; every figure not copied says why."""
    clear_old_figures(fig_dir)
    copies, spent = [], 0
    for key in FIGURE_KEYS:
        name = FIGURE_FILES[key]
        for ws in workspaces.values():
            src = ws.path / FIGURES / name
            if not src.is_file():
                reason = "not run" if not ws.exists else f"{FIGURES}/{name} not drawn"
                copies.append(FigureCopy(ws.regime.key, key, None, reason))
                continue
            dst = fig_dir / f"{ws.regime.key}_{Path(name).stem}.png"
            size = downscale_png(src, dst)
            if spent + size > budget:
                dst.unlink()
                copies.append(FigureCopy(ws.regime.key, key, None, f"left out: the figures' {budget / 1e6:g} MB budget"))
                continue
            spent += size
            copies.append(FigureCopy(ws.regime.key, key, dst))
    return copies


def figures_section(copies: list[FigureCopy], doc_dir: Path) -> list[str]:
    """The copied figures embedded with links relative to the document, grouped by regime."""
    lines = ["## Figures", "", f"Copied from each workspace's figures/ at most {MAX_WIDTH_PX} px wide.", ""]
    for regime in REGIMES:
        mine = [c for c in copies if c.regime == regime.key]
        shown = [c for c in mine if c.path is not None]
        lines += [f"### {regime.key}", ""]
        if not shown and all(c.reason == "not run" for c in mine):
            lines += [not_run_line(regime), ""]
            continue
        for c in shown:
            link = Path(os.path.relpath(c.path, doc_dir)).as_posix()
            lines += [f"![{regime.key}: {FIGURE_CAPTIONS[c.key]}]({link})", "",
                      f"*{regime.key}: {FIGURE_CAPTIONS[c.key]}.*", ""]
        lines += [f"- not shown: {FIGURE_CAPTIONS[c.key]}: {c.reason}" for c in mine if c.path is None]
        lines += [""] if len(shown) < len(mine) else []
    return lines


# --------------------------------------------------------------------------- the page


def regime_claims(workspaces: dict[str, Workspace]) -> dict[str, pd.DataFrame | None]:
    """The claims table of the monolayer and the disks (None where a regime has none)."""
    return {key: claims_of(workspaces[key])[0] for key in (MONOLAYER.key, DISKS.key)}


def markdown(workspaces: dict[str, Workspace], copies: list[FigureCopy], doc_dir: Path, generated: str,
             variants: list[Workspace] | None = None) -> str:
    """The whole report, sections in the order of the brief: what, cost, results, claims, what became of
    the two-way verdicts, Bond scan, its cohesion variants, experiments, figures."""
    lines = (title_section(workspaces, generated) + cost_section(workspaces) + results_section(workspaces)
             + claims_section(workspaces) + changes_section(regime_claims(workspaces), md_table)
             + bond_section(workspaces[BOND_SCAN.key]) + variants_section(variants or [])
             + experiments_section(workspaces) + figures_section(copies, doc_dir))
    return "\n".join(lines).rstrip() + "\n"


def write_report(paths: dict[str, Path], out: Path, generated: str | None = None,
                 counts_out: Path | None = None, variants: dict[str, Path] | None = None) -> Path:
    """Load the workspaces, copy their figures next to `out` and write the markdown (and, given
    `counts_out`, the verdict counts block of docs/guide/reproduction.md); returns `out`. `variants`:
    name -> workspace of the Bond scan's cohesion variants (sweeps/bond_scan_<name>.yaml)."""
    out = Path(out)
    workspaces = {r.key: load_workspace(r, paths.get(r.key, r.default)) for r in REGIMES}
    extra = [load_workspace(variant_regime(name, path), path) for name, path in (variants or {}).items()]
    copies = copy_figures(workspaces, out.parent / FIGURE_SUBDIR)
    generated = generated or _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    atomic_write_text(out, markdown(workspaces, copies, out.parent, generated, extra))
    if counts_out is not None:
        atomic_write_text(Path(counts_out), counts_block(regime_claims(workspaces)))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m studies.reproduction", description=__doc__.splitlines()[0])
    ap.add_argument("--monolayer", type=Path, default=MONOLAYER.default, help="the dun2022 workspace")
    ap.add_argument("--disks", type=Path, default=DISKS.default, help="the dun2022_disks workspace")
    ap.add_argument("--bond-scan", type=Path, default=BOND_SCAN.default, help="the bond_scan workspace")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="the markdown file to write")
    ap.add_argument("--counts-out", type=Path, default=None,
                    help="also write the verdict counts per regime (the generated scorecard block of docs/guide/reproduction.md)")
    ap.add_argument("--variant", action="append", default=[], metavar="NAME=WORKSPACE",
                    help="a cohesion variant of the Bond scan (sweeps/bond_scan_NAME.yaml) and its workspace; repeatable")
    args = ap.parse_args(argv)
    bad = [v for v in args.variant if "=" not in v]
    if bad:
        ap.error(f"--variant: {bad[0]!r} is not NAME=WORKSPACE")
    variants = {name: Path(path) for name, path in (v.split("=", 1) for v in args.variant)}
    out = write_report({MONOLAYER.key: args.monolayer, DISKS.key: args.disks, BOND_SCAN.key: args.bond_scan},
                       args.out, counts_out=args.counts_out, variants=variants)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
