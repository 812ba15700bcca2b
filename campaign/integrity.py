"""Whether a finished run can be trusted: its outputs as it left them, its statepoint the plan's run.

A run's status.json saying "done" is not enough for a table: a dump edited in place keeps its size, a
statepoint edited by hand moves its row to another case, a status.json written by hand claims outputs
that are gone. So a run records, when it finishes, the size and SHA-256 of every file it made (its
statepoint.json among them) and, for an impact, of its splash.json; and a done run counts only while

- its statepoint describes the plan's run of that id: the id its identity hashes to, its case id, repeat
  and bed, and every setting that defines the run (analysis definitions and the repeat count aside);
- every recorded output is there with its recorded size and checksum.

Anything else is *damaged*: `campaign status` shows why, `campaign report` leaves the run out (and exits
1 naming it), and the next `campaign run` makes it again. The tables take a run's settings from the plan,
never from the file (commands.build_tables), so no edit of a file can move a row to another case.

The checksums themselves are campaign/checksums.py's.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from analysis.files import DONE, SPLASH, STATEPOINT, read_json, read_status

from .checksums import file_problem
from .identity import identity, point_id
from .plan import run_defining

if TYPE_CHECKING:
    from .runs import Run
    from .workspace import Workspace

def _difference(recorded: Any, planned: Any, where: str) -> str | None:
    """The first setting where two normalised payloads differ, as 'where: X in the file, Y in the plan'."""
    if isinstance(recorded, dict) and isinstance(planned, dict):
        for key in sorted(set(recorded) | set(planned)):
            found = _difference(recorded.get(key), planned.get(key), f"{where}.{key}" if where else key)
            if found:
                return found
        return None
    if recorded != planned:
        return f"{where} is {recorded!r} in {STATEPOINT}, {planned!r} in the plan"
    return None


def expected_id(statepoint: dict[str, Any]) -> str | None:
    """The id a statepoint's identity payload hashes to (None when it has none, or a broken one)."""
    ident = statepoint.get("identity")
    try:
        if statepoint.get("kind") == "impact":
            return point_id({"case_id": point_id(ident["case"]), "repeat": ident["repeat"]})
        return point_id(ident)
    except (KeyError, TypeError):
        return None


def statepoint_problem(run: Run, statepoint: dict[str, Any] | None) -> str | None:
    """Why a statepoint does not describe the plan's run of its folder's id (None: it does)."""
    if statepoint is None:
        return f"{STATEPOINT} is missing or unreadable"
    if statepoint.get("kind") != run.kind or statepoint.get("id") != run.id:
        return (f"{STATEPOINT} is of {statepoint.get('kind')} {statepoint.get('id')}, not of {run.kind} {run.id} "
                "(copied or edited by hand?)")
    got = expected_id(statepoint)
    if got is None:
        return f"{STATEPOINT} has no readable identity block, so what it ran cannot be checked"
    if got != run.id:
        return (f"{STATEPOINT}'s identity hashes to {got}, not to this folder's {run.id} (copied or edited by "
                "hand?)")
    if run.kind == "impact":
        planned = {"case_id": run.case_id, "repeat": run.repeat, "bed_id": run.bed.id}
        for key, value in planned.items():
            if statepoint.get(key) != value:
                return f"{key} is {statepoint.get(key)!r} in {STATEPOINT}, {value!r} in the plan"
        recorded, wanted = run_defining(statepoint.get("point") or {}), run_defining(run.point)
    else:
        parent = run.parent.id if run.parent is not None else None
        if statepoint.get("parent_bed_id") != parent:
            return f"parent_bed_id is {statepoint.get('parent_bed_id')!r} in {STATEPOINT}, {parent!r} in the plan"
        recorded, wanted = statepoint.get("point") or {}, run.point
    try:
        return _difference(identity(recorded), identity(wanted), "point")
    except (TypeError, AttributeError):
        return f"{STATEPOINT}'s point is not a mapping of settings"


def damage(ws: Workspace, run: Run, status: dict[str, Any] | None = None) -> str | None:
    """Why a run whose status says done cannot be trusted any more, or None; `status` when the caller
    has read it already."""
    return folder_damage(run, run.folder(ws), status)


def folder_damage(run: Run, run_dir: Path, status: dict[str, Any] | None = None) -> str | None:
    """`damage` of a copy of the run in any folder (a bed store's entry, campaign/bedstore.py): its
    statepoint the plan's run, every output recorded in its status.json as it was made."""
    status = read_status(run_dir) if status is None else status
    if status.get("damaged"):
        return str(status["damaged"])
    outputs = status.get("outputs")
    if not isinstance(outputs, dict) or not outputs:
        return "status.json records no outputs, so what the run left cannot be checked"
    if (problem := statepoint_problem(run, read_json(run_dir / STATEPOINT))) is not None:
        return problem
    for name, record in outputs.items():
        if (problem := file_problem(run_dir / name, record)) is not None:
            return problem
    return None


def is_done(ws: Workspace, run: Run) -> bool:
    """Done, by its status, and not damaged: a damaged run is not done, and runs again."""
    status = read_status(run.folder(ws))
    return status.get("state") == DONE and damage(ws, run, status) is None


def splash_problem(run_dir: Path, status: dict[str, Any] | None = None) -> str | None:
    """Why an impact's splash.json is not the one its analysis wrote (None: it is). A run of an earlier
    version has no record of it: its splash is analysed again, from its checked dumps, to get one."""
    record = (read_status(run_dir) if status is None else status).get("splash")
    if record is None:
        return f"no checksum of {SPLASH} recorded"
    if read_json(run_dir / SPLASH) is None:
        return f"{SPLASH} is missing or unreadable"
    return file_problem(run_dir / SPLASH, record)


def planned_record(run: Run) -> dict[str, Any]:
    """The statepoint fields that say what a run is, as the plan has them: a table row takes these, not
    the file's (analysis.tables.Planned)."""
    record = {"kind": run.kind, "id": run.id, "point": run.point}
    if run.kind == "impact":
        record.update(case_id=run.case_id, repeat=run.repeat, bed_id=run.bed.id, bed_index=run.bed.index)
    return record


def tableable(ws: Workspace, runs: list[Run]) -> tuple[list[Run], dict[str, str]]:
    """The finished runs whose numbers may enter a table, and why each other finished one may not (a
    finished run is one whose status says done: those left out are what a report must own up to)."""
    ok: list[Run] = []
    left_out: dict[str, str] = {}
    for run in runs:
        run_dir = run.folder(ws)
        status = read_status(run_dir)  # once: damage and the splash check read the same record
        if status.get("state") != DONE:
            continue
        why = damage(ws, run, status) or (splash_problem(run_dir, status) if run.kind == "impact" else None)
        if why is None:
            ok.append(run)
        else:
            left_out[run.id] = why
    return ok, left_out
