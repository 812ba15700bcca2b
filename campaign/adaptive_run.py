"""`campaign run` on an adaptive sweep: run a round, judge it, plan the next, until every case stopped.

The loop is the same for every executor: a round whose runs are not all done (a scheduler's jobs still
queued, a run that failed) is not judged, and the command returns; the next `campaign run` finds the
round's runs done, judges it and goes on. A round is judged once: its looks are in adaptive.json, and
judging it again would spend alpha twice.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from analysis.tables import read_table, write_frame

from .adaptive import (
    TABLE,
    finished,
    judge_round,
    load_state,
    planned_points,
    save_state,
    state_table,
    status_lines,
)
from .errors import EXIT_OK, SpecError
from .executors.base import preflight
from .integrity import is_done
from .plan import Plan, make_plan
from .spec import AdaptiveRule, Sweep, adaptive_rule
from .tableset import table_generation
from .workspace import Workspace


def adaptive_plan(sweep: Sweep, ws: Workspace, rule: AdaptiveRule) -> Plan:
    """The plan of every point the rounds so far have asked for (what status and report must see)."""
    return make_plan(sweep, planned_points(_state(ws, rule), rule))


def sweep_plan(sweep: Sweep, root: Path) -> Plan:
    """The plan every command works on: the sweep's, with an adaptive sweep's rounds in workspace `root`."""
    rule = adaptive_rule(sweep.impact.repeats)
    return make_plan(sweep) if rule is None else adaptive_plan(sweep, Workspace(root), rule)


def _state(ws: Workspace, rule: AdaptiveRule):
    try:
        return load_state(ws.root, rule)
    except ValueError as exc:
        raise SpecError(str(exc)) from None


def _write_table(ws: Workspace, state, plan: Plan) -> None:
    keys = {i.case_id: {"incident_velocity": i.point["impact"]["incident_velocity_m_s"],
                        "moisture": i.point["liquid"]["moisture"]} for i in plan.impacts}
    frame = state_table(state, pd.DataFrame([{"case_id": k, **v} for k, v in keys.items()]))
    with ws.lock(), table_generation(ws.tables_dir, (TABLE,), by="adaptive") as out:
        write_frame(frame, out, TABLE)


def run_rounds(sweep: Sweep, ws: Workspace, rule: AdaptiveRule, run_plan: Callable[[Plan], int]) -> int:
    """Run and judge rounds until every case stopped or a round cannot be judged yet; the exit code of
    the last round's run."""
    state = _state(ws, rule)
    while True:
        plan = make_plan(sweep, planned_points(state, rule))
        preflight(plan)
        code = run_plan(plan)
        if finished(state, rule) or code != EXIT_OK or not all(is_done(ws, i) for i in plan.impacts):
            break
        runs = read_table(ws.tables_dir, "runs")
        planned = {i.id for i in plan.impacts}
        judge_round(state, rule, runs[runs.run_id.isin(planned)])
        save_state(ws.root, state)
        _write_table(ws, state, plan)
        print("\n".join(status_lines(state, rule)))
        if finished(state, rule):
            break
    return code
