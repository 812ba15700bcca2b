"""The copy of the sweep file that array tasks read, so that editing the original while jobs are
queued cannot change what they run; and the check that the copy plans every run that was written."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import yaml

if TYPE_CHECKING:
    from ..plan import Plan


def snapshot_text(sweep_file: Path) -> str:
    """The sweep file as the array tasks read it from <workspace>/<scheduler>/sweep.yaml: the file itself,
    or, when it `extends:` another, the whole chain resolved into one document (the copy's folder does not
    hold the files the chain names, so a copy of the text alone cannot be read there)."""
    from ..sweepfile import read_sweep_file, read_yaml

    text = sweep_file.read_text()
    own = read_yaml(text)
    if not (isinstance(own, dict) and "extends" in own):
        return text
    return (f"# {sweep_file} with its extends: chain resolved (written by campaign for the array tasks)\n"
            + yaml.safe_dump(read_sweep_file(sweep_file), sort_keys=False, allow_unicode=True))


def check_snapshot(plan: Plan, snapshot: Path) -> None:
    """The tasks read the copy: every run written must be one that run-one finds there, the same id
    (the same settings, bed and impact point)."""
    from ..converge import runnable_plan
    from ..plan import points_in
    from ..spec import load_sweep

    again = runnable_plan(load_sweep(snapshot), points_in(plan))
    beds, impacts = {b.id for b in again.beds}, {r.id for r in again.impacts}
    lost = [b.id for b in plan.beds if b.id not in beds] + [r.id for r in plan.impacts if r.id not in impacts]
    if lost:
        raise RuntimeError(f"{snapshot}: the copied sweep does not plan {len(lost)} of the runs written "
                           f"(first: {lost[0]})")
