"""One frame for both geometries: x along the bed, z up, y normal to the plane of motion.

The monolayer moves in LIGGGHTS' x-z plane; LIGGGHTS' 2D (the disks geometry) is the x-y plane. The
disks' dumps and data files are read into the monolayer's frame by swapping every y and z column
(positions, velocities, forces, angular velocities, pair positions), so the analysis has one code path.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import pandas as pd

GEOMETRIES = ("monolayer", "disks")
"""The geometries a run may have (spec.Shortcuts.geometry takes them from here)."""

DEFAULT_GEOMETRY = GEOMETRIES[0]
"""The schema's default geometry, and what a record that predates the setting was made with."""

_AXIS_COLUMN = re.compile(r"^(v|f|fn|ft|omega|tq)?([yz])([12]?)$")


def geometry_of(statepoint: dict[str, Any]) -> str:
    """The geometry a run was made with (DEFAULT_GEOMETRY for records that predate the setting)."""
    return (statepoint.get("point") or statepoint).get("shortcuts", {}).get("geometry", DEFAULT_GEOMETRY)


def _swapped(name: str) -> str:
    m = _AXIS_COLUMN.match(name)
    if not m:
        return name
    prefix, axis, index = m.groups()
    return f"{prefix or ''}{'z' if axis == 'y' else 'y'}{index}"


def to_plane(frame: pd.DataFrame, geometry: str) -> pd.DataFrame:
    """The frame with columns named in the monolayer's axes (z up); a monolayer frame is returned as is."""
    if geometry != "disks":
        return frame
    return frame.rename(columns={c: _swapped(c) for c in frame.columns})


def box_to_plane(box_m: np.ndarray, geometry: str) -> np.ndarray:
    """A (3, 2) box in the monolayer's axes."""
    if geometry != "disks":
        return box_m
    return np.asarray(box_m)[[0, 2, 1]]
