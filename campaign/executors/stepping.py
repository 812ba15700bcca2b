"""How far a running LIGGGHTS run has got: its current step, read from the tail of its log, against
the last step its deck plans.

An impact's deck ends every run on one planned step (`run N upto`, N recorded in its statepoint as
`derived.steps`), so its step over N is the fraction done. A bed's settle loop runs until the grains are
slow, with no fixed end: it has no fraction, and the progress display shows its elapsed time instead.
Only the last few kilobytes of the log are read, so a look costs the same at step 10 and at step 10^7.
"""

from __future__ import annotations

from pathlib import Path

from analysis.files import STATEPOINT

from ..workspace import read_json

TAIL_BYTES = 4096
"""How much of the log's end a look reads: several thermo lines of any deck."""


def current_step(log: Path) -> int | None:
    """The step of the last thermo line in the log (a line of numbers only, the first an integer);
    None when the log is missing or holds none yet."""
    try:
        with open(log, "rb") as f:
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(size - TAIL_BYTES, 0))
            tail = f.read().decode(errors="replace")
    except OSError:
        return None
    for line in reversed(tail.splitlines()):
        words = line.split()
        if words and words[0].isdigit() and all(_is_number(w) for w in words[1:]):
            return int(words[0])
    return None


def _is_number(word: str) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True


def planned_last_step(run_dir: Path) -> int | None:
    """The last step the run's deck plans (an impact's `derived.steps`); None for a bed, whose settle
    loop ends when the grains are slow, or before the statepoint is written."""
    derived = (read_json(run_dir / STATEPOINT) or {}).get("derived") or {}
    steps = derived.get("steps")
    return int(steps) if isinstance(steps, int | float) and steps > 0 else None


def step_fraction(run_dir: Path, log: str = "log.liggghts") -> float | None:
    """The fraction of its planned steps a running run has done, in [0, 1]; None when it has no planned
    end (a bed), its log shows no step yet, or the step is past the end (the `run 0` right after
    read_restart still counts the bed's steps, before the deck's reset_timestep)."""
    last = planned_last_step(run_dir)
    step = None if last is None else current_step(run_dir / log)
    if step is None or step > last:
        return None
    return step / last
