"""What each `campaign` subcommand does, as library calls the CLI dispatches to.

Each `cmd_*` takes the validated plan, the workspace folder and the parsed arguments, and returns the
exit code; problems are raised as campaign.errors exceptions, which the CLI reports in one place.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import shlex
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.claims import claims_table, claims_text
from analysis.experiments import experiments_table, experiments_text
from analysis.files import HISTORY, HISTORY_COLUMNS, SPLASH, STATEPOINT, SWEEP
from analysis.tables import write_frame, write_tables
from analysis.transport import write_splash_functions

from .adaptive import load_state, rule_of, status_lines
from .bedstore import FROM_STORE
from .binary import liggghts_path
from .checksums import file_record
from .errors import EXIT_OK, EXIT_RUN_FAILED, BinaryMissing, UsageError, WorkspaceBusy
from .executors.base import CampaignOutcome, Executor, preflight
from .integrity import damage, is_done, planned_record, splash_problem, tableable
from .plan import Plan, points_in
from .render import require_templates, template_hash
from .tableset import CAMPAIGN_TABLES, STUDY_TABLES, table_generation
from .texts import plan_frame, splash_functions_text, summary_text
from .workspace import DONE, FAILED, Workspace, atomic_write_json, atomic_write_text, read_json


def cmd_plan(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    frame = plan_frame(plan, every=args.format == "csv")
    if args.format == "csv":
        frame.to_csv(sys.stdout, index=False)
    else:
        print(f"{len(plan.impacts)} impacts on {len(plan.beds)} beds; axes: "
              + (", ".join(f"{k} ({len(v)})" for k, v in plan.axes.items()) or "none"))
        print(frame.to_string(index=False))
    return EXIT_OK


def cmd_find(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    """The folders of the impacts whose settings match every --where, finished or not, with their state."""
    from .find import KEYS, parse_where, select, settings_frame

    frame = settings_frame(plan)
    where = parse_where(args.where or [], [*KEYS, *(c for c in frame.columns if "." in c)])
    ws = Workspace(root)
    found = select(frame, where)
    for run_id in found.run_id:
        folder = ws.impact_dir(run_id)
        print(f"{ws.status(folder).get('state', 'pending'):8s} {folder}")
    print(f"{len(found)} of {len(frame)} impacts match", file=sys.stderr)
    return EXIT_OK


def cmd_validate(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    from .contact_law import spring_text
    from .derive import derive_numerics

    print(f"{args.sweep}: valid; {len(plan.impacts)} impacts on {len(plan.beds)} beds")
    for text in dict.fromkeys(spring_text(derive_numerics(run.point)) for run in plan.impacts):
        print(f"  {text}")
    return EXIT_OK


@dataclass
class Tables:
    """One generation of a workspace's tables, and the finished runs it had to leave out, with why."""

    frames: dict[str, pd.DataFrame]
    left_out: dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> pd.DataFrame:
        return self.frames[name]

    def say_left_out(self) -> None:
        """On stderr: every finished run the tables do not hold, with the reason."""
        if not self.left_out:
            return
        print(f"campaign: {len(self.left_out)} finished run(s) are left out of the tables:", file=sys.stderr)
        for run_id, why in list(self.left_out.items())[:10]:
            print(f"  {run_id}: {why}", file=sys.stderr)
        if len(self.left_out) > 10:
            print(f"  ... and {len(self.left_out) - 10} more (`campaign status` lists them)", file=sys.stderr)
        print("campaign: the next `campaign run` makes a damaged run again; a run whose splash.json alone is "
              "in doubt is analysed again by `campaign report` (without --tables-only)", file=sys.stderr)


def build_tables(plan: Plan, ws: Workspace, out: Path) -> Tables:
    """The tables, into `out`, from the finished runs that can be trusted (campaign/integrity.py), each
    row with its settings from the plan's run of its id; the others are listed as left out."""
    impacts, left_out = tableable(ws, plan.impacts)
    beds, beds_left_out = tableable(ws, plan.beds)
    frames = write_tables([r.folder(ws) for r in impacts], out, [b.folder(ws) for b in beds],
                          planned={r.folder(ws): planned_record(r) for r in impacts})
    return Tables(frames, {**left_out, **{f"bed {k}": v for k, v in beds_left_out.items()}})


def executor_for(args: argparse.Namespace, tables_command: str = "report") -> Executor:
    """The executor the command line asks for (executors/registry.py); `tables_command` is what builds
    the tables once a scheduler's jobs are done (printed as the next step)."""
    from .executors.registry import executor_for as registered

    if args.jobs < 1:
        raise UsageError("-j/--jobs must be at least 1")
    return registered(args, args.sweep, tables_command)


def _store_workspace(root: Path, args: argparse.Namespace) -> Workspace:
    """The workspace with the bed store the command line (or CAMPAIGN_BED_STORE) names: a command that
    runs beds takes them from it and publishes them into it (campaign/bedstore.py)."""
    from .bedstore import resolve_store

    return Workspace(root, bed_store=resolve_store(getattr(args, "bed_store", None)))


def cmd_run(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    ws = _store_workspace(root, args)
    executor = executor_for(args)
    require_templates()
    if args.dry_run:
        return _dry_run(plan, ws)
    rule = rule_of(plan.sweep)
    if rule is not None:  # rounds of impact points until each case stopped (campaign/adaptive_run.py)
        from .adaptive_run import run_rounds

        return run_rounds(plan.sweep, ws, rule, lambda p: _run_plan(p, ws, executor, args))
    return _run_plan(plan, ws, executor, args)


def _run_plan(plan: Plan, ws: Workspace, executor: Executor, args: argparse.Namespace) -> int:
    """One plan run by the executor, then its tables (in process, or once a scheduler's jobs are done)."""
    if executor.in_process:
        liggghts_path()
        return _run_here(plan, ws, executor, args)
    outcome = executor.run(plan, ws)
    if not outcome.finished:
        return EXIT_OK
    with ws.lock():
        tables = _tables_after(plan, ws)
    print(summary_text(tables["summary"]))
    print(f"\ntables: {ws.tables_dir}/ (runs.csv, runs.parquet, ejecta.csv, summary.csv)")
    return _outcome_code(outcome, args, tables)


def _run_here(plan: Plan, ws: Workspace, executor: Executor, args: argparse.Namespace) -> int:
    """Run under the workspace lock, then the tables; say how much of the wall time was the tool's own."""
    started, started_utc = time.monotonic(), time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    with ws.lock():
        atomic_write_json(ws.root / SWEEP, plan.sweep.model_dump())
        try:
            outcome = executor.run(plan, ws)
        except BaseException:  # interrupted or killed by a signal: the wall time spent is still spent
            _append_history(ws, {"started_utc": started_utc,
                                 "wall_s": round(time.monotonic() - started + plan.planning_s, 2),
                                 "jobs": getattr(args, "jobs", None), "host": platform.node(),
                                 "ended": "interrupted"})
            raise
        finishing = time.monotonic()
        tables = _tables_after(plan, ws)
        own = plan.planning_s + outcome.tool_time_s + time.monotonic() - finishing
        wall = time.monotonic() - started + plan.planning_s
        _append_history(ws, {"started_utc": started_utc, "wall_s": round(wall, 2), "tool_s": round(own, 2),
                             "impacts_done": outcome.impacts_done, "impacts_failed": len(outcome.impacts_failed),
                             "beds_failed": len(outcome.beds_failed), "jobs": getattr(args, "jobs", None),
                             "host": platform.node(), "ended": "finished", "beds_settled": outcome.beds_settled,
                             "beds_from_store": outcome.beds_from_store})
    print(summary_text(tables["summary"]))
    print(f"\ncampaign wall time {wall:.1f} s; the tool's own work (planning, rendering, checks, parsing, "
          f"tables) {own:.1f} s = {100 * own / max(wall, 1e-9):.1f}% of it")
    print(f"\ntables: {ws.tables_dir}/ (runs.csv, runs.parquet, ejecta.csv, summary.csv)")
    print(f"runs:   {ws.root}/beds/<bed_id>/, {ws.impact_dir('<run_id>')}/")
    return _outcome_code(outcome, args, tables)


def _append_history(ws: Workspace, row: dict) -> None:
    """One line per local campaign run, appended: how long the campaign took here is a record, not
    a number remembered from a terminal (docs/reproduction.md quotes it)."""
    path = ws.root / HISTORY
    try:
        try:
            old = pd.read_csv(path) if path.exists() else None
        except ValueError:  # empty or damaged: kept beside as history.csv.damaged, a new file started
            path.replace(path.with_name(HISTORY + ".damaged"))
            old = None
        if old is not None:
            if set(row) - set(old.columns):  # a newer column: rewrite the file with it, old rows left empty
                atomic_write_text(path, pd.concat([old, pd.DataFrame([row])], ignore_index=True).to_csv(index=False))
                return
            pd.DataFrame([row]).reindex(columns=old.columns).to_csv(path, mode="a", header=False, index=False)
        else:
            pd.DataFrame([row], columns=HISTORY_COLUMNS).to_csv(path, index=False)
    except OSError as exc:
        print(f"campaign: could not append to {path} ({exc.strerror})", file=sys.stderr)


def _tables_after(plan: Plan, ws: Workspace, by: str = "run", also: Callable[[Path], None] | None = None,
                  replaces: tuple[str, ...] = CAMPAIGN_TABLES) -> Tables:
    """Re-analyse what needs it (one table, one set of definitions), then one generation of tables;
    `also` writes more tables into the same generation (a convergence study's)."""
    for line in reanalyse(plan, ws, only_changed=True):
        print(f"campaign: could not re-analyse {line}", file=sys.stderr)
    with table_generation(ws.tables_dir, replaces, by=by) as out:
        tables = build_tables(plan, ws, out)
        if also is not None:
            also(out)
    tables.say_left_out()
    return tables


def _outcome_code(outcome: CampaignOutcome, args: argparse.Namespace, tables: Tables) -> int:
    if outcome.ok and not tables.left_out:
        return EXIT_OK
    if not outcome.ok:
        print(f"campaign: {len(outcome.beds_failed)} bed(s) and {len(outcome.impacts_failed)} impact(s) "
              f"failed; `campaign status {args.sweep}{_workspace_flag(args)}` lists them with LIGGGHTS's error",
              file=sys.stderr)
    return EXIT_RUN_FAILED


def _workspace_flag(args: argparse.Namespace) -> str:
    return f" --workspace {args.workspace}" if args.workspace else ""


def _say_imported(imported: pd.DataFrame, ours: set[str], files: list[str]) -> None:
    """How many imported rows the study uses, and how many were analysed by other analysis code than
    today's (their dumps stayed behind, so they cannot be analysed again here)."""
    from analysis.version import analysis_code_hash

    used = imported[imported.run_id.isin(ours)]
    print(f"convergence study: {len(used)} finished impacts imported from {', '.join(files)} "
          f"({len(imported) - len(used)} not in this study, ignored; where this workspace finished the "
          "same run, its own wins)", file=sys.stderr)
    if "analysis_code" in used:
        older = int((used.analysis_code != analysis_code_hash()).sum())
        if older:
            print(f"convergence study: {older} of them were analysed by another version of analysis/ than "
                  "this one (their analysis_code differs; their dumps are not here to analyse again)",
                  file=sys.stderr)


def cmd_converge(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    """Every rung's runs (resumable, as `campaign run`), then tables/convergence.* and the figure."""
    from .archive import read_imports, without_imported
    from .converge import make_study, split_rung_patterns, write_convergence

    again = "converge --no-run" + "".join(f" --import {shlex.quote(str(f))}" for f in args.imports or [])
    executor = executor_for(args, tables_command=again)  # the command line first: nothing is read yet
    if plan.sweep.convergence is None:
        raise UsageError(f"{args.sweep} has no convergence: block (a faithful rung and the rungs to compare)")
    study = make_study(plan.sweep)
    merged = study.merged_plan()
    preflight(merged)
    selected = study.selected(split_rung_patterns(args.rungs)) if args.rungs else study
    names = [r.name for r in study.rungs]
    if not selected.rungs:
        raise UsageError(f"--rungs {args.rungs} matches no rung (rungs: {', '.join(names)})")
    if args.reference is not None:
        if args.reference not in names:
            raise UsageError(f"--reference {args.reference} is not a rung (rungs: {', '.join(names)})")
        study = dataclasses.replace(study, faithful=args.reference)
    imported = read_imports(args.imports or [], merged)
    if args.imports:
        _say_imported(imported, {r.id for r in merged.impacts}, args.imports)
    ws = _store_workspace(root, args)
    outcome = CampaignOutcome()
    if not args.no_run:
        require_templates()
    todo = without_imported(selected.merged_plan(), set(imported.run_id))
    if not args.no_run:
        print(f"convergence study: running {len(selected.rungs)} of {len(study.rungs)} rungs, "
              f"{len(todo.impacts)} impacts on {len(todo.beds)} beds", file=sys.stderr)
    if not args.no_run and not executor.in_process:
        outcome = executor.run(todo, ws)  # the arrays take the workspace's lock themselves
        if not outcome.finished:
            return EXIT_OK
    with ws.lock():
        if not args.no_run and executor.in_process:
            liggghts_path()
            atomic_write_json(root / SWEEP, plan.sweep.model_dump())
            outcome = executor.run(todo, ws)
        result: dict = {}
        tables = _tables_after(merged, ws, by="converge", replaces=CAMPAIGN_TABLES + STUDY_TABLES,
                               also=lambda out: result.update(write_convergence(study, ws, imported, out)))
    print(result["markdown"])
    print("beds (packing and preparation cost, paired by seed and moisture):\n" + result["beds_markdown"])
    print(f"tables: {ws.tables_dir}/convergence.csv, .parquet, .md, convergence_summary.md (the short one), "
          "convergence_beds.*, convergence_runs.*"
          + (f"; figure: {result['figure']}" if result["figure"] else ""))
    return EXIT_OK if outcome.ok and not tables.left_out else EXIT_RUN_FAILED


def cmd_screen(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    """The screen's design rows as one campaign (resumable, as `campaign run`), then tables/screen.csv,
    tables/screen_ranking.csv, figures/screen.png and screen_best.yaml (campaign/screen_run.py)."""
    from .screen import screen_plan
    from .screen_run import write_screen

    if plan.sweep.screen is None:
        raise UsageError(f"{args.sweep} has no screen: block (the parameters to screen and their ranges)")
    sp = screen_plan(plan.sweep)
    ws = _store_workspace(root, args)
    executor = executor_for(args, tables_command="screen --no-run")
    print(f"screen: {len(sp.rows)} parameter sets, {len(sp.plan.impacts)} impacts on {len(sp.plan.beds)} beds",
          file=sys.stderr)
    if args.no_run:  # the tables from what has finished (after a scheduler's jobs, or an interrupted screen)
        with ws.lock():
            tables = _tables_after(sp.plan, ws, by="screen")
        code = EXIT_OK if not tables.left_out else EXIT_RUN_FAILED
    else:
        require_templates()
        code = _run_plan(sp.plan, ws, executor, args)
        if not all(is_done(ws, i) for i in sp.plan.impacts) and not executor.in_process:
            return code
    try:
        out = write_screen(sp, ws, Path(args.sweep))
    except ValueError as exc:
        print(f"campaign: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    print(out["screen_ranking"].head(5).to_string(index=False))
    print(f"\ntables: {ws.tables_dir}/screen.csv, screen_ranking.csv, screen_design.csv; figure: {out['figure']}; "
          f"best set: {out['best']} (parameter set {out['best_row']})")
    return code


def cmd_calibrate(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    """The screen's calibration rounds (campaign/calibrate.py), each run as a campaign (resumable), then
    tables/calibration.csv, tables/calibration_posterior.csv, figures/calibration.png, calibration_best.yaml."""
    from analysis.tables import read_table

    from .calibrate import calibration_plan, evaluate, round_units, write_calibration

    sweep = plan.sweep
    if sweep.screen is None or sweep.screen.calibrate is None:
        raise UsageError(f"{args.sweep} has no screen.calibrate: block (the screened ranges to calibrate)")
    if args.workspace is None:  # its own workspace: the screen's tables/runs stay the screen's
        root = root.with_name(f"{root.name}_calibration")
    ws = _store_workspace(root, args)
    executor = executor_for(args, tables_command="calibrate --no-run")
    cal = sweep.screen.calibrate
    units: list = []
    code, evaluated, cp = EXIT_OK, None, None
    for r in range(cal.rounds):
        units.append(round_units(sweep, r, evaluated))
        cp = calibration_plan(sweep, units)
        print(f"calibrate: round {r + 1} of {cal.rounds}: {len(units[-1])} new parameter sets; "
              f"{len(cp.plan.impacts)} impacts on {len(cp.plan.beds)} beds in all", file=sys.stderr)
        if args.no_run:
            with ws.lock():
                _tables_after(cp.plan, ws, by="calibrate")
        else:
            require_templates()
            code = max(code, _run_plan(cp.plan, ws, executor, args))
            if not all(is_done(ws, i) for i in cp.plan.impacts) and not executor.in_process:
                return code  # a scheduler's jobs: run the command again when they are done
        runs = read_table(ws.tables_dir, "runs")
        evaluated = evaluate(sweep, cp.membership, runs if runs is not None else pd.DataFrame(), len(cp.rows),
                             cp.unit, sweep.screen.bootstrap)
        if not any(np.isfinite(v).sum() >= 2 for v in evaluated.values.values()):
            print(f"campaign: round {r + 1}: fewer than 2 parameter sets with a value; the calibration stops",
                  file=sys.stderr)
            return EXIT_RUN_FAILED
    out = write_calibration(sweep, cp, evaluated, ws, Path(args.sweep))
    print(out["posterior"].drop(columns=["source"]).to_string(index=False))
    print("\nemulated targets at the MAP:\n" + out["predicted"].to_string(index=False))
    print(f"\ntables: {ws.tables_dir}/calibration.csv, calibration_posterior.csv; figure: {out['figure']}; "
          f"the MAP set: {out['best']}")
    return code


def cmd_run_one(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    from .converge import runnable_plan
    from .executors.run_one import run_several

    require_templates()
    return run_several(runnable_plan(plan.sweep, points_in(plan)), _store_workspace(root, args), bed_ids=args.bed,
                       impact_ids=args.impact)


def _dry_run(plan: Plan, ws: Workspace) -> int:
    from .contact_law import spring_text
    from .derive import derive_numerics
    from .render import bed_context, impact_context, render

    todo_beds = [b for b in plan.beds if not is_done(ws, b)]
    todo_impacts = [r for r in plan.impacts if not is_done(ws, r)]
    try:
        binary = liggghts_path()
        print(f"LIGGGHTS: {binary}")
    except BinaryMissing as exc:
        print(f"LIGGGHTS: {exc.messages[0]} (a real run would stop here, before anything ran)")
    for bed in plan.beds:
        render("bed.in.j2", bed_context(**bed.deck_inputs()))  # proves every deck renders
    for run in plan.impacts:
        render("impact.in.j2", impact_context(**run.deck_inputs()))
    num = derive_numerics(plan.impacts[0].point)
    print(f"dry run: would settle {len(todo_beds)} of {len(plan.beds)} beds and run "
          f"{len(todo_impacts)} of {len(plan.impacts)} impacts in {ws.root}")
    print(f"first point: E_sim {num.youngs_modulus_pa:.3g} Pa, dt {num.timestep_s:.3g} s "
          f"({num.timestep_fraction:g} t_c), largest overlap {num.max_overlap_fraction:.3g} <d>")
    print(f"first point: {spring_text(num)}")
    return EXIT_OK


DAMAGED = "damaged"
"""Shown for a run whose status says done while its outputs changed since (cut, deleted): it runs again."""

STALE = "stale"
"""Shown for a run whose status says running while the process that ran it is gone (killed)."""


def shown_state(status: dict) -> str:
    """The state as status.json says, except running without its process on this machine: stale."""
    state = status.get("state", "pending")
    if state == "running" and status.get("host") == platform.node() and status.get("pid"):
        try:
            os.kill(int(status["pid"]), 0)
        except ProcessLookupError:
            return STALE
        except PermissionError:
            pass
    return state


LOST = "lost"
"""Shown for a run whose status says running while SLURM says its task has ended or knows it no more
(killed without SIGTERM: out of memory, a node failure): it runs again."""


def status_frame(plan: Plan, ws: Workspace) -> pd.DataFrame:
    """One row per run of the plan: kind, id, state, failure reason and error, attempts, wall time, and
    for a run that says running in a SLURM task, what SLURM says of that task (`slurm`)."""
    rows, running = [], {}
    for run in [*plan.beds, *plan.impacts]:
        st = ws.status(run.folder(ws))
        broken = damage(ws, run) if st.get("state") == DONE else None
        state = DAMAGED if broken else shown_state(st)
        rows.append({"kind": run.kind, "id": run.id, "state": state,
                     "reason": st.get("reason", "") if state == FAILED else ("damaged" if broken else ""),
                     "attempt": st.get("attempt", 0), "wall_time_s": st.get("wall_time_s"),
                     "error": broken or st.get("error", ""), "slurm": "", "from_store": FROM_STORE in st,
                     "template_hash": (read_json(run.folder(ws) / STATEPOINT) or {}).get("template_hash")})
        if state == "running" and st.get("slurm_job"):
            running[len(rows) - 1] = (run, st["slurm_job"])
    _ask_slurm(rows, running, ws)
    return pd.DataFrame(rows)


def _ask_slurm(rows: list[dict], running: dict[int, tuple], ws: Workspace) -> None:
    """SLURM's word on the tasks of the rows that say running (executors/slurm_state.py): alive, it is
    shown with them; ended or not known, the row is lost, unless its folder has ended (or another task
    took the run up) meanwhile."""
    from .executors.slurm_state import slurm_states

    said = slurm_states([job for _, job in running.values()]) if running else None
    if not said:
        return
    for index, (run, job) in running.items():
        task = said[job]
        rows[index]["slurm"] = task.shown()
        now = ws.status(run.folder(ws))
        if not task.alive and now.get("state") == "running" and now.get("slurm_job") == job:
            rows[index].update(state=LOST, error=task.shown())


def cmd_status(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    from .converge import workspace_plan

    if not root.is_dir():
        raise UsageError(f"{root}: no workspace there (nothing of this sweep has run in it); `campaign run "
                         f"{args.sweep}` makes it, or give the --workspace a campaign ran in")
    ws = Workspace(root)
    plan = workspace_plan(plan)  # a study's runs are its rungs', not the sweep's own settings'
    frame = status_frame(plan, ws)
    print(f"workspace {root}" + (" (every rung of the convergence study)" if plan.sweep.convergence else "")
          + (" (every parameter set of the screen; `campaign screen` writes its tables)" if plan.sweep.screen else ""))
    print(frame.groupby(["kind", "state"]).size().unstack(fill_value=0).to_string())
    failed = frame[frame.state.isin([FAILED, DAMAGED])]
    for reason, group in failed.groupby("reason"):
        print(f"\nfailed: {reason or 'unrecorded reason'} ({len(group)})")
        for _, r in group.iterrows():
            print(f"  {r.kind} {r.id}: {r.error}")
    _say_slurm(frame)
    if (frame.state == STALE).any():
        print(f"\n{int((frame.state == STALE).sum())} run(s) say running but the process that ran them is gone "
              "(the campaign was killed): they are not done and the next `campaign run` runs them again")
    done = frame[frame.state == DONE]
    reread = [i for i in done[done.kind == "impact"].id if splash_problem(ws.impact_dir(i))]
    if reread:
        print(f"\n{len(reread)} finished impact(s) have no trustworthy {SPLASH} (missing, edited or never "
              "checksummed); `campaign report` analyses their checked dumps again")
    current = template_hash()
    stale = done[done.template_hash.notna() & (done.template_hash != current)]
    if len(stale):
        print(f"\n{len(stale)} finished run(s) were made with other templates than the current ones "
              f"({current}); their decks are in their folders")
    print(stored_beds_text(done))
    ran = done[~done.from_store]  # a bed taken from the store ran elsewhere: its wall time is not this one's
    if not ran.empty and ran.wall_time_s.notna().any():
        print("\nwall time per run (s): " + ", ".join(
            f"{k} mean {g.wall_time_s.mean():.1f}" for k, g in ran.groupby("kind")))
    if (rule := rule_of(plan.sweep)) is not None:
        print("\n" + "\n".join(status_lines(load_state(root, rule), rule)))
    return EXIT_OK if failed.empty else EXIT_RUN_FAILED


def _say_slurm(frame: pd.DataFrame) -> None:
    """The runs SLURM was asked about: those whose task runs, then those it says are dead."""
    alive = frame[(frame.state == "running") & (frame.slurm != "")]
    if len(alive):
        print(f"\nrunning in SLURM tasks ({len(alive)}):")
        for _, r in alive.head(20).iterrows():
            print(f"  {r.kind} {r.id}: {r.slurm}")
        if len(alive) > 20:
            print(f"  ... and {len(alive) - 20} more")
    lost = frame[frame.state == LOST]
    if len(lost):
        print(f"\nlost ({len(lost)}): the folder says running, but the SLURM task is gone (killed without SIGTERM: "
              "out of memory, a node failure)")
        for _, r in lost.iterrows():
            print(f"  {r.kind} {r.id}: {r.slurm}")


def stored_beds_text(done: pd.DataFrame) -> str:
    """Which finished beds came from the bed store (taken, not settled here), by id."""
    beds = done[done.kind == "bed"]
    taken = beds[beds.from_store]
    head = f"\nbeds from the bed store: {len(taken)} of {len(beds)} finished (settled here: {len(beds) - len(taken)})"
    return head + "".join(f"\n  bed {i}: from the store" for i in taken.id)


def reanalyse(plan: Plan, ws: Workspace, only_changed: bool = False) -> list[str]:
    """Re-read finished impacts' dumps under the sweep's current analysis definitions (all of them, or
    only those whose splash.json is missing, or was made with other definitions or analysis code)."""
    from analysis.splash import analyse_impact
    from analysis.version import analysis_code_hash

    problems = []
    for run in plan.impacts:
        run_dir = run.folder(ws)
        if not is_done(ws, run):
            continue
        made = read_json(run_dir / SPLASH) or {}
        analysis = run.settings.analysis.model_dump()
        if (only_changed and made.get("analysis") == analysis
                and made.get("analysis_code") == analysis_code_hash() and splash_problem(run_dir) is None):
            continue
        try:
            splash = analyse_impact(run_dir, analysis)
        except Exception as exc:  # a damaged run must not hide the others, nor stay with old numbers
            why = f"its re-analysis failed ({type(exc).__name__}: {exc}); the {SPLASH} it had is kept"
            Workspace.set_status(run_dir, **{**ws.status(run_dir), "damaged": why})
            problems.append(f"{run.id}: {type(exc).__name__}: {exc} (marked damaged, left out of the tables)")
            continue
        atomic_write_json(run_dir / SPLASH, splash)  # an OSError here (a full disk) keeps the old one
        Workspace.set_status(run_dir, **{**ws.status(run_dir), "splash": file_record(run_dir / SPLASH)})
    return problems


def cmd_report(plan: Plan, root: Path, args: argparse.Namespace) -> int:
    from .converge import workspace_plan

    plan = workspace_plan(plan)  # a study: every rung's impacts, as `campaign converge` tables them
    if args.case is not None and not any(args.case in (r.id, r.case_id) for r in plan.impacts):
        raise UsageError(f"--case {args.case}: no impact or case of this name in the sweep (`campaign plan "
                         f"{args.sweep}` lists run_id and case_id)")
    if not root.is_dir():  # a mistyped --workspace must not become a new, empty workspace with tables
        raise UsageError(f"{root}: no workspace there (nothing of this sweep has run in it); `campaign run "
                         f"{args.sweep}` makes it, or give the --workspace a campaign ran in")
    ws = Workspace(root)
    try:
        with ws.lock():
            return _report(plan, ws, args)
    except WorkspaceBusy as exc:
        raise WorkspaceBusy(f"{exc}; report when the campaign has finished") from None


def _report(plan: Plan, ws: Workspace, args: argparse.Namespace) -> int:
    if not args.tables_only:
        for line in reanalyse(plan, ws, only_changed=not args.reanalyse_all):
            print(f"campaign: could not re-analyse {line}", file=sys.stderr)
    with table_generation(ws.tables_dir, CAMPAIGN_TABLES, by="report") as out:
        tables = build_tables(plan, ws, out)
        n_done = len(tables["runs"])
        missing = len(plan.impacts) - n_done - len([k for k in tables.left_out if not k.startswith("bed ")])
        print(summary_text(tables["summary"]))
        print(f"\ntables:  {ws.tables_dir}/ from {n_done} finished impacts"
              + (f"; {missing} of {len(plan.impacts)} not finished yet" if missing else ""))
        paper = _paper_tables(plan, tables.frames)
        tested = paper["runs"]
        claims = claims_table(tested)
        write_frame(claims, out, "claims")
        print("\nthe paper's statements (tables/claims.csv):")
        print(claims_text(claims))
        experiments = experiments_table(tested)
        write_frame(experiments, out, "experiments")
        print("\nagainst experiments (tables/experiments.csv):")
        print(experiments_text(experiments))
        functions = write_splash_functions(tested, paper["ejecta"], out)
        if len(functions):
            print("\nsplash functions (tables/splash_functions.csv, .json):")
            print(splash_functions_text(functions))
    if n_done and not args.tables_only:
        _figures_and_page(ws, tables.frames, args)
    tables.say_left_out()
    return EXIT_RUN_FAILED if tables.left_out else EXIT_OK


def _paper_tables(plan: Plan, tables: dict[str, pd.DataFrame]) -> dict[str, pd.DataFrame]:
    """The tables the paper's statements, the experiments and the splash functions are made from: all
    of them, or a study's faithful rung alone (its other rungs repeat the same impacts under other
    numerics, which the claims would count as more repeats)."""
    from .converge import reference_impacts

    faithful = reference_impacts(plan.sweep)
    if faithful is None:
        return tables
    print(f"\na convergence study: the paper's statements, the experiments and the splash functions are "
          f"tested on its faithful rung '{plan.sweep.convergence.faithful}' alone; the tables and figures "
          "hold every rung", file=sys.stderr)
    return {name: frame[frame.run_id.isin(faithful)] if "run_id" in frame else frame
            for name, frame in tables.items()}


def _figures_and_page(ws: Workspace, tables: dict[str, pd.DataFrame], args: argparse.Namespace) -> None:
    """Figures and report.html; the runs shown are chosen once, by the figures (figures/figures.json)."""
    from analysis.figures import META_FILE
    from analysis.report import write_report
    from analysis.vtk_export import export_run_vtk

    page = write_report(ws.root, case_run_id=args.case, time_s=args.time)
    meta = read_json(ws.figures_dir / META_FILE) or {}
    figures = sorted(p.name for p in ws.figures_dir.glob("*.png"))
    print(f"figures: {ws.figures_dir}/ ({', '.join(figures)})")
    for panel in meta.get("panels", []):
        print(f"         Figures 4-6: run {panel.get('run_id')} (w = {panel.get('moisture')}) at "
              f"t = {1e3 * float(panel.get('time_s') or 0):.3g} ms")
    shown = (meta.get("run") or {}).get("run_id")
    if shown:
        print(f"vtk:     {export_run_vtk(ws.impact_dir(shown), ws.root / 'vtk' / shown)}")
    print(f"report:  {page}")
