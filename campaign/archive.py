"""Finished impacts carried from one workspace to another (`campaign converge --import FILE`).

A faithful impact costs about half an hour of one core, so a convergence study with five of them per
point is more than one session, and a workspace does not survive the change of machine. The study
therefore writes its rows (tables/convergence_runs.csv: one finished impact per row, with its settings,
observables and cost) and a later study reads such files back: an imported row stands for the run of
the same id (the id is the hash of the run's settings, bed seed and impact point, campaign/identity.py),
only where this workspace has not finished that run, and the run is not run again. The statistics then
pool the pairs of every session; the speed-ups use only pairs whose two impacts ran on one machine
(`ran_on`), since CPU seconds of two machines are no ratio.

An imported row is then the only record of its run here, and a wrong one is never run again: it would
pair a made-up result with a real one, and be written back for the next session. So before anything
runs, each row of a run of the study must agree with the plan's run of its id (keys and settings), its
costs must be finite and > 0, its observables numbers, and one run must have one result; a file that
breaks any of these is refused with every problem's line and column.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from analysis.convergence import CONVERGENCE_OBSERVABLES
from analysis.tables import MORE_OBSERVABLES, OBSERVABLES, point_columns

from .errors import UsageError
from .plan import RUN_EXCLUDED_FIELDS, RUN_EXCLUDED_SECTIONS, ImpactRun, Plan, run_defining
from .spec import SECTIONS

REQUIRED_COLUMNS = ("run_id", "cpu_time_s", "wall_time_s", "incident_velocity", "moisture")
"""What an imported row must carry to be paired and costed (the observables may be missing: a pair
without one is left out of that observable only)."""

LOCAL = "workspace"
"""The `source` of rows finished in this workspace; an imported row's source is the file it came from."""

MEMBERSHIP_COLUMNS = ("rung", "reference", "pair_key", "point_key", "settings")
"""Columns the study's membership adds to a row (converge.Study.membership): they say which rung held
the run when the file was written, not what the run is, so a run two rungs share is two rows that
differ in them only; the study that imports the row names its own."""

ID_COLUMNS = ("run_id", "case_id", "bed_id")
"""Read as text: an id of 16 hex digits that happen to be all decimal would otherwise become a number."""

KEY_COLUMNS = ("case_id", "incident_velocity", "moisture", "repeat", "bed_id")
COST_CHECKED = ("cpu_time_s", "wall_time_s")
ROW_OBSERVABLES = tuple(dict.fromkeys([*CONVERGENCE_OBSERVABLES, *OBSERVABLES, *MORE_OBSERVABLES]))
"""The per-impact numbers an imported row may carry: each a number (`rebounded` a bool) or empty."""

MEASURED = tuple(c for c in ROW_OBSERVABLES if c != "bond_number")
"""The observables a finished run has and an unfinished one lacks (the Bond number follows from the
settings: analysis/tables.run_row writes it for any state point)."""

RELATIVE_TOLERANCE = 1e-9
"""How close an imported number must be to the plan's (or to its duplicate's): a float written to CSV
and read back is equal to far better, another setting differs by far more."""

MAX_PROBLEMS_SHOWN = 10


def read_imports(paths: Iterable[str | Path], plan: Plan) -> pd.DataFrame:
    """The rows of every file, checked against the study's merged plan (`Study.merged_plan`).

    A row whose run id is an impact of the plan stands for that finished run, so it must be that run:
    its keys and settings those of the plan's run, its costs finite and > 0, its observables numbers
    (and not all empty: the run would then never be run). A run found twice is kept once when the rows
    agree and refused when they do not. Rows of other runs are kept unchecked: the study ignores them.
    Every problem is reported at once (a UsageError naming file, line and column); the rows returned
    carry the plan's keys and settings, so what the study writes back comes from the plan."""
    ours = {run.id: run for run in plan.impacts}
    files = [(Path(path), _read_table(Path(path))) for path in paths]
    problems = [p for path, frame in files for p in _row_problems(path, frame, ours)]
    problems += list(_duplicate_problems(files, ours))
    if problems:
        raise UsageError(problems[:MAX_PROBLEMS_SHOWN] + (
            [f"... and {len(problems) - MAX_PROBLEMS_SHOWN} more problems in the imported rows"]
            if len(problems) > MAX_PROBLEMS_SHOWN else []))
    if not files:
        return pd.DataFrame(columns=[*REQUIRED_COLUMNS, "ran_on", "source"])
    frame = pd.concat([_labelled(path, frame) for path, frame in files], ignore_index=True)
    return _as_planned(frame.drop_duplicates("run_id", keep="first"), ours)


def _read_table(path: Path) -> pd.DataFrame:
    """One file as written; a file that is missing, unreadable or lacks a required column is refused."""
    try:
        frame = pd.read_csv(path, dtype=dict.fromkeys(ID_COLUMNS, str)).copy()  # one block per dtype
    except FileNotFoundError:
        raise UsageError(f"--import {path}: no such file") from None
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise UsageError(f"--import {path}: not a readable CSV table ({exc})") from None
    missing = [c for c in REQUIRED_COLUMNS if c not in frame.columns]
    if missing:
        raise UsageError(f"--import {path}: lacks the column(s) {', '.join(missing)}; expected a "
                         "tables/convergence_runs.csv written by campaign converge")
    return frame


def _labelled(path: Path, frame: pd.DataFrame) -> pd.DataFrame:
    """The rows with where they came from: the file, or the file an earlier import took them from."""
    if "ran_on" not in frame:
        frame["ran_on"] = "unrecorded"
    frame["source"] = str(path) if "source" not in frame else frame["source"].where(
        frame["source"].notna() & (frame["source"] != LOCAL), str(path))
    return frame


def planned_row(run: ImpactRun) -> dict[str, Any]:
    """The keys and settings a row of this run holds (analysis/tables.run_row): what an imported row of
    its id must agree with. The analysis definitions and impact.repeats are left out: neither changes
    what the run computed (campaign/plan.run_defining)."""
    keys = {"case_id": run.case_id, "incident_velocity": run.incident_velocity, "moisture": run.moisture,
            "repeat": run.repeat, "bed_id": run.bed.id}
    return {**keys, **point_columns(run_defining(run.point))}


def is_setting_column(column: str) -> bool:
    """A section.field column of a run-defining setting (not derived.*, shortcut.*, cost.*, analysis.*)."""
    section, _, name = column.partition(".")
    return (bool(name) and section in SECTIONS and section not in RUN_EXCLUDED_SECTIONS
            and (section, name) not in RUN_EXCLUDED_FIELDS)


def _row_problems(path: Path, frame: pd.DataFrame, ours: dict[str, ImpactRun]) -> Iterator[str]:
    """What is wrong with each row of a run of the study, by the line an editor shows (the header is
    line 1 and a row is one line: campaign writes no line break inside a cell)."""
    settings = [c for c in frame.columns if c in KEY_COLUMNS or is_setting_column(c)]
    observables = [c for c in ROW_OBSERVABLES if c in frame.columns]
    measured = [c for c in MEASURED if c in frame.columns]
    for index, row in enumerate(frame.to_dict("records")):
        run = ours.get(row["run_id"])
        if run is None:
            continue
        where = f"--import {path}, line {index + 2}"
        planned = planned_row(run)
        for column in settings:
            if not _same(row[column], planned.get(column)):
                yield (f"{where}, column {column}: {_shown(row[column])}, but run {run.id} of this study has "
                       + (f"{column} {_shown(planned[column])}" if column in planned else f"no {column} (empty)"))
        for column in COST_CHECKED:
            if not 0 < _as_number(row[column]) < math.inf:
                yield f"{where}, column {column}: {_shown(row[column])}, but a cost is a finite number of seconds > 0"
        for column in observables:
            if not _empty(row[column]) and not math.isfinite(_as_number(row[column])):
                yield f"{where}, column {column}: {_shown(row[column])}, but an observable is a finite number or empty"
        if all(_empty(row[c]) for c in measured):
            names = measured or list(MEASURED)
            yield (f"{where}, columns {', '.join(names[:3])}" + (f" and {len(names) - 3} more" if len(names) > 3 else "")
                   + ": no observable, but an imported row stands for a finished run (it is not run again)")


def _duplicate_problems(files: list[tuple[Path, pd.DataFrame]], ours: dict[str, ImpactRun]) -> Iterator[str]:
    """Rows of one run (in one file or in two) that differ in a column both files have; which of the two
    results the run gave cannot be told, so both are refused. `source` and the membership columns are
    where the row has been, not what the run gave."""
    first: dict[str, tuple[Path, int, dict[str, Any], set[str]]] = {}
    for path, frame in files:
        columns = set(frame.columns) - {"source", *MEMBERSHIP_COLUMNS}
        for index, row in enumerate(frame.to_dict("records")):
            if row["run_id"] not in ours:
                continue
            if row["run_id"] not in first:
                first[row["run_id"]] = (path, index, row, columns)
                continue
            path0, index0, row0, columns0 = first[row["run_id"]]
            differ = [c for c in frame.columns if c in columns and c in columns0 and not _same(row[c], row0[c])]
            if differ:
                column = differ[0]
                more = f" (and {len(differ) - 1} more columns)" if len(differ) > 1 else ""
                yield (f"--import {path}, line {index + 2}, column {column}{more}: {_shown(row[column])}, but "
                       f"--import {path0}, line {index0 + 2} has {_shown(row0[column])} for the same run "
                       f"{row['run_id']} (two results for one run)")


def _as_planned(frame: pd.DataFrame, ours: dict[str, ImpactRun]) -> pd.DataFrame:
    """The rows of the plan's runs with the plan's keys and settings (equal to the file's, once checked,
    and now also where an older file lacks a column): what the study writes back is the plan's."""
    records = frame.to_dict("records")
    for row in records:
        if row["run_id"] in ours:
            row.update({k: math.nan if v is None else v for k, v in planned_row(ours[row["run_id"]]).items()})
    return pd.DataFrame(records)


def _empty(value: Any) -> bool:
    return value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value))


def _as_number(value: Any) -> float:
    """A cell as a number, NaN if it is none: a bool (`rebounded`) is 0 or 1, and a column that also
    holds text was read as text, so a number there is parsed."""
    if isinstance(value, (bool, np.bool_)):
        return float(value)
    if isinstance(value, str):
        value = {"True": 1.0, "False": 0.0}.get(value, value)
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _same(a: Any, b: Any) -> bool:
    """Two cells agree: both empty, numbers within RELATIVE_TOLERANCE, or the same text."""
    if _empty(a) or _empty(b):
        return _empty(a) and _empty(b)
    x, y = _as_number(a), _as_number(b)
    if math.isnan(x) or math.isnan(y):
        return str(a) == str(b)
    return math.isclose(x, y, rel_tol=RELATIVE_TOLERANCE)


def _shown(value: Any) -> str:
    if _empty(value):
        return "empty"
    if isinstance(value, str):
        return repr(value)
    return repr(value.item() if isinstance(value, np.generic) else value)


def with_imports(local: pd.DataFrame, imported: pd.DataFrame | None) -> pd.DataFrame:
    """This workspace's finished runs, then the imported rows of the runs it has not finished."""
    local = local.assign(source=LOCAL)
    if imported is None or imported.empty:
        return local
    extra = imported[~imported.run_id.isin(set(local.run_id))]
    if extra.empty:
        return local
    # only the columns both know (a row from an older version lacks a newer column: it stays NaN)
    extra = extra.drop(columns=list(MEMBERSHIP_COLUMNS), errors="ignore")
    if local.empty:  # an empty frame's columns would turn every whole-number column into floats
        return extra.reset_index(drop=True)
    return pd.concat([local, extra], ignore_index=True)


def without_imported(plan: Plan, imported_ids: set[str]) -> Plan:
    """The plan without the impacts that imported rows stand for, and without the beds only they used
    (a bed is kept with every bed it is made from)."""
    impacts = [run for run in plan.impacts if run.id not in imported_ids]
    needed = {bed.id for run in impacts for bed in run.bed.chain()}
    return replace(plan, impacts=impacts, beds=[b for b in plan.beds if b.id in needed])
