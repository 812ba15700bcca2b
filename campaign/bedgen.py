"""The loose initial packing a bed settles from: seeded grain sizes and positions, as a data file.

The tool, not LIGGGHTS, draws the grains, because LIGGGHTS 3.8 inserts only discrete radius
classes (`radius constant` templates) while the paper draws diameters from a Gaussian. A seeded numpy
generator makes the same bed for the same seed on any machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .settings import PointLike, as_point


@dataclass(frozen=True)
class LoosePacking:
    """The grains a base bed starts from and its box: a loose packing above the floor, not touching, ready
    to be dropped (loose_packing), or a deposit at rest on it (campaign/deposit.py)."""

    diameters_m: np.ndarray
    x_m: np.ndarray
    z_m: np.ndarray
    length_m: float
    half_width_m: float
    height_m: float


def truncated_normal(rng: np.random.Generator, n: int, mean: float, std: float, sigma: float) -> np.ndarray:
    """n draws of N(mean, std) restricted to mean +- sigma*std, by rejection (exact distribution)."""
    if std == 0:
        return np.full(n, float(mean))
    out = np.empty(0)
    while out.size < n:
        draw = rng.normal(mean, std, size=2 * (n - out.size) + 16)
        out = np.concatenate([out, draw[np.abs(draw - mean) <= sigma * std]])
    return out[:n]


def seeded_strip(seed: int, count: int, mean_m: float, std_m: float, sigma: float,
                 length_diameters: float) -> tuple[np.random.Generator, np.ndarray, float, float]:
    """A base bed's first draws, shared by every preparation so that one seed means one set of grains:
    the generator (its next draws place them), the diameters (m), the largest possible one (m) and the
    strip's length (m)."""
    rng = np.random.default_rng(seed)
    d = truncated_normal(rng, count, mean_m, std_m, sigma)
    d_max = mean_m + sigma * std_m
    length = length_diameters * mean_m
    if length < 2 * d_max:
        raise ValueError("bed.length_diameters: the bed is shorter than two of its largest grains")
    return rng, d, d_max, length


ROW_GAP_DIAMETERS = 0.05
"""Smallest gap between neighbouring grains of the initial rows, in <d>: none touches at the start."""


def loose_packing(seed: int, count: int, mean_m: float, std_m: float, sigma: float,
                  length_diameters: float, drop_height_diameters: float, version: int = 1) -> LoosePacking:
    """Draw `count` diameters and lay them in rows, each row as tight as its grains allow.

    `version` is bed.loose_packing_version: this is version 1, pinned grain by grain by
    tests/campaign/test_bedgen.py. Any change to what it draws (the order or number of random draws
    included) is a new version beside it, so that existing bed ids keep their grains.

    The grains of a row are spread with random gaps over the bed length and each row sits just above
    the previous one, so no grain starts in contact, the packing is disordered, and the column is only
    about 1.5 times as tall as the settled bed: the drop is short and the grains arrive slowly.
    """
    if version != 1:
        raise ValueError(f"bed.loose_packing_version: {version!r}; this generator is version 1")
    rng, d, d_max, length = seeded_strip(seed, count, mean_m, std_m, sigma, length_diameters)
    gap = ROW_GAP_DIAMETERS * mean_m
    x = np.empty(count)
    z = np.empty(count)
    z_row_bottom = drop_height_diameters * mean_m
    i = 0
    while i < count:
        j, used = i, 0.0
        while j < count and used + d[j] + gap <= length:
            used += d[j] + gap
            j += 1
        row = slice(i, j)
        extra = rng.dirichlet(np.ones(j - i)) * (length - used)  # random widening of the gaps
        left = np.cumsum(np.concatenate([[0.0], d[i:j - 1] + gap + extra[:-1]]))
        x[row] = np.mod(rng.uniform(0, length) + left + d[row] / 2, length)
        tallest = d[row].max()
        z[row] = z_row_bottom + tallest / 2 + rng.uniform(0, gap, j - i)
        z_row_bottom += tallest + 2 * gap
        i = j
    return LoosePacking(d, x, z, length, d_max, float(z_row_bottom + d_max))


def loose_packing_height_m(point: PointLike) -> float:
    """Height of the top of the loose packing a bed point starts from (an upper estimate).

    Rows hold about length / (<d> + gap) grains and are at most as tall as the largest grain.
    """
    point = as_point(point)
    g, b = point.grains, point.bed
    mean = g.diameter_mean_m
    gap = ROW_GAP_DIAMETERS * mean
    d_max = mean + g.truncation_sigma * g.diameter_std_m
    per_row = max(1, int(b.length_diameters * mean // (mean + g.diameter_std_m + gap)))
    rows = math.ceil(g.count / per_row)
    return b.drop_height_diameters * mean + rows * (d_max + 2 * gap) + d_max


def write_data_file(path: Path, packing: LoosePacking, density_kg_m3: float, geometry: str = "monolayer") -> None:
    """A LIGGGHTS `read_data` file for atom_style granular: id type diameter density x y z.

    The monolayer's height is z (centres at y = 0); the disks' is y (LIGGGHTS' 2D plane is x-y, with z
    periodic around the disks at z = 0).
    """
    height = f"0.0 {packing.height_m:.17g}"
    across = f"{-packing.half_width_m:.17g} {packing.half_width_m:.17g}"
    disks = geometry == "disks"
    lines = [
        "LIGGGHTS data file: loose packing drawn by campaign.bedgen",
        "",
        f"{packing.diameters_m.size} atoms",
        "1 atom types",
        "",
        f"0.0 {packing.length_m:.17g} xlo xhi",
        f"{height if disks else across} ylo yhi",
        f"{across if disks else height} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    for i, (d, x, z) in enumerate(zip(packing.diameters_m, packing.x_m, packing.z_m), start=1):
        y_col, z_col = (f"{z:.17g}", "0.0") if disks else ("0.0", f"{z:.17g}")
        lines.append(f"{i} 1 {d:.17g} {density_kg_m3:.17g} {x:.17g} {y_col} {z_col}")
    path.write_text("\n".join(lines) + "\n")


def expected_depth_m(diameters_m: np.ndarray, length_m: float, area_fraction: float = 0.83) -> float:
    """Depth a monolayer of these discs' cross-sections reaches at the given in-plane packing."""
    return float(np.sum(math.pi * diameters_m**2 / 4.0) / area_fraction / length_m)
