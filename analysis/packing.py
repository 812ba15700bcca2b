"""How a settled bed is packed: what two bed preparations must share to be the same bed.

From grain centres and radii (a monolayer in the x-z plane, x periodic, floor at z = 0):

- porosity: 1 - the area fraction of the grains' cross-sections in the bulk slab (from 5 <d> above
  the floor to 5 <d> below the mean surface), exact circle-slab intersections;
- coordination: mean number of touching neighbours (centre distance < Ri + Rj) per grain of that slab,
  and the fraction of its grains with fewer than two (rattlers);
- surface roughness: the standard deviation of the surface profile (top of the grains, 1 <d> window);
- depth: the mean surface height, in <d>;
- size segregation with depth: the least-squares slope of grain diameter (in <d>) against depth below
  the mean surface (in <d>) over every grain above the floor margin (positive: larger grains lie
  deeper), and the mean diameter of the surface layer (centres within 5 <d> of the mean surface) over
  that of the bulk slab (above 1: larger grains on top, the layer an impact excavates).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from .datafile import read_data_file
from .plane import to_plane
from .surface import surface_profile

SLAB_MARGIN_DIAMETERS = 5.0
"""The bulk slab leaves out this much above the floor and below the mean surface, in <d>."""


def _segment_area(r: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Area of each circle of radius r (centre at 0) between heights lo and hi (relative to its centre)."""
    def primitive(u: np.ndarray) -> np.ndarray:
        u = np.clip(u, -r, r)
        return u * np.sqrt(np.maximum(r * r - u * u, 0.0)) + r * r * np.arcsin(np.clip(u / r, -1.0, 1.0))
    return primitive(hi) - primitive(lo)


def touching_pairs(x_m: np.ndarray, z_m: np.ndarray, radius_m: np.ndarray, length_m: float) -> np.ndarray:
    """Index pairs (n, 2) of the grains that overlap, x periodic over length_m (x already in [0, length))."""
    x, z, r = (np.asarray(a, float) for a in (x_m, z_m, radius_m))
    # periodic in x only: z is given a box far larger than the bed, so it never wraps
    tree = cKDTree(np.column_stack([x, z]), boxsize=[length_m, 1e3 * (z.max() + 1.0)])
    pairs = tree.query_pairs(2.0 * r.max(), output_type="ndarray")
    dx = np.abs(x[pairs[:, 0]] - x[pairs[:, 1]])
    dx = np.minimum(dx, length_m - dx)
    dist = np.hypot(dx, z[pairs[:, 0]] - z[pairs[:, 1]])
    return pairs[dist < r[pairs[:, 0]] + r[pairs[:, 1]]]


def size_segregation(z_m: np.ndarray, radius_m: np.ndarray, top_m: float, lo_m: float, hi_m: float,
                     d_mean_m: float) -> dict[str, float]:
    """The size-depth slope and the surface layer's size ratio (module doc); the bulk slab is lo..hi m."""
    above = z_m > lo_m
    depth = (top_m - z_m[above]) / d_mean_m
    size = 2.0 * radius_m[above] / d_mean_m
    slope = float(np.polyfit(depth, size, 1)[0]) if depth.size > 1 and np.ptp(depth) > 0 else math.nan
    surface = z_m > hi_m
    bulk = (z_m > lo_m) & ~surface
    ratio = float(radius_m[surface].mean() / radius_m[bulk].mean()) if surface.any() and bulk.any() else math.nan
    return {"size_depth_slope": slope, "surface_size_ratio": ratio}


def packing_stats(x_m: np.ndarray, z_m: np.ndarray, radius_m: np.ndarray, length_m: float,
                  d_mean_m: float) -> dict[str, Any]:
    """Porosity, coordination, rattler fraction, surface roughness and depth of one bed (module doc)."""
    x = np.mod(np.asarray(x_m, float), length_m)
    z = np.asarray(z_m, float)
    r = np.asarray(radius_m, float)
    surface = surface_profile(x, z, r, length_m, d_mean_m)
    top = surface.mean_m
    lo, hi = SLAB_MARGIN_DIAMETERS * d_mean_m, top - SLAB_MARGIN_DIAMETERS * d_mean_m
    out: dict[str, Any] = {"grains": int(x.size), "depth_diameters": top / d_mean_m,
                           "surface_roughness_diameters": float(np.std(surface.z_m)) / d_mean_m}
    out.update(size_segregation(z, r, top, lo, hi, d_mean_m))
    if hi <= lo:
        out.update(porosity=math.nan, coordination=math.nan, rattler_fraction=math.nan)
        return out
    area = _segment_area(r, lo - z, hi - z).sum()
    out["porosity"] = 1.0 - float(area) / (length_m * (hi - lo))
    touching = touching_pairs(x, z, r, length_m)
    count = np.bincount(touching.ravel(), minlength=x.size) + (z - r < 0).astype(int)
    bulk = (z > lo) & (z < hi)
    out["coordination"] = float(count[bulk].mean())
    out["rattler_fraction"] = float((count[bulk] < 2).mean())
    return out


def bed_file_packing(path: Path, geometry: str, d_mean_m: float, length_m: float) -> dict[str, Any]:
    """A bed's record from its data file (bed.data, either geometry): grains, depth to its highest grain's
    top in <d>, and packing_stats; what a finished bed's status.json holds, and what a study recomputes
    for beds recorded before a measure existed."""
    atoms = to_plane(read_data_file(path).atoms, geometry)
    return {"grains": int(len(atoms)),
            "depth_diameters": float((atoms.z + atoms.diameter / 2).max() / d_mean_m),
            "packing": packing_stats(atoms.x, atoms.z, atoms.diameter / 2, length_m, d_mean_m)}
