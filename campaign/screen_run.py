"""What `campaign screen` writes once the design's runs are done: tables/screen.csv, tables/screen_ranking.csv,
tables/screen_design.csv, figures/screen.png and the best parameter set as a ready sweep file (screen_best.yaml).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from analysis.screen import Quantity, Target, cube, quantities, ranking, screen_table
from analysis.screen_plot import screen_figure
from analysis.tables import read_table, write_frame

from .screen import ScreenPlan, design_frame
from .screen_design import FACTORIAL, MORRIS
from .spec import Sweep, parse_sweep
from .sweepfile import read_sweep_file
from .tableset import table_generation
from .workspace import Workspace, atomic_write_text

TABLES = ("screen", "screen_ranking", "screen_design")
BEST = "screen_best.yaml"


def _design(sp: ScreenPlan) -> pd.DataFrame:
    """The design with each parameter's unit position as u.<parameter> (what the effects divide by)."""
    frame = design_frame(sp.rows)
    for key in sp.plan.sweep.screen.parameters:  # a factorial set has no position on a range: NaN
        frame[f"u.{key}"] = [r.unit.get(key, np.nan) for r in sp.rows]
    return frame


def _targets(sweep: Sweep) -> list[Target]:
    return [Target(Quantity(t.name, t.observable, t.statistic, t.moisture), t.low, t.high, t.precision)
            for t in sweep.screen.targets]


def results(sp: ScreenPlan, runs: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """The three tables from the runs table (one line per finished impact) and the design's membership."""
    screen = sp.plan.sweep.screen
    obs = sorted({*screen.observables, *(t.observable for t in screen.targets)})
    frame = sp.membership.merge(runs[["run_id", *obs]], on="run_id", how="left")
    c = cube(frame, obs, len(sp.rows))
    design = _design(sp)
    kinds = {k: (MORRIS if p.range is not None else FACTORIAL) for k, p in screen.parameters.items()}
    targets = _targets(sp.plan.sweep)
    qs = quantities(list(screen.observables), sorted(sp.plan.sweep.liquid.moisture), [t.quantity for t in targets])
    table = screen_table(c, design, kinds, qs, screen.bootstrap, sp.plan.sweep.seed)
    return {"screen": table, "screen_ranking": ranking(c, design, targets), "screen_design": design_frame(sp.rows)}


def _plain(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


def best_sweep(sweep_file: Path, sweep: Sweep, settings: dict[str, Any]) -> dict[str, Any]:
    """The sweep file's data with the best set's settings as its base and no screen block, validated."""
    data = read_sweep_file(sweep_file)
    data.pop("screen", None)
    data["name"] = f"{sweep.name}_best"
    data["description"] = f"the best parameter set of the screen {sweep.name} (campaign screen)"
    for key, value in settings.items():
        section, _, field = key.partition(".")
        data[section] = {**(data.get(section) or {}), field: _plain(value)}
    parse_sweep(data, BEST)
    return data


def write_screen(sp: ScreenPlan, ws: Workspace, sweep_file: Path) -> dict[str, Any]:
    """Every screen output from what has finished; returns the tables and the paths written."""
    runs = read_table(ws.tables_dir, "runs")
    if runs is None or runs.empty:
        raise ValueError(f"{ws.tables_dir}: no finished impacts to screen")
    out = results(sp, runs)
    with ws.lock(), table_generation(ws.tables_dir, TABLES, by="screen") as tables:
        for name, frame in out.items():
            write_frame(frame, tables, name)
    figure = screen_figure(out["screen"], ws.figures_dir / "screen.png")
    best = out["screen_ranking"].iloc[0]
    settings = sp.rows[int(best.row)].settings
    data = best_sweep(sweep_file, sp.plan.sweep, settings)
    header = (f"# written by campaign screen: parameter set {int(best.row)} of {len(sp.rows)}, weighted distance "
              f"{best.distance:.3g} from the targets (tables/screen_ranking.csv)\n")
    atomic_write_text(ws.root / BEST, header + yaml.safe_dump(data, sort_keys=False))
    return {**out, "figure": figure, "best": ws.root / BEST, "best_row": int(best.row)}
