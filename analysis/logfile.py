"""What a LIGGGHTS log says about a run's cost: steps, atoms and loop time of every `run`.

The particle-steps (atoms x steps, summed over runs) divided by the loop time is the binary's
throughput on this machine; frozen grains are counted out by the deck's CAMPAIGN_FROZEN line, so
an impact's *integrated* particle-steps show what a shortcut really saved.
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

_LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_FROZEN = re.compile(r"^CAMPAIGN_FROZEN grains (\S+)")
_FLIGHT = re.compile(r"^CAMPAIGN_FLIGHT start_step (\S+)")
_TRIMMED = re.compile(r"^CAMPAIGN_TRIMMED bed_grains_kept (\S+)")


@dataclass(frozen=True)
class RunCost:
    """Sums over the `run` commands of one log (s, steps, atoms x steps)."""

    loop_time_s: float
    steps: int
    particle_steps: float
    integrated_particle_steps: float
    frozen_grains: int
    start_step: int
    bed_grains_kept: int | None = None
    """Bed grains left in the impact when the frozen ones beyond the shell were deleted; None: all."""

    def as_record(self) -> dict[str, Any]:
        return asdict(self)


def run_cost(log_path: Path) -> RunCost | None:
    """Cost of the runs a log records; None when the log is missing or holds no finished run."""
    try:
        lines = Path(log_path).read_text(errors="replace").splitlines()
    except OSError:
        return None
    loop = 0.0
    steps = 0
    psteps = 0.0
    frozen = 0
    start = 0
    integrated = 0.0
    kept = None
    for line in lines:
        if m := _FROZEN.match(line):
            frozen = int(float(m.group(1)))
        elif m := _TRIMMED.match(line):
            kept = int(float(m.group(1)))
        elif m := _FLIGHT.match(line):
            start = int(float(m.group(1)))
        elif m := _LOOP.match(line):
            n, atoms = int(m.group(3)), int(m.group(4))
            loop += float(m.group(1))
            steps += n
            psteps += float(n) * atoms
            integrated += float(n) * max(atoms - frozen, 0)
    if steps == 0:
        return None
    return RunCost(loop, steps, psteps, integrated, frozen, start, kept)
