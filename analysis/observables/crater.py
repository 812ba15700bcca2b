"""The crater the impact left: the surface at t_end against the surface before."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..surface import SurfaceProfile
from .base import Family, observable
from .context import ImpactContext


def periodic_distance_m(profile: SurfaceProfile, x_m: float) -> np.ndarray:
    """Each bin's distance from x_m along the periodic bed, m: the shorter way round."""
    return np.abs(np.mod(profile.x_m - x_m + profile.length_m / 2, profile.length_m) - profile.length_m / 2)


def crater(before: SurfaceProfile, after: SurfaceProfile, target_x_m: float, depth_threshold_m: float) -> dict[str, Any]:
    """Width, depth and area of the connected stretch around target_x where the surface fell."""
    fall = before.z_m - after.z_m
    n = fall.size
    width_bin = before.bin_width_m
    i0 = int(np.argmin(periodic_distance_m(before, target_x_m)))
    # start from the deepest bin within 2 bins of the target (the crater may sit just beside it)
    near = [(i0 + k) % n for k in range(-2, 3)]
    start = max(near, key=lambda i: fall[i])
    out = {"crater_width_m": 0.0, "crater_depth_m": 0.0, "crater_area_m2": 0.0, "crater_centre_x_m": math.nan,
           "rim_height_m": float(max(0.0, -fall.min()))}
    if fall[start] <= depth_threshold_m:
        return out
    members = [start]
    for step in (1, -1):
        i = (start + step) % n
        while fall[i] > depth_threshold_m and i != start and len(members) < n:
            members.append(i)
            i = (i + step) % n
    members = sorted(set(members))
    seg = fall[members]
    out.update(crater_width_m=len(members) * width_bin, crater_depth_m=float(seg.max()),
               crater_area_m2=float(np.sum(seg) * width_bin),
               crater_centre_x_m=float(before.x_m[members[int(np.argmax(seg))]]))
    return out


def largest_fall_m(before: SurfaceProfile, after: SurfaceProfile, target_x_m: float, span_m: float) -> float:
    """The surface's largest fall over the bins within span_m/2 of target_x (periodic), with no
    threshold: 0 where nothing fell. A crater depth is 0 wherever no bin passes the crater threshold,
    so "depth rises with w" would test whether a crater was found; this one measures how far it fell."""
    gap = periodic_distance_m(before, target_x_m)
    fall = (before.z_m - after.z_m)[gap <= span_m / 2]
    return float(max(0.0, fall.max())) if fall.size else math.nan


def excavated_area_m2(before: SurfaceProfile, after: SurfaceProfile, target_x_m: float, span_m: float) -> float:
    """The surface's fall where it fell, integrated over the bins within span_m/2 of target_x (periodic)."""
    gap = periodic_distance_m(before, target_x_m)
    fall = np.clip(before.z_m - after.z_m, 0.0, None)
    return float(np.sum(fall[gap <= span_m / 2]) * before.bin_width_m)


class Crater(Family):
    title = "Crater"
    text = (
        "surface profiles before (first snapshot) and after (last snapshot, grains still above h_lift left "
        "out), on the window `analysis.crater_window_diameters` ({crater_window_diameters:g} <d>); the crater "
        "is the connected stretch around the impact point where the surface fell by more than "
        "`analysis.crater_depth_diameters` ({crater_depth_diameters:g} <d>): its width, depth (largest fall) "
        "and area (integral of the fall over the width, m2 in the plane). The threshold and the connectedness "
        "make that area jump when one bin crosses the threshold (two runs that differ in rounding can give "
        "177 and 3 x 1e-8 m2), so the excavated area (`crater_excavated_area_m2`) is also given: the "
        "surface's fall, where it fell, integrated over `analysis.crater_span_diameters` "
        "({crater_span_diameters:g} <d>) around the impact point, with no threshold; and its largest fall "
        "there (`largest_fall_m`), which is not 0 where the crater stayed under the threshold. "
        "`crater_found` says whether a crater passed the threshold; `crater_depth_given_m` is the depth of "
        "the impacts that have one (NaN where none), so a mean over impacts is a mean depth of craters.")
    observables = (
        observable("crater_width_m", "m", "crater width", "width of the connected stretch where the surface fell",
                   "summary"),
        observable("crater_depth_m", "m", "crater depth", "largest fall of the surface in the crater", "summary"),
        observable("crater_area_m2", "m2", "crater area", "the fall integrated over the crater's width",
                   "summary", "convergence"),
        observable("crater_centre_x_m", "m", "crater centre", "x of the crater's deepest bin; NaN without a crater"),
        observable("rim_height_m", "m", "rim height", "largest rise of the surface anywhere along the bed"),
        observable("crater_excavated_area_m2", "m2", "excavated area",
                   "the fall, where it fell, integrated over the crater span: no threshold",
                   "summary", "convergence", "headline"),
        observable("crater_found", "1", "crater found",
                   "whether a crater passed the depth threshold (1) or not (0)", "summary"),
        observable("crater_depth_given_m", "m", "crater depth (given one)",
                   "the crater depth where a crater passed the threshold; NaN where none did", "summary"),
        observable("largest_fall_m", "m", "largest fall",
                   "the surface's largest fall within the crater span: no threshold, 0 where nothing fell",
                   "summary"),
    )

    def compute(self, ctx: ImpactContext) -> dict[str, Any]:
        before, after, target = ctx.fine_before, ctx.after, ctx.target_x_m
        found = crater(before, after, target, ctx.diameters("crater_depth_diameters"))
        span = ctx.diameters("crater_span_diameters")
        has_one = found["crater_width_m"] > 0
        return {**found,
                "crater_excavated_area_m2": excavated_area_m2(before, after, target, span),
                "crater_found": int(has_one),
                "crater_depth_given_m": found["crater_depth_m"] if has_one else math.nan,
                "largest_fall_m": largest_fall_m(before, after, target, span)}
