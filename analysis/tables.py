"""Pandas tables across the runs of a campaign: one row per impact, per ejectum, per case.

They read only what finished runs left on disk (statepoint.json, splash.json), so they can be rebuilt
at any time, on a partly finished campaign too.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .datadict import dictionary
from .files import DONE, SPLASH, STATEPOINT, STATUS, atomic_write_with, read_json
from .observables import names
from .recorded import RecordedRun
from .stats import t_quantiles_95

OBSERVABLES = names("paper")
"""The paper's per-impact numbers (its Figures 7-10), summarised first and printed (analysis/observables/)."""

MORE_OBSERVABLES = [o for o in names("summary") if o not in OBSERVABLES] + ["bond_number"]
"""Further per-impact numbers summarised per case (ejecta readings, crater, contact network): the
observables shown in "summary", and the bed's Bond number (a setting of the run, not a measurement)."""

COLUMNS_TABLE = "columns"
"""The data dictionary of the tables write_tables writes: tables/columns.csv."""

KEY_COLUMNS = ["case_id", "run_id", "incident_velocity", "moisture", "repeat", "bed_id"]


def _flatten(prefix: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else k, v, out)
    elif not isinstance(value, list):
        out[prefix] = value


def point_columns(point: dict[str, Any]) -> dict[str, Any]:
    """A point's settings as the section.field columns of a runs row; campaign/archive.py checks an
    imported row against the columns its run's point gives, so the two must be made alike."""
    out: dict[str, Any] = {}
    _flatten("", point, out)
    return out


COST_COLUMNS = ["wall_time_s", "cpu_time_s", "peak_memory_mb"]
"""What a run cost, from its status.json (s, CPU s, MB): the convergence study's speed axis. With them
`ran_on`, the machine's boot id (or "unrecorded" for runs older than that record): costs are compared
only between runs that ran on one machine."""


PROVENANCE_COLUMNS = ("binary_version", "template_hash", "seed")
"""What made a run that its row keeps from the statepoint: the binary's banner, the templates' hash, the
impact's seed (the rest of the provenance block stays in statepoint.json)."""


def run_row(statepoint: dict[str, Any], splash: dict[str, Any], status: dict[str, Any] | None = None) -> dict[str, Any]:
    """Keys first, then every splash scalar, then every state-point setting as section.field, then
    what the run cost."""
    point = statepoint["point"]
    keys = _run_keys(statepoint)
    row: dict[str, Any] = {"case_id": keys["case_id"], **keys, "bed_id": statepoint["bed_id"]}
    for key, value in splash.items():
        if not isinstance(value, (list, dict)):
            row[key] = value
    row.update(point_columns(point))
    _flatten("analysis", splash.get("analysis", {}), row)  # the definitions the numbers were made with
    _flatten("derived", statepoint.get("numerics", {}), row)
    _flatten("shortcut", statepoint.get("shortcuts", {}), row)
    _flatten("capillary", statepoint.get("capillary") or {}, row)
    row["bond_number"] = (statepoint.get("capillary") or {}).get("bond_number", 0.0)
    row["target_x_m"] = statepoint.get("derived", {}).get("target_x_m")
    status = status or {}
    for key in COST_COLUMNS:
        row[key] = status.get(key)
    row["ran_on"] = status.get("boot_id") or status.get("host") or "unrecorded"
    for key in PROVENANCE_COLUMNS:
        row[key] = statepoint.get(key)
    for key, value in (status.get("cost") or {}).items():
        row[f"cost.{key}"] = value
    return row


def _run_keys(statepoint: dict[str, Any]) -> dict[str, Any]:
    """The keys every per-impact row starts with (KEY_COLUMNS but the bed), in the ejecta's order."""
    recorded = RecordedRun.of(statepoint)
    return {"run_id": statepoint["id"], "case_id": statepoint["case_id"],
            "incident_velocity": recorded.incident_velocity_m_s, "moisture": recorded.moisture,
            "repeat": statepoint["repeat"]}


Planned = Mapping[Path, dict[str, Any]] | None
"""Per run folder, the statepoint fields that define the run as its planner knows them (id, case_id,
repeat, bed_id, point): they replace the file's, so a row's settings are what its id means, whatever the
file says (campaign/integrity.py refuses a statepoint that disagrees; this makes the plan the source)."""


def finished_runs(run_dirs: Iterable[Path], with_status: bool = False,
                  planned: Planned = None) -> Iterable[tuple[dict[str, Any], ...]]:
    """(statepoint, splash) of every finished run, (statepoint, splash, status) with_status."""
    for run_dir in run_dirs:
        status = read_json(run_dir / STATUS) or {}
        sp, splash = read_json(run_dir / STATEPOINT), read_json(run_dir / SPLASH)
        if status.get("state") != DONE or sp is None or splash is None:
            continue
        if planned is not None and run_dir in planned:
            sp = {**sp, **planned[run_dir]}
        yield (sp, splash, status) if with_status else (sp, splash)


def runs_table(run_dirs: Iterable[Path], planned: Planned = None) -> pd.DataFrame:
    rows = [run_row(sp, splash, st) for sp, splash, st in finished_runs(run_dirs, with_status=True, planned=planned)]
    if not rows:
        return pd.DataFrame(columns=KEY_COLUMNS + OBSERVABLES)
    frame = pd.DataFrame(rows)
    return frame.sort_values(["incident_velocity", "moisture", "case_id", "repeat"]).reset_index(drop=True)


def ejecta_rows(run_dirs: Iterable[Path], planned: Planned = None) -> pd.DataFrame:
    """One row per grain that left the surface, keyed by its run, case, V_in, w and repeat."""
    rows = []
    for sp, splash in finished_runs(run_dirs, planned=planned):
        keys = _run_keys(sp)
        rows.extend({**keys, **grain} for grain in splash.get("ejecta", []))
    return pd.DataFrame(rows)


def beds_table(bed_dirs: Iterable[Path]) -> pd.DataFrame:
    """One row per finished bed: how it was made (parent, stiffness, moisture, preparation), its packing
    (analysis/packing.py) and what it cost."""
    rows = []
    for bed_dir in bed_dirs:
        status, sp = read_json(bed_dir / STATUS) or {}, read_json(bed_dir / STATEPOINT)
        if status.get("state") != DONE or sp is None:
            continue
        row = {"bed_id": sp["id"], "bed_index": sp.get("bed_index"), "parent_bed_id": sp.get("parent_bed_id"),
               "moisture": RecordedRun.of(sp).moisture,
               "youngs_modulus_pa": (sp.get("numerics") or {}).get("youngs_modulus_pa"),
               "preparation": RecordedRun.of(sp).bed_preparation}
        row.update({k: status.get(k) for k in COST_COLUMNS})
        row.update({f"packing.{k}": v for k, v in (status.get("packing") or {}).items()})
        rows.append(row)
    return pd.DataFrame(rows)


def energy_rows(run_dirs: Iterable[Path], planned: Planned = None) -> pd.DataFrame:
    """Kinetic energy of all grains over time, one row per impact and full snapshot (J, s)."""
    rows = []
    for sp, splash in finished_runs(run_dirs, planned=planned):
        keys = _run_keys(sp)
        for time_s, ke in splash.get("kinetic_energy_j", []):
            rows.append({**keys, "time_s": time_s, "kinetic_energy_j": ke,
                         "ke_over_ke_in": ke / splash["ke_in_j"] if splash.get("ke_in_j") else math.nan})
    return pd.DataFrame(rows)


SETTING_PREFIXES = ("grains.", "material.", "bed.", "impact.", "liquid.", "numerics.", "output.", "shortcuts.")
NOT_CASE_COLUMNS = {"impact.repeats", "impact.incident_velocity_m_s", "liquid.moisture"}


def case_columns(runs: pd.DataFrame) -> list[str]:
    """incident_velocity, moisture, then every setting that differs between the runs' cases.

    Grouping by these (NaN kept: a dry run has no liquid properties) is grouping by case: two cases
    always differ in at least one setting, whether it came from an axis or an extra case.
    """
    varying = [c for c in runs.columns if c.startswith(SETTING_PREFIXES) and c not in NOT_CASE_COLUMNS
               and runs[c].dropna().astype(str).nunique() > 1]
    return ["incident_velocity", "moisture"] + varying


MIN_VALUES_FOR_INTERVAL = 3
"""Fewer values give no 95% interval (NaN): a t-interval with one degree of freedom is 12.7 standard
errors wide and says nothing."""


def summary_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Per case (V_in x w, and every other setting that differs): mean, std, sem, 95% interval, count.

    The statistics of each observable are over the impacts where it is defined (v_ej: impacts with at
    least one ejectum; e_r: rebounded ones), so `{obs}_count` can be below `impacts`; with fewer than
    MIN_VALUES_FOR_INTERVAL values the interval is NaN.
    """
    if runs.empty:
        return pd.DataFrame(columns=["incident_velocity", "moisture"])
    group = case_columns(runs)
    observables = [o for o in OBSERVABLES + MORE_OBSERVABLES if o in runs]
    values = runs[observables].apply(pd.to_numeric, errors="coerce").replace([np.inf, -np.inf], np.nan)
    grouped = values.groupby([runs[c] for c in group], sort=True, dropna=False)
    mean, std, n = grouped.mean(), grouped.std(ddof=1), grouped.count()
    sem = std / np.sqrt(n)
    half = sem * t_quantiles_95(n.to_numpy())
    half = half.where(n >= MIN_VALUES_FOR_INTERVAL)
    columns = {"impacts": grouped.size()}
    for obs in observables:
        columns.update({f"{obs}_mean": mean[obs], f"{obs}_std": std[obs], f"{obs}_sem": sem[obs],
                        f"{obs}_ci95_low": mean[obs] - half[obs], f"{obs}_ci95_high": mean[obs] + half[obs],
                        f"{obs}_count": n[obs]})
    return pd.DataFrame(columns).reset_index().rename(columns=dict(enumerate(group)))


def write_tables(run_dirs: list[Path], tables_dir: Path, bed_dirs: list[Path] | None = None,
                 planned: Planned = None) -> dict[str, pd.DataFrame]:
    """runs, ejecta, summary, energy (kinetic energy over time) and beds, each as .csv and .parquet,
    by rename; and their data dictionary, columns.csv (analysis/datadict.py)."""
    tables_dir.mkdir(parents=True, exist_ok=True)
    runs = runs_table(run_dirs, planned)
    tables = {"runs": runs, "ejecta": ejecta_rows(run_dirs, planned), "summary": summary_table(runs),
              "energy": energy_rows(run_dirs, planned), "beds": beds_table(bed_dirs or [])}
    for name, frame in tables.items():
        write_frame(frame, tables_dir, name)
    columns = dictionary(tables)
    atomic_write_with(Path(tables_dir) / f"{COLUMNS_TABLE}.csv", lambda tmp: columns.to_csv(tmp, index=False))
    return tables


def write_frame(frame: pd.DataFrame, tables_dir: Path, name: str) -> None:
    """<name>.csv and <name>.parquet, each written atomically (analysis/files.py)."""
    atomic_write_with(Path(tables_dir) / f"{name}.csv", lambda tmp: frame.to_csv(tmp, index=False))
    atomic_write_with(Path(tables_dir) / f"{name}.parquet", lambda tmp: frame.to_parquet(tmp, index=False))


def read_table(tables_dir: Path, name: str) -> pd.DataFrame | None:
    """A table written by write_tables, Parquet first, CSV if the Parquet file is unreadable."""
    for ext, reader in (("parquet", pd.read_parquet), ("csv", pd.read_csv)):
        path = Path(tables_dir) / f"{name}.{ext}"
        if path.exists():
            try:
                return reader(path)
            except Exception:  # a damaged table: try the other format
                continue
    return None
