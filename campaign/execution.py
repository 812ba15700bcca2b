"""How a run is executed: prepare its folder, render its deck, launch LIGGGHTS, check, analyse, record.

A run is prepared from scratch in its own folder (an unfinished one is emptied first), so running a
campaign again finishes what did not finish and touches nothing that did. What a run is (its id, its
needs, its folder) is campaign/runs.py; this module is the only one that puts the renderer, the binary
and the analysis together, so planning never loads them.
"""

from __future__ import annotations

import os
import platform
import re
import sys
import time
import traceback
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from analysis.datafile import read_data_file
from analysis.files import (
    BED_DATA,
    BED_RESTART,
    DUMP_FULL,
    LOG,
    SPLASH,
    STATEPOINT,
    atomic_write_json,
    atomic_write_text,
)
from analysis.health import impact_problem, read_full_dump
from analysis.logfile import run_cost
from analysis.packing import bed_file_packing
from analysis.splash import analyse_impact

from . import __version__, physics
from .bedgen import loose_packing, write_data_file
from .binary import liggghts_path, version_banner
from .checksums import file_record, fingerprint
from .deposit import deposit
from .derive import derive_numerics, sleep_settings
from .jobtag import slurm_task
from .process import run_liggghts
from .provenance import gathered
from .render import bed_context, impact_context, render, template_hash
from .settings import PointLike, as_point
from .workspace import DONE, FAILED, RUNNING, Workspace, reset_run_dir

if TYPE_CHECKING:
    from .runs import BedRun, ImpactRun, Run


def now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def execute(ws: Workspace, run: Run) -> dict[str, Any]:
    """Run one bed or impact in its folder; returns its final status (also written to status.json)."""
    return _EXECUTE[run.kind](ws, run)


def execute_bed(ws: Workspace, bed: BedRun) -> dict[str, Any]:
    """The bed from the workspace's bed store if it holds it whole, else settled here and published
    there (campaign/bedstore.py), under the store's lock of this bed id."""
    store = ws.bed_store
    if store is None:
        return settle_bed(ws, bed)
    with store.claim(bed.id):
        if (taken := store.take(ws, bed)) is not None:
            return taken
        status = settle_bed(ws, bed)
        if status.get("state") == DONE:
            store.publish(bed, bed.folder(ws))
        return status


def settle_bed(ws: Workspace, bed: BedRun) -> dict[str, Any]:
    """Settle the bed (or relax it from its parent) and record its packing."""
    run_dir = bed.folder(ws)
    attempt = ws.reset(run_dir) + 1
    _bed_inputs(ws, bed, run_dir)
    num = derive_numerics(bed.settings, relaxed=bed.parent is not None)
    ctx = bed_context(**bed.deck_inputs(), num=num)
    atomic_write_text(run_dir / bed.deck, render(bed.template, ctx))
    atomic_write_json(run_dir / STATEPOINT, {
        "kind": bed.kind, "id": bed.id, "identity": bed.identity(), "bed_index": bed.index,
        "seed": bed.seed, "point": bed.point, "parent_bed_id": bed.parent.id if bed.parent else None,
        "numerics": num.as_record(), "shortcuts": shortcuts_record(bed.settings, num),
        "capillary": ctx["capillary"], "settle": ctx["settle"], **provenance()})
    result, status = launch(ws, run_dir, bed.deck, attempt)
    if result.returncode != 0 or result.error is not None:
        status.update(state=FAILED, reason=result.failure_reason, error=result.error)
    elif (missing := bed_outputs_problem(bed, run_dir)) is not None:
        status.update(state=FAILED, reason="missing_output", error=missing)
    else:
        status.update(state=DONE, outputs=fingerprint(run_dir, bed.outputs), **_packing(bed, run_dir))
    finish(ws, run_dir, status)
    return status


def bed_outputs_problem(bed: BedRun, run_dir: Path) -> str | None:
    """A bed is done only with both files whole: bed.data holding every grain, and bed.restart read
    back by LIGGGHTS (the deck prints how many atoms it found in it)."""
    n = bed.settings.grains.count
    if not (run_dir / BED_DATA).exists() or not (run_dir / BED_RESTART).exists():
        return "bed.data or bed.restart was not written"
    try:
        atoms = len(read_data_file(run_dir / BED_DATA).atoms)
    except (OSError, ValueError) as exc:
        return f"bed.data cannot be read ({exc})"
    read_back = re.search(r"^CAMPAIGN_RESTART_ATOMS (\d+)", (run_dir / LOG).read_text(errors="replace"), re.M)
    if atoms != n or read_back is None or int(read_back.group(1)) != n:
        return (f"bed.data holds {atoms} grains and bed.restart read back "
                f"{read_back.group(1) if read_back else 'nothing'}, of {n}")
    return None


def _bed_inputs(ws: Workspace, bed: BedRun, run_dir: Path) -> None:
    """A relaxed bed reads its parent's grains; a dropped one its seeded loose packing; a deposited one
    its seeded deposition (campaign/deposit.py)."""
    point = bed.settings
    g, b = point.grains, point.bed
    if bed.parent is not None:
        link(run_dir, ws.bed_dir(bed.parent.id) / BED_DATA, "parent.data")
        return
    sizes = (bed.seed, g.count, g.diameter_mean_m, g.diameter_std_m, g.truncation_sigma, b.length_diameters)
    if b.preparation == "deposit":
        packing = deposit(*sizes, version=b.loose_packing_version)
    else:
        packing = loose_packing(*sizes, b.drop_height_diameters, version=b.loose_packing_version)
    write_data_file(run_dir / "grains.data", packing, g.density_kg_m3, point.shortcuts.geometry)


def _packing(bed: BedRun, run_dir: Path) -> dict[str, Any]:
    point = bed.settings
    dmean = point.grains.diameter_mean_m
    return bed_file_packing(run_dir / BED_DATA, point.shortcuts.geometry, dmean, point.bed.length_diameters * dmean)


def execute_impact(ws: Workspace, run: ImpactRun) -> dict[str, Any]:
    """Run the impact on its bed, check it did not blow up, analyse it."""
    run_dir = run.folder(ws)
    attempt = ws.reset(run_dir) + 1
    for name in (BED_DATA, BED_RESTART):
        link(run_dir, ws.bed_dir(run.bed.id) / name, name)
    num = derive_numerics(run.settings)
    ctx = impact_context(**run.deck_inputs(), num=num)
    atomic_write_text(run_dir / run.deck, render(run.template, ctx))
    atomic_write_json(run_dir / STATEPOINT, {
        "kind": run.kind, "id": run.id, "identity": run.identity(), "case_id": run.case_id,
        "repeat": run.repeat, "bed_id": run.bed.id, "bed_index": run.bed.index, "seed": run.seed,
        "point": run.point, "numerics": num.as_record(), "shortcuts": shortcuts_record(run.settings, num),
        "capillary": ctx["capillary"], "derived": ctx["derived"], "incident": ctx["incident"],
        "n_bed_grains": ctx["n_grains"], **provenance()})
    result, status = launch(ws, run_dir, run.deck, attempt)
    if result.returncode != 0 or result.error is not None:
        status.update(state=FAILED, reason=result.failure_reason, error=result.error)
    elif (problem := _impact_problem(run, run_dir, ctx, status.get("cost") or {},
                                     frames := read_full_dump(run_dir / DUMP_FULL))) is not None:
        status.update(state=FAILED, reason=problem[0], error=problem[1])
    else:
        status.update(_analyse(run, run_dir, frames))
    finish(ws, run_dir, status)
    return status


def _impact_problem(run: ImpactRun, run_dir: Path, ctx: dict[str, Any], cost: dict[str, Any],
                    frames: list | None) -> tuple[str, str] | None:
    """A finished impact that blew up (analysis/health.py), or None; `cost` is the log's (RunCost),
    whose kept count is the bed grains the run started with when the frozen shell deleted some;
    `frames` the full dump, read once for the checks and the analysis (None: unreadable)."""
    g, inc, geometry = run.settings.grains, ctx["incident"], run.settings.shortcuts.geometry
    mass = physics.grain_mass_kg(inc["diameter_m"], inc["density_kg_m3"], geometry)
    budget = 0.5 * mass * inc["speed_m_s"] ** 2 + mass * physics.G_M_S2 * inc["height_m"]
    kept = cost.get("bed_grains_kept") or g.count
    return impact_problem(run_dir / DUMP_FULL, kept + 1, ctx["derived"]["dump_last_steps"], budget,
                          g.diameter_mean_m, geometry, snaps=frames)


def _analyse(run: ImpactRun, run_dir: Path, frames: list | None) -> dict[str, Any]:
    try:
        atomic_write_json(run_dir / SPLASH, analyse_impact(run_dir, full=frames))
        return {"state": DONE, "outputs": fingerprint(run_dir, run.outputs), "splash": file_record(run_dir / SPLASH)}
    except Exception as exc:  # the analysis of one run must not stop the campaign
        return {"state": FAILED, "reason": "analysis_failed", "traceback": traceback.format_exc(),
                "error": f"analysis failed: {type(exc).__name__}: {exc}"}


_EXECUTE = {"bed": execute_bed, "impact": execute_impact}


def provenance() -> dict[str, Any]:
    """What made the run: the binary and its banner, the tool, the templates, the host; the tool's commit,
    its dependencies' versions and the binary's checksum and package version (campaign/provenance.py)."""
    binary = liggghts_path()
    return {"binary": binary, "binary_version": version_banner(binary), "campaign_version": __version__,
            "python": sys.version.split()[0], "host": platform.node(), "template_hash": template_hash(),
            **gathered(binary)}


def shortcuts_record(point: PointLike, num: Any) -> dict[str, Any]:
    """The modelling shortcuts in force, named, so every table row says what it stands on."""
    point = as_point(point)
    sc = point.shortcuts
    return {"geometry": sc.geometry, "frozen_depth_diameters": sc.frozen_depth_diameters,
            "frozen_distance_diameters": sc.frozen_distance_diameters,
            "frozen_shell_diameters": sc.frozen_shell_diameters,
            "flight": sc.flight,
            **sleep_settings(point),
            "sleep_again_every_s": sc.sleep_again_every_s,
            "bury_sleepers_diameters": sc.bury_sleepers_diameters,
            "settle_youngs_modulus_pa": point.bed.settle_youngs_modulus_pa,
            "settle_characteristic_velocity_m_s": point.bed.settle_characteristic_velocity_m_s,
            "cooling_drag": point.bed.cooling_drag,
            "stiffness_policy": point.numerics.stiffness_policy,
            "simulated_youngs_modulus_pa": num.youngs_modulus_pa,
            "physical_youngs_modulus_pa": point.material.youngs_modulus_pa}


def link(run_dir: Path, target: Path, name: str) -> None:
    """A relative link in the run folder, so the deck names only fixed file names. It is made between
    the real folders: a link computed on the path as written would miss when impacts/ or beds/ is itself
    a link to other storage (".." climbs the real tree)."""
    os.symlink(os.path.relpath(os.path.realpath(target), os.path.realpath(run_dir)), run_dir / name)


def launch(ws: Workspace, run_dir: Path, deck: str, attempt: int) -> tuple[Any, dict[str, Any]]:
    """Mark the run running, run its deck, and start its final status from the process result.

    `tool_time_s` starts as the wall time the tool spent preparing the run (since `ws.reset`); `finish`
    adds what the checks and the analysis take after LIGGGHTS, so a campaign can say how much of its wall
    time is its own work.
    """
    prepared = time.monotonic() - ws.reset_at.pop(run_dir, time.monotonic())
    task = slurm_task()  # a SLURM array task's ids: `campaign status` asks SLURM whether it still runs
    ws.set_status(run_dir, state=RUNNING, attempt=attempt, started=now(), pid=os.getpid(), host=platform.node(),
                  **task)
    result = run_liggghts(run_dir, deck)
    cost = run_cost(run_dir / LOG)
    return result, {"attempt": attempt, "finished": now(), "host": platform.node(), "boot_id": boot_id(), **task,
                    "wall_time_s": result.wall_time_s,
                    "tool_time_s": prepared, "_after_liggghts": time.monotonic(),
                    "cpu_time_s": result.cpu_time_s, "peak_memory_mb": result.peak_memory_mb,
                    "returncode": result.returncode, **({"cost": cost.as_record()} if cost else {})}


def boot_id() -> str | None:
    """This machine since its last boot (the kernel's boot id): two runs' CPU seconds are a fair ratio
    only when they ran on one machine, and hosts of cloud VMs share names ("vm")."""
    try:
        return Path("/proc/sys/kernel/random/boot_id").read_text().strip() or None
    except OSError:
        return None


def finish(ws: Workspace, run_dir: Path, status: dict[str, Any]) -> None:
    """Add the tool's own time after LIGGGHTS (checks, analysis) and write the final status."""
    status["tool_time_s"] += time.monotonic() - status.pop("_after_liggghts")
    ws.set_status(run_dir, **status)


def fail_unrun(run_dir: Path, error: str) -> None:
    """Mark a run that cannot start because what it needs failed (`error` says what); the next
    campaign tries it again."""
    attempt = reset_run_dir(run_dir) + 1
    Workspace.set_status(run_dir, state=FAILED, reason="dependency_failed", attempt=attempt, finished=now(),
                         error=error)


def fail_preparation(ws: Workspace, run_dir: Path, exc: BaseException, reason: str = "preparation_failed",
                     error: str | None = None) -> dict[str, Any]:
    """Mark a run whose preparation (or the process around LIGGGHTS) raised; returns its status."""
    status = {**ws.status(run_dir), "state": FAILED, "reason": reason, "finished": now(),
              "error": error or f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
    status.pop("pid", None)
    ws.set_status(run_dir, **status)
    return status
