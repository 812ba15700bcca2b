"""Whether a finished impact can be trusted: a run that blew up is failed, never analysed.

LIGGGHTS can exit 0 on a run whose numbers are garbage (a too-large step heats the packing, a
grain tunnels out). Each check names a fixed reason, recorded in the run's status.json; a failed run
is left out of every table:

- incomplete_dump: a dump does not end on its planned last step, or the full dump misses a snapshot
  (a run cut short, or a dump cut afterwards at a snapshot boundary);
- lost_atoms: a full snapshot holds a different number of grains than the run started with;
- not_finite: a position or velocity is NaN or infinite;
- left_plane: a grain's centre or velocity left the monolayer's plane (y = 0);
- energy_growth: the grains' kinetic energy exceeds what the launch put in (its kinetic energy plus
  the incident grain's fall to the bed) by ENERGY_GROWTH_FACTOR: energy came from the integrator.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd

from .dumps import DumpFormatError
from .full_frames import read_full_frames
from .kinematics import kinetic_energy_j
from .plane import to_plane

ENERGY_GROWTH_FACTOR = 1.5
"""Kinetic energy above this multiple of the launch's energy budget marks a run that gained energy."""

PLANE_TOLERANCE_DIAMETERS = 1e-6
"""A centre farther than this from y = 0, in <d>, has left the plane."""


def dump_problem(path: Path, last_step: int, every: int | None = None) -> str | None:
    """Why a dump is not the one the run planned: unreadable, not ending on `last_step`, or (given the
    dump interval) missing a snapshot between its first and its last."""
    try:
        steps = dump_timesteps(path)
    except (OSError, DumpFormatError) as exc:
        return f"{path.name} cannot be read: {exc}"
    if not steps or steps[-1] != last_step:
        return f"{path.name} ends at step {steps[-1] if steps else 'none'}, not at its planned last step {last_step}"
    if every:
        planned = 1 + last_step // every - steps[0] // every
        if len(steps) != planned:
            return f"{path.name} holds {len(steps)} snapshots, the run wrote {planned}"
    return None


def dump_timesteps(path: Path) -> list[int]:
    """The timesteps of a dump's snapshots, from its headers (one scan of the file's bytes)."""
    data = Path(path).read_bytes()
    steps = []
    for m in _TIMESTEP_VALUE.finditer(data):
        if m.start() > 0 and data[m.start() - 1] != 0x0A:  # not at the start of a line
            continue
        try:
            steps.append(int(m.group(1) or b""))
        except ValueError:
            value = (m.group(1) or b"").decode("latin-1").strip()
            raise DumpFormatError(path, None, f"bad timestep line {value!r}") from None
    return steps


_TIMESTEP_VALUE = re.compile(rb"ITEM: TIMESTEP[^\n]*(?:\n([^\n]*))?")
"""An 'ITEM: TIMESTEP' line and the line after it (none at the file's end)."""


def dumps_problem(run_dir: Path, last_steps: dict[str, list[int]]) -> str | None:
    """The first dump of a run that is not as planned ({file: [last step, interval]}), or None."""
    for name, (last, every) in last_steps.items():
        if (problem := dump_problem(Path(run_dir) / name, last, every if name == "dump.full" else None)):
            return problem
    return None


def read_full_dump(full_dump: Path) -> list | None:
    """Every frame of a run's full dump, NaNs kept for the checks to find; None where it cannot be read
    (impact_problem then says why). Read once, it serves the checks and then the analysis."""
    try:
        return read_full_frames(full_dump.parent, allow_nan=True)
    except (OSError, DumpFormatError, ValueError):
        return None


def impact_problem(full_dump: Path, n_atoms: int, last_steps: dict[str, list[int]], energy_budget_j: float,
                   d_mean_m: float, geometry: str = "monolayer", snaps: list | None = None) -> tuple[str, str] | None:
    """(reason, message) for the first check the run fails, None if it passes them all. `snaps`: the
    full dump's frames, when the caller has read them (read_full_dump)."""
    if problem := dumps_problem(full_dump.parent, last_steps):
        return "incomplete_dump", problem
    if snaps is None:
        try:
            snaps = read_full_frames(full_dump.parent, allow_nan=True)
        except (OSError, DumpFormatError, ValueError) as exc:
            return "incomplete_dump", f"{full_dump.name} cannot be read: {exc}"
    for snap in snaps:
        if problem := _snapshot_problem(to_plane(snap.atoms, geometry), snap.timestep, n_atoms, energy_budget_j,
                                        d_mean_m):
            return problem
    return None


def _snapshot_problem(a: pd.DataFrame, timestep: int, n_atoms: int, energy_budget_j: float,
                      d_mean_m: float) -> tuple[str, str] | None:
    """The first check one full snapshot (in the monolayer's axes) fails, or None."""
    if len(a) != n_atoms:
        return "lost_atoms", f"step {timestep}: {len(a)} grains, the run started with {n_atoms}"
    if not all(np.isfinite(a[c].to_numpy(float)).all() for c in ("x", "y", "z", "vx", "vy", "vz") if c in a):
        return "not_finite", f"step {timestep}: NaN or infinite positions or velocities"
    if "y" in a and np.abs(a.y.to_numpy(float)).max() > PLANE_TOLERANCE_DIAMETERS * d_mean_m:
        return "left_plane", f"step {timestep}: a grain left the plane y = 0"
    if (ke := kinetic_energy_j(a)) > ENERGY_GROWTH_FACTOR * energy_budget_j:
        return "energy_growth", (f"step {timestep}: kinetic energy {ke:.3g} J is above "
                                 f"{ENERGY_GROWTH_FACTOR:g} x the launch's {energy_budget_j:.3g} J")
    return None
