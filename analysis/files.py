"""The files of a campaign workspace: their names, what each holds, and the one way to write and read them.

    <workspace>/sweep.json               the validated sweep as run
    <workspace>/beds/<bed_id>/           statepoint.json, status.json, grains.data or parent.data, in.bed,
                                         log.liggghts, stdout.txt, bed.data, bed.restart
    <workspace>/impacts/<run_id>/        statepoint.json, status.json, bed.data and bed.restart (links),
                                         in.impact, log.liggghts, stdout.txt, dump.full, dump.motion,
                                         dump.incident, dump.pairs, splash.json
    <workspace>/tables/                  <table>.csv and <table>.parquet
    <workspace>/history.csv              one row per local `campaign run`: when, wall and tool seconds,
                                         runs done and failed, -j (the campaign's measured wall time)
    <workspace>/figures/, report.html, vtk/

Workspaces made before the impacts folder was named for what it holds keep it as `cases/`; they are
read as they are (impacts_dir).

- statepoint.json: what made the run. kind ("bed" | "impact"), id, point (every setting), the seeds,
  the numbers derived from the settings (numerics, capillary, derived launch), the shortcuts in force,
  provenance (binary, versions, template hash) and `identity`: the payload the id is the hash of.
- status.json: written last, by rename; `state` is one of STATES; a failed run carries a `reason`
  from FAILURE_REASONS and LIGGGHTS's own `error` line; wall, CPU and tool seconds, peak memory.
- splash.json: one impact's splash numbers (analysis/splash.py) and the definitions they were made with.

Every write goes to a temporary file in the same folder and is renamed over the target, so a killed
process leaves either the old file or the new one, never half of one.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

SWEEP = "sweep.json"
HISTORY = "history.csv"
HISTORY_COLUMNS = ("started_utc", "wall_s", "tool_s", "impacts_done", "impacts_failed", "beds_failed", "jobs",
                   "host", "ended", "beds_settled", "beds_from_store")
"""history.csv: one row per local `campaign run`; ended is finished or interrupted (an interrupted run
records only its wall time, -j and host); beds_settled the beds LIGGGHTS made, beds_from_store those
taken from the bed store instead (campaign/bedstore.py)."""
STATEPOINT = "statepoint.json"
STATUS = "status.json"
SPLASH = "splash.json"
LOG = "log.liggghts"
STDOUT = "stdout.txt"
BED_DATA = "bed.data"
BED_RESTART = "bed.restart"
DUMP_FULL = "dump.full"
DUMP_MOTION = "dump.motion"
DUMP_INCIDENT = "dump.incident"
DUMP_PAIRS = "dump.pairs"
DUMP_SLEEPERS = "dump.sleepers"
"""Every contact as it stood when the grains at rest fell asleep (shortcuts.sleep_after_impact_s): those
among sleepers leave dump.pairs from then on (analysis.contacts.read_contact_snapshots adds them back)."""
DUMP_SLEEPER_IDS = "dump.sleeperids"
"""The ids of the grains frozen then (the frozen deep and far grains among them)."""
DUMP_BURIED = "dump.buried"
"""The sleepers taken out of the impact at each look (shortcuts.bury_sleepers_diameters), as they were
then, in dump.full's columns (analysis.full_frames.read_full_frames adds them back)."""

BEDS = "beds"
IMPACTS = "impacts"
LEGACY_IMPACTS = "cases"
TABLES = "tables"
FIGURES = "figures"

PENDING, RUNNING, DONE, FAILED = "pending", "running", "done", "failed"
STATES = (PENDING, RUNNING, DONE, FAILED)

FAILURE_REASONS = {
    "liggghts_error": "LIGGGHTS stopped with an error (its ERROR line is the run's error)",
    "missing_output": "LIGGGHTS ended but did not write what the run must leave (bed.data, dump.full)",
    "incomplete_dump": "a dump does not end at the planned final step",
    "lost_atoms": "grains went missing during the run",
    "not_finite": "NaN or infinite positions or velocities",
    "left_plane": "a grain left the plane of motion",
    "energy_growth": "the grains gained kinetic energy beyond what the launch put in",
    "analysis_failed": "the splash analysis could not read the run's dumps",
    "dependency_failed": "the bed this run needs failed",
    "terminated": "stopped by a signal (the campaign interrupted, a SLURM time limit, scancel, preemption)",
    "preparation_failed": "the tool could not prepare the run (a file could not be written)",
}
"""Why a run failed: a fixed set, so `campaign status` can group failures."""


def impacts_dir(workspace: Path) -> Path:
    """The workspace's impact run folders: impacts/, or cases/ in a workspace of the older layout."""
    workspace = Path(workspace)
    legacy = workspace / LEGACY_IMPACTS
    return legacy if legacy.is_dir() and not (workspace / IMPACTS).exists() else workspace / IMPACTS


def _atomic(path: Path, write: Callable[[Path], None]) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        if exc.filename is None:  # a writer's error (pyarrow's, a full disk) names no file: name the target
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc
        raise
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_text(path: Path, text: str) -> None:
    _atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def _json_default(value: Any) -> Any:
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {value!r}")


def atomic_write_json(path: Path, data: Any) -> None:
    atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True, default=_json_default) + "\n")


def atomic_write_with(path: Path, write: Callable[[Path], None]) -> None:
    """Any writer (a DataFrame's to_parquet, a figure's savefig) made atomic: it writes a temporary path."""
    _atomic(path, write)


def read_json(path: Path) -> dict[str, Any] | None:
    """A JSON object from a file, or None when it is missing, unreadable or not an object."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    return data if isinstance(data, dict) else None


def read_statepoint(run_dir: Path) -> dict[str, Any]:
    """A run's statepoint.json; a missing or unreadable one raises FileNotFoundError naming the run."""
    data = read_json(Path(run_dir) / STATEPOINT)
    if data is None:
        raise FileNotFoundError(f"{run_dir}: no readable {STATEPOINT}")
    return data


def read_status(run_dir: Path) -> dict[str, Any]:
    """A run's status.json, or {"state": "pending"} when there is none (yet)."""
    return read_json(Path(run_dir) / STATUS) or {"state": PENDING}
