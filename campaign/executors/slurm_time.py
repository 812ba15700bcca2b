"""SLURM's time-limit syntax (sbatch --time), read into seconds so that a bad limit is refused, with the
flag that gave it, before any script is written or submitted.

sbatch accepts "M", "M:S", "H:M:S", "D-H", "D-H:M" and "D-H:M:S"; anything else it refuses only when
the arrays are submitted, after the beds' array may already be queued. "INFINITE" and "UNLIMITED" are
not taken here: a partition's own maximum is what leaving the limit out asks for.
"""

from __future__ import annotations

import re

FORMS = "MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS"
"""The forms sbatch --time takes, as the error message names them."""

_WITHOUT_DAYS = re.compile(r"(\d+)(?::(\d+))?(?::(\d+))?")
_WITH_DAYS = re.compile(r"(\d+)-(\d+)(?::(\d+))?(?::(\d+))?")


def slurm_time_s(text: str) -> int | None:
    """The limit in seconds, or None when `text` is not one of SLURM's forms (FORMS) with minutes and
    seconds under 60 where they follow a larger unit. fullmatch only: "1:00:00\\n" would end a #SBATCH
    line and start another."""
    if not isinstance(text, str):
        return None
    if m := _WITH_DAYS.fullmatch(text):
        days, hours, minutes, seconds = (int(g) if g is not None else 0 for g in m.groups())
        return days * 86400 + hours * 3600 + minutes * 60 + seconds if minutes < 60 and seconds < 60 else None
    if m := _WITHOUT_DAYS.fullmatch(text):
        parts = [int(g) for g in m.groups() if g is not None]
        if len(parts) == 1:  # minutes
            return parts[0] * 60
        if len(parts) == 2:  # minutes:seconds
            return parts[0] * 60 + parts[1] if parts[1] < 60 else None
        hours, minutes, seconds = parts
        return hours * 3600 + minutes * 60 + seconds if minutes < 60 and seconds < 60 else None
    return None


def time_problem(flag: str, text: str | None) -> str | None:
    """Why `text`, given with `flag`, is no time limit of a task (None: it is one, or it was not given)."""
    if text is None:
        return None
    seconds = slurm_time_s(text)
    if seconds is None or seconds <= 0:
        return (f"{flag} {text!r}: give the time limit of one task in SLURM's syntax, e.g. HH:MM:SS ({FORMS}), "
                "above zero")
    return None
