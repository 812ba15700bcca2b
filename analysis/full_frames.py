"""An impact's full snapshots with every grain in them, also those the deck took out asleep.

With shortcuts.bury_sleepers_diameters the deck deletes the sleepers buried deep under the grains that
still move, after writing them to dump.buried (one snapshot per look, the columns of dump.full). A
sleeper never moves again, so each later full snapshot is completed with them as they were written:
every reader of the full dump (the checks, the observables, the figures, the VTK export) then sees
the grains a run without the shortcut would show, and the grain count stays the run's.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .dumps import Snapshot, read_dump
from .files import DUMP_BURIED, DUMP_FULL


def with_buried(frames: list[Snapshot], buried: list[Snapshot]) -> list[Snapshot]:
    """`frames` with each buried grain added to every frame after the look that took it out (a frame
    on the look's own step was written before the deletion and has it already), rows sorted by id."""
    if not buried:
        return frames
    out = []
    for frame in frames:
        gone = [b.atoms for b in buried if b.timestep <= frame.timestep]
        if gone:
            extra = pd.concat(gone, ignore_index=True)
            extra = extra[~extra["id"].isin(frame.atoms["id"])]
            if len(extra):
                if list(extra.columns) != list(frame.atoms.columns):
                    raise ValueError(f"{DUMP_BURIED} has columns {' '.join(extra.columns)}, {DUMP_FULL} "
                                     f"{' '.join(frame.atoms.columns)}")
                atoms = pd.concat([frame.atoms, extra], ignore_index=True).sort_values("id", kind="stable")
                frame = Snapshot(frame.timestep, frame.box_m, atoms.reset_index(drop=True), frame.boundary)
        out.append(frame)
    return out


def read_full_frames(run_dir: Path, *, allow_nan: bool = False) -> list[Snapshot]:
    """Every frame of the run's dump.full, completed with the grains of dump.buried (module doc)."""
    run_dir = Path(run_dir)
    frames = read_dump(run_dir / DUMP_FULL, allow_nan=allow_nan)
    buried = run_dir / DUMP_BURIED
    return with_buried(frames, read_dump(buried, allow_nan=allow_nan)) if buried.exists() else frames
