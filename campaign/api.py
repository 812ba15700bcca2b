"""The campaign from Python: a sweep, its plan and status as DataFrames, a local run, the tables.

For a notebook or a script, the same library calls the `campaign` command makes, without its process-wide
side effects: no signal handler is installed (a Jupyter kernel keeps its own Ctrl-C), errors are raised
as campaign.errors exceptions instead of being turned into exit codes, and an interrupted run leaves the
next one free to start (the local executor clears the stop flag). Every call reads the workspace afresh,
so one `Campaign` may be used again and again in one kernel.

    from campaign.api import Campaign
    c = Campaign("sweeps/smoke.yaml", workspace="runs/smoke")
    c.plan()           # one row per impact, a column per axis
    c.run(jobs=2)      # 0: every run done; 1: some failed (c.status() says which)
    c.tables()["summary"]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from .executors.base import preflight
from .plan import Plan
from .spec import Sweep, load_sweep
from .workspace import Workspace


class Campaign:
    """One sweep file and the workspace its runs go to (default runs/<sweep name>, as the command's)."""

    def __init__(self, sweep_file: str | Path, workspace: str | Path | None = None):
        self.sweep_file = Path(sweep_file)
        self.sweep: Sweep = load_sweep(self.sweep_file)
        self.root = Path(workspace) if workspace is not None else Path("runs") / self.sweep.name
        preflight(self.runs)  # every point runnable, as before any command

    @property
    def runs(self) -> Plan:
        """The plan, read afresh: an adaptive sweep's grows with the rounds its workspace has judged."""
        from .adaptive_run import sweep_plan

        return sweep_plan(self.sweep, self.root)

    def __repr__(self) -> str:
        return (f"Campaign({str(self.sweep_file)!r}: {len(self.runs.impacts)} impacts on {len(self.runs.beds)} "
                f"beds, workspace {str(self.root)!r})")

    def plan(self) -> pd.DataFrame:
        """One row per impact: run_id, case_id, bed_id, repeat, and one column per axis of the sweep
        (`section.field`, SI units), so a run can be found by its settings."""
        rows = []
        for run in self.runs.impacts:
            row = {"run_id": run.id, "case_id": run.case_id, "bed_id": run.bed.id, "repeat": run.repeat}
            for key in self.runs.axes:
                section, name = key.split(".", 1)
                row[key] = run.point.get(section, {}).get(name)
            rows.append(row)
        return pd.DataFrame(rows)

    def run(self, jobs: int = 1) -> int:
        """Run every unfinished bed and impact here with `jobs` LIGGGHTS processes at a time, then write
        the tables (as `campaign run SWEEP -j JOBS`); the exit code: 0 all done, 1 some run failed."""
        from .commands import cmd_run

        return cmd_run(self.runs, self.root, self._args("run", "-j", str(jobs)))

    def report(self) -> int:
        """Re-analyse what needs it and rebuild the tables, figures and report.html (`campaign report`)."""
        from .commands import cmd_report

        return cmd_report(self.runs, self.root, self._args("report"))

    def status(self) -> pd.DataFrame:
        """One row per run (a study: every rung's): kind, id, state, reason, error, attempt, wall time."""
        from .commands import status_frame
        from .converge import workspace_plan

        return status_frame(workspace_plan(self.runs), Workspace(self.root))

    def tables(self) -> dict[str, pd.DataFrame]:
        """The workspace's current tables by name (runs, ejecta, summary, ...); empty before any run."""
        folder = Workspace(self.root).tables_dir
        return {p.stem: pd.read_parquet(p) for p in sorted(folder.glob("*.parquet"))}

    def _args(self, command: str, *flags: str) -> argparse.Namespace:
        """The command line's arguments with its defaults: the command functions take nothing else."""
        from .cli import _parser  # the parser itself, so a flag's default is written once

        return _parser().parse_args([command, str(self.sweep_file), "--workspace", str(self.root), *flags])
