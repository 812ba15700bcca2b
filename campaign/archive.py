"""Finished impacts carried from one workspace to another (`campaign converge --import FILE`).

A faithful impact costs about half an hour of one core, so a convergence study with five of them per
point is more than one session, and a workspace does not survive the change of machine. The study
therefore writes its rows (tables/convergence_runs.csv: one finished impact per row, with its settings,
observables and cost) and a later study reads such files back: an imported row stands for the run of
the same id (the id is the hash of the run's settings, bed seed and impact point, campaign/identity.py),
only where this workspace has not finished that run, and the run is not run again. The statistics then
pool the pairs of every session; the speed-ups use only pairs whose two impacts ran on one machine
(`ran_on`), since CPU seconds of two machines are no ratio.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path

import pandas as pd

from .errors import UsageError
from .plan import Plan

REQUIRED_COLUMNS = ("run_id", "cpu_time_s", "wall_time_s", "incident_velocity", "moisture")
"""What an imported row must carry to be paired and costed (the observables may be missing: a pair
without one is left out of that observable only)."""

LOCAL = "workspace"
"""The `source` of rows finished in this workspace; an imported row's source is the file it came from."""


def read_imports(paths: Iterable[str | Path]) -> pd.DataFrame:
    """The rows of every file, the first file's row winning for a run id found twice; a file that is
    missing, unreadable or lacks a required column is refused with its name, before anything runs."""
    frames = []
    for path in paths:
        path = Path(path)
        try:
            frame = pd.read_csv(path).copy()  # one block per dtype: columns are added below
        except FileNotFoundError:
            raise UsageError(f"--import {path}: no such file") from None
        except (OSError, ValueError, pd.errors.ParserError) as exc:
            raise UsageError(f"--import {path}: not a readable CSV table ({exc})") from None
        missing = [c for c in REQUIRED_COLUMNS if c not in frame.columns]
        if missing:
            raise UsageError(f"--import {path}: lacks the column(s) {', '.join(missing)}; expected a "
                             "tables/convergence_runs.csv written by campaign converge")
        if "ran_on" not in frame:
            frame["ran_on"] = "unrecorded"
        frame["source"] = str(path) if "source" not in frame else frame["source"].where(
            frame["source"].notna() & (frame["source"] != LOCAL), str(path))
        frames.append(frame)
    if not frames:
        return pd.DataFrame(columns=[*REQUIRED_COLUMNS, "ran_on", "source"])
    return pd.concat(frames, ignore_index=True).drop_duplicates("run_id", keep="first")


def with_imports(local: pd.DataFrame, imported: pd.DataFrame | None) -> pd.DataFrame:
    """This workspace's finished runs, then the imported rows of the runs it has not finished."""
    local = local.assign(source=LOCAL)
    if imported is None or imported.empty:
        return local
    extra = imported[~imported.run_id.isin(set(local.run_id))]
    if extra.empty:
        return local
    # only the columns both know (a row from an older version lacks a newer column: it stays NaN)
    extra = extra.drop(columns=["rung", "reference", "pair_key", "point_key", "settings"], errors="ignore")
    return pd.concat([local, extra], ignore_index=True)


def without_imported(plan: Plan, imported_ids: set[str]) -> Plan:
    """The plan without the impacts that imported rows stand for, and without the beds only they used
    (a bed is kept with every bed it is made from)."""
    impacts = [run for run in plan.impacts if run.id not in imported_ids]
    needed = {bed.id for run in impacts for bed in run.bed.chain()}
    return replace(plan, impacts=impacts, beds=[b for b in plan.beds if b.id in needed])
