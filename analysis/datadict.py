"""The tables' data dictionary: every column of every table with its unit and what it holds.

`write_tables` writes it as tables/columns.csv (column, unit, definition, table) beside the tables it
describes, from the frames as written, so it lists exactly the columns a workspace has. Observables take
their unit and definition from the registry (analysis/observables/), the analysis settings from
analysis/definitions.py; the rest is declared here. A setting column's unit is read from its name's
suffix, the project's naming rule (`_m_s` m/s, `_pa` Pa, `_diameters` mean grain diameters).

    python -m analysis.datadict WORKSPACE/tables/columns.csv > docs/tables.md   (`make docs`)
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from .definitions import DEFINITIONS
from .observables import REGISTRY
from .observables.ejecta import EJECTA_GRAIN_COLUMNS

COLUMNS = ["column", "unit", "definition", "table"]

SUFFIX_UNITS = (("_m_s", "m/s"), ("_m2", "m2"), ("_kg_m3", "kg/m3"), ("_m3", "m3"), ("_n_m", "N/m"),
                ("_pa_s", "Pa s"), ("_m", "m"), ("_s", "s"), ("_j", "J"), ("_n", "N"), ("_pa", "Pa"),
                ("_deg", "deg"), ("_mb", "MB"), ("_kg", "kg"), ("_diameters", "<d>"), ("_hz", "Hz"))
"""Name suffix -> unit, longest first where one ends another (`_m_s` before `_s`)."""

NAMED: dict[str, tuple[str, str]] = {
    "case_id": ("", "hash of the case: V_in, w and every other setting that differs, without the repeat"),
    "run_id": ("", "hash of the impact's identity; its folder impacts/<run_id>/"),
    "incident_velocity": ("m/s", "V_in, the incident grain's launch speed (impact.incident_velocity_m_s)"),
    "moisture": ("1", "w, liquid mass over grain mass (liquid.moisture)"),
    "repeat": ("1", "the repeat: fixes the impact's bed seed and impact point"),
    "bed_id": ("", "hash of the bed the impact hit; its folder beds/<bed_id>/"),
    "analysis_code": ("", "hash of the analysis code that made the row's splash.json"),
    "geometry": ("", "monolayer or disks (shortcuts.geometry)"),
    "bond_number": ("1", "the bed's Bond number (capillary.bond_number; 0 when dry)"),
    "target_x_m": ("m", "x of the seeded impact point"),
    "wall_time_s": ("s", "wall time of the run"), "cpu_time_s": ("s", "CPU time of the run"),
    "peak_memory_mb": ("MB", "peak memory of the run"),
    "ran_on": ("", "the machine's boot id (or host); costs compare only between runs of one machine"),
    "binary_version": ("", "the LIGGGHTS binary's version banner the run was made with"),
    "template_hash": ("", "hash of the deck templates the run was rendered from"),
    "seed": ("1", "the impact's seed, from the sweep's seed and the repeat (runs of one repeat share it)"),
    "impacts": ("1", "finished impacts of the case"),
    "time_s": ("s", "time after launch of a full snapshot"),
    "kinetic_energy_j": ("J", "kinetic energy of all grains at that snapshot"),
    "ke_over_ke_in": ("1", "that energy over the incident grain's at launch"),
    "bed_index": ("1", "which of the sweep's bed.count beds"), "parent_bed_id": ("", "the bed this one was made from"),
    "youngs_modulus_pa": ("Pa", "Young's modulus the bed was settled with"),
    **EJECTA_GRAIN_COLUMNS,
}
"""Columns that are neither observables nor settings."""

PREFIXES = {"analysis.": "analysis definition", "derived.": "number derived from the settings (statepoint numerics)",
            "shortcut.": "shortcut as the run recorded it", "capillary.": "capillary block of the run's statepoint",
            "cost.": "what the run cost (status.json)", "packing.": "the settled bed's packing (analysis/packing.py)"}
STATS = {"_mean": "mean", "_std": "standard deviation", "_sem": "standard error of the mean",
         "_ci95_low": "95% interval's lower end", "_ci95_high": "95% interval's upper end", "_count": "values behind"}


def unit_of_name(column: str) -> str:
    """The unit a column's name declares by its suffix; '' when it declares none."""
    return next((unit for suffix, unit in SUFFIX_UNITS if column.endswith(suffix)), "")


def describe(column: str) -> tuple[str, str]:
    """(unit, definition) of one column of any table."""
    if column in REGISTRY:
        o = REGISTRY[column]
        return o.unit, o.definition
    if column in NAMED:
        return NAMED[column]
    for suffix, what in STATS.items():
        if column.endswith(suffix) and column[: -len(suffix)] in {*REGISTRY, "bond_number"}:
            base_unit, definition = describe(column[: -len(suffix)])
            return ("1" if suffix == "_count" else base_unit), f"{what} over the case's impacts of: {definition}"
    prefix = next((p for p in PREFIXES if column.startswith(p)), None)
    if prefix == "analysis." and column[len(prefix):] in DEFINITIONS:
        return unit_of_name(column), DEFINITIONS[column[len(prefix):]][1]
    if prefix:
        return unit_of_name(column), PREFIXES[prefix]
    if "." in column:
        return unit_of_name(column), f"the sweep setting {column} (docs/guide/sweep_reference.md)"
    return unit_of_name(column), "a case setting that differs between cases" if column else ""


def dictionary(tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per column of each table, in the tables' own column order."""
    rows = [{"column": c, **dict(zip(("unit", "definition"), describe(str(c)))), "table": name}
            for name, frame in tables.items() for c in frame.columns]
    return pd.DataFrame(rows, columns=COLUMNS)


def markdown(frame: pd.DataFrame) -> str:
    """docs/tables.md: a section per table, a row per column."""
    lines = ["# The tables' columns", "",
             "Generated by `make docs` from a workspace's `tables/columns.csv` (analysis/datadict.py), which "
             "`campaign report` writes beside the tables. Units are SI; `1` is a ratio, a count or a flag; "
             "`<d>` is the mean grain diameter; an empty unit: the name declares none (a word, an id, or a "
             "ratio or count the name does not mark).", ""]
    for table, rows in frame.groupby("table", sort=False):
        lines += [f"## {table}", "", "| column | unit | definition |", "|---|---|---|"]
        lines += [f"| `{r.column}` | {r.unit if isinstance(r.unit, str) else ''} | "
                  f"{str(r.definition).replace('|', chr(92) + '|')} |" for r in rows.itertuples()]
        lines.append("")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m analysis.datadict TABLES/columns.csv", file=sys.stderr)
        return 2
    print(markdown(pd.read_csv(Path(argv[0]), keep_default_na=False)), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
