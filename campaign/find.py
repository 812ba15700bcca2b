"""Finding runs by their settings: the plan as one row per impact with every setting, and `--where`.

`campaign plan` shows the settings that vary from this frame (V_in and w alone hid, in a Bond scan, which
run has which Bond number) and `campaign find` selects its rows, as signac's `find` does over state
points. The settings are the planned point's (`section.field`, the runs table's columns), so a run is
found before it has run, and a finished one by what its id means, not by what its folder claims.
"""

from __future__ import annotations

import math
from typing import Any

import pandas as pd

from analysis.tables import point_columns

from .errors import UsageError

KEYS = ("case_id", "run_id", "repeat", "bed_id")
"""The non-setting keys a run can be found by."""

SHOWN_AS = {"impact.incident_velocity_m_s": "incident_velocity", "liquid.moisture": "moisture"}
"""Settings `campaign plan` already shows under their table names."""


def settings_frame(plan) -> pd.DataFrame:
    """One row per impact: its ids and repeat, then every setting of its point as section.field."""
    return pd.DataFrame([{"case_id": r.case_id, "incident_velocity": r.incident_velocity, "moisture": r.moisture,
                          "repeat": r.repeat, "bed_id": r.bed.id, "run_id": r.id, **point_columns(r.point)}
                         for r in plan.impacts])


def varying(frame: pd.DataFrame) -> list[str]:
    """The settings that take more than one value across the plan; a setting that only some points have
    (a wet-only one, left out of dry points) varies when those points differ in it."""
    return [c for c in frame.columns if "." in c and c not in SHOWN_AS and frame[c].nunique() > 1]


def parse_where(terms: list[str], allowed: list[str]) -> list[tuple[str, str]]:
    """`key=value` terms as (key, value); a malformed term or an unknown key is a UsageError (exit 2)
    naming it and what is allowed."""
    parsed = []
    for term in terms:
        key, sep, value = term.partition("=")
        key = key.strip()
        if not sep or not key:
            raise UsageError(f"--where {term!r}: expected key=value, e.g. liquid.moisture=0.03")
        if key not in allowed:
            settings = [k for k in allowed if "." in k]
            near = [k for k in settings if k.rsplit(".", 1)[-1] == key.rsplit(".", 1)[-1]]
            hint = f" (did you mean {', '.join(near)}?)" if near else ""
            raise UsageError(f"--where {key}: not a key of this plan's runs{hint}; allowed: "
                             f"{', '.join(KEYS)}, or a setting as section.field: {', '.join(settings)}")
        parsed.append((key, value.strip()))
    return parsed


def _number(value: Any) -> float | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    try:
        return float(str(value))
    except ValueError:
        return None


def equal(value: Any, text: str) -> bool:
    """A setting against a --where value: as numbers where both are numbers (1 matches 1.0 and 1e0),
    else as text (booleans and null as YAML writes them)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return text.lower() in ("null", "none", "~")
    a, b = _number(value), _number(text)
    if a is not None and b is not None and not isinstance(value, bool):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    if isinstance(value, bool):
        return text.lower() == str(value).lower()
    return str(value) == text


def select(frame: pd.DataFrame, where: list[tuple[str, str]]) -> pd.DataFrame:
    """The rows that match every (key, value)."""
    keep = pd.Series(True, index=frame.index)
    for key, text in where:
        keep &= frame[key].map(lambda v, t=text: equal(v, t))
    return frame[keep]
