"""What the analysis reads of a run's record (statepoint.json), typed, in one place.

`analysis` never imports `campaign` (it also serves dumps made by hand), so it cannot use the
campaign's typed point (campaign/settings.py). It reads a recorded point's few settings it needs here,
once, instead of a lookup by section and field at every table and observable; a
record that predates a setting reads as that setting's first value (the geometry: monolayer).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .plane import geometry_of


def _blocks(record: dict[str, Any], *names: str) -> list[dict[str, Any]]:
    """The named blocks of a record ({} for one it lacks)."""
    return [record.get(name) or {} for name in names]


@dataclass(frozen=True)
class RecordedRun:
    """A run's settings as its statepoint recorded them; a bed's has no incident grain (None)."""

    moisture: float
    diameter_mean_m: float | None
    incident_velocity_m_s: float | None
    geometry: str
    analysis: dict[str, Any] = field(default_factory=dict)
    """The splash definitions the run was made with (the point's analysis block)."""
    timestep_s: float | None = None
    """The time step the run used (the record's derived numerics), s."""
    bed_preparation: str = "drop"
    """How its (base) bed was made, bed.preparation: drop (every record before the setting existed) or deposit."""

    @classmethod
    def of(cls, statepoint: dict[str, Any]) -> RecordedRun:
        """From a statepoint (or from a bare point, as older callers hand one)."""
        point = statepoint.get("point") or statepoint
        grains, impact, liquid, analysis, bed = _blocks(point, "grains", "impact", "liquid", "analysis", "bed")
        (numerics,) = _blocks(statepoint, "numerics")
        return cls(moisture=liquid.get("moisture", 0.0), diameter_mean_m=grains.get("diameter_mean_m"),
                   incident_velocity_m_s=impact.get("incident_velocity_m_s"),
                   geometry=geometry_of(statepoint), analysis=dict(analysis),
                   timestep_s=numerics.get("timestep_s"), bed_preparation=bed.get("preparation", "drop"))
