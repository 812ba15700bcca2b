"""One impact as the observables see it: its settings, snapshots, surfaces and motion, read once.

Every family of observables measures the same impact against the same pre-impact surface, the same
full snapshots and the same motion samples. Built here once per run, each piece on first use
(`functools.cached_property`), so no family re-reads a dump or re-bins a surface another has made.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..definitions import definitions
from ..dumps import read_dump_stacked
from ..files import DUMP_INCIDENT, DUMP_MOTION, read_statepoint
from ..full_frames import read_full_frames
from ..plane import to_plane
from ..recorded import RecordedRun
from ..surface import SurfaceProfile, surface_profile


def _stack(path: Path, dt_s: float, geometry: str = "monolayer") -> pd.DataFrame:
    """All snapshots of a dump as one long frame with a time column, in the monolayer's axes."""
    stacked = read_dump_stacked(path)
    if stacked.empty:
        raise ValueError(f"{path}: no snapshots")
    frame = to_plane(stacked.drop(columns="timestep"), geometry)  # drop made a new frame: no copy needed
    frame["time"] = stacked.timestep.to_numpy() * dt_s
    return frame


def pre_impact_surface(first_full: pd.DataFrame, incident_id: int, length_m: float,
                       window_m: float) -> SurfaceProfile:
    bed = first_full[first_full.id != incident_id]
    return surface_profile(bed.x.to_numpy(), bed.z.to_numpy(), bed.radius.to_numpy(), length_m, window_m)


def airborne(frame: pd.DataFrame, before: SurfaceProfile, lift_height_m: float) -> np.ndarray:
    """Which grains are in flight: centre more than h_lift (m) above the pre-impact surface at their x."""
    return (frame.z.to_numpy() - before.at(frame.x.to_numpy())) > lift_height_m


def surface_after(last: pd.DataFrame, before: SurfaceProfile, incident_id: int, lift_height_m: float) -> SurfaceProfile:
    """The bed's surface at t_end, leaving out grains still in flight (above h_lift over z_s)."""
    bed = last[last.id != incident_id]
    bed = bed[~airborne(bed, before, lift_height_m)]
    return surface_profile(bed.x.to_numpy(), bed.z.to_numpy(), bed.radius.to_numpy(), before.length_m,
                           before.window_m, before.bin_width_m)


class ImpactContext:
    """One impact's inputs to every observable (lengths in m, times in s, in the monolayer's axes).

    `analysis` overrides the definitions the run was made with (the sweep's `analysis:` block); `full`:
    the frames of dump.full, when the caller has read them already (the runner's checks have)."""

    def __init__(self, run_dir: Path, analysis: dict[str, Any] | None = None, full: list | None = None):
        self.run_dir = Path(run_dir)
        self.statepoint = sp = read_statepoint(self.run_dir)
        self.point = sp["point"]
        self.recorded = recorded = RecordedRun.of(sp)
        self.definitions = definitions({**recorded.analysis, **(analysis or {})})
        self.dt_s = recorded.timestep_s
        self.diameter_m = recorded.diameter_mean_m
        self.incident_id = int(sp["incident"]["id"])
        self.geometry = recorded.geometry
        self.length_m = sp["derived"]["bed_length_m"]
        self.target_x_m = sp["derived"]["target_x_m"]
        self.v_in_m_s = recorded.incident_velocity_m_s
        self.full = read_full_frames(self.run_dir) if full is None else full
        self.first = to_plane(self.full[0].atoms, self.geometry)
        self.last = to_plane(self.full[-1].atoms, self.geometry)
        self._memo: dict[str, Any] = {}

    def diameters(self, setting: str) -> float:
        """An analysis setting given in <d>, in m."""
        return self.definitions[setting] * self.diameter_m

    @property
    def h_ej_m(self) -> float:
        return self.diameters("ejection_height_diameters")

    @property
    def h_lift_m(self) -> float:
        return self.diameters("lift_height_diameters")

    @functools.cached_property
    def surface(self) -> SurfaceProfile:
        """z_s(x) before the impact, on the ejection window: what "above the surface" is measured from."""
        return pre_impact_surface(self.first, self.incident_id, self.length_m,
                                  self.diameters("surface_window_diameters"))

    @functools.cached_property
    def fine_before(self) -> SurfaceProfile:
        """z_s(x) before the impact on the crater's narrower window."""
        return pre_impact_surface(self.first, self.incident_id, self.length_m,
                                  self.diameters("crater_window_diameters"))

    @functools.cached_property
    def after(self) -> SurfaceProfile:
        """The surface at t_end on the crater's window, grains in flight left out."""
        return surface_after(self.last, self.fine_before, self.incident_id, self.h_lift_m)

    @functools.cached_property
    def incident_track(self) -> pd.DataFrame:
        return _stack(self.run_dir / DUMP_INCIDENT, self.dt_s, self.geometry)

    @functools.cached_property
    def motion(self) -> pd.DataFrame:
        return _stack(self.run_dir / DUMP_MOTION, self.dt_s, self.geometry)

    def memo(self, key: str, make: Callable[[], Any]) -> Any:
        """What `make` returns, made once per impact: a family's intermediate that another part of the
        analysis also reads (the ejecta table: the ejecta numbers and the per-grain rows)."""
        if key not in self._memo:
            self._memo[key] = make()
        return self._memo[key]
