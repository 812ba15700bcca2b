"""A bed built by geometric deposition (bed.preparation: deposit): grains placed one at a time.

Each grain falls straight down at a seeded x onto the grains already placed, then rolls over the grain
it landed on until it rests on two supports whose contact normals hold it against gravity, or on the
floor (Visscher & Bolsterli 1972, in the plane: both geometries, monolayer and disks, are one layer
of grains in x-z). It is a packing at rest before LIGGGHTS sees it, so the binary only relaxes it
under gravity (the cooling and quiet stages of templates/bed.in.j2) instead of dropping a loose
column: seconds of numpy in place of the drop's minutes of CPU.

The diameters are the drop's (campaign/bedgen.seeded_strip, the same first draws of the same
seed), so a deposited and a dropped bed of one seed hold the same grains in another arrangement.
This is version 1 of the deposition (bed.loose_packing_version); tests/campaign/test_deposit.py pins
its grains, so a bed id always means the same positions.

Speed: a cell list of x columns, each one grain pair wide, gives every step only the grains it can
touch; each grain's fall and roll is a few numpy expressions over those.
"""

from __future__ import annotations

import math

import numpy as np

from .bedgen import LoosePacking, seeded_strip

ANGLE_TOLERANCE_RAD = 1e-9
"""A contact found at (or before) the angle a grain already stands at is the one it is leaving."""

MAX_MOVES_PER_GRAIN = 1000
"""Falls and rolls one grain may take before the deposition gives up (it takes a few)."""


class _Pile:
    """The grains placed so far, in x columns of width 2 r_max (periodic in x), for neighbour look-ups."""

    def __init__(self, radii_m: np.ndarray, length_m: float):
        self.r = radii_m
        self.x = np.empty(radii_m.size)
        self.z = np.empty(radii_m.size)
        self.length = length_m
        self.n_cols = max(1, int(length_m // (2.0 * radii_m.max())))
        self.col_width = length_m / self.n_cols
        self.cols: list[list[int]] = [[] for _ in range(self.n_cols)]

    def add(self, i: int, x: float, z: float) -> None:
        self.x[i], self.z[i] = x % self.length, z
        self.cols[int(self.x[i] // self.col_width) % self.n_cols].append(i)

    def dx(self, idx: np.ndarray, x: float) -> np.ndarray:
        """x of grains idx relative to x, in (-L/2, L/2]: the periodic image nearest x."""
        return (self.x[idx] - x + self.length / 2) % self.length - self.length / 2

    def near(self, x: float, half_m: float, z_lo: float = -math.inf) -> np.ndarray:
        """Indices of the placed grains within half_m of x along x (all images) and above z_lo."""
        reach = min(self.n_cols, 2 * math.ceil(half_m / self.col_width) + 3)
        c0 = int((x % self.length) // self.col_width) - reach // 2
        idx = np.fromiter((i for c in range(c0, c0 + reach) for i in self.cols[c % self.n_cols]), dtype=np.intp)
        return idx[(np.abs(self.dx(idx, x)) < half_m) & (self.z[idx] > z_lo)]


def _fall(pile: _Pile, a: float, x: float, z: float) -> tuple[float, int]:
    """Height the grain of radius a falling from (x, z) first touches something, and what: a grain's
    index, or -1 for the floor."""
    idx = pile.near(x, a + pile.r.max())
    reach = a + pile.r[idx]
    dx = pile.dx(idx, x)
    hit = np.abs(dx) < reach * (1 - ANGLE_TOLERANCE_RAD)
    idx, contact = idx[hit], pile.z[idx[hit]] + np.sqrt(reach[hit] ** 2 - dx[hit] ** 2)
    below = contact <= z + ANGLE_TOLERANCE_RAD * a
    if not below.any() or contact[below].max() <= a:
        return a, -1
    k = int(np.argmax(np.where(below, contact, -np.inf)))
    return float(contact[k]), int(idx[k])


def _roll_hits(pile: _Pile, a: float, j: int, side: float, theta0: float) -> tuple[float, int]:
    """Rolling over grain j (its centre at angle theta from the vertical, on `side` of j), the first
    angle up to pi/2 at which the grain touches another grain (its index) or the floor (-1); (pi/2, -2)
    when it rolls off j's side without touching anything."""
    big = a + pile.r[j]
    xj, zj = pile.x[j], pile.z[j]
    idx = pile.near(xj, big + a + pile.r.max(), zj - big - a - pile.r.max())
    idx = idx[idx != j]
    ux, uz = side * pile.dx(idx, xj), pile.z[idx] - zj  # candidates in j's frame, rolling towards +ux
    dist = np.hypot(ux, uz)
    reach = a + pile.r[idx]
    # the circle of radius `big` around j meets the circle of radius `reach` around each candidate
    along = (dist**2 + big**2 - reach**2) / (2 * np.maximum(dist, 1e-300))
    h2 = big**2 - along**2
    ok = (h2 >= 0) & (dist > 0)
    base = np.arctan2(ux[ok], uz[ok])
    half = np.arccos(np.clip(along[ok] / big, -1.0, 1.0))
    angles = np.concatenate([base - half, base + half])
    owners = np.concatenate([idx[ok], idx[ok]])
    angles = np.mod(angles + math.pi, 2 * math.pi) - math.pi
    ahead = (angles > theta0 + ANGLE_TOLERANCE_RAD) & (angles <= math.pi / 2)
    best, who = math.pi / 2, -2
    if ahead.any():
        k = int(np.argmin(np.where(ahead, angles, np.inf)))
        best, who = float(angles[k]), int(owners[k])
    if zj < a:  # the floor is met where zj + big cos(theta) = a
        floor = math.acos(min(1.0, (a - zj) / big))
        if theta0 < floor <= best:
            return floor, -1
    return best, who


def _holds(pile: _Pile, x: float, z: float, j: int, k: int) -> bool:
    """Whether contacts with grains j and k hold a grain at (x, z) up: the up vector lies in the cone of
    the two contact normals."""
    normals = np.array([[-pile.dx(np.array([s]), x)[0], z - pile.z[s]] for s in (j, k)]).T
    try:
        weights = np.linalg.solve(normals, [0.0, 1.0])
    except np.linalg.LinAlgError:
        return False
    return bool((weights > 0).all())


def _place(pile: _Pile, i: int, x: float) -> None:
    """Drop grain i at x and let it fall and roll to its resting place (module doc)."""
    a = pile.r[i]
    z, j = _fall(pile, a, x, math.inf)
    for _ in range(MAX_MOVES_PER_GRAIN):
        if j == -1:
            break
        ux = -pile.dx(np.array([j]), x)[0]
        side = 1.0 if ux >= 0 else -1.0
        theta0 = math.atan2(abs(ux), z - pile.z[j])
        theta, k = _roll_hits(pile, a, j, side, theta0)
        big = a + pile.r[j]
        x, z = pile.x[j] + side * big * math.sin(theta), pile.z[j] + big * math.cos(theta)
        if k == -1 or (k >= 0 and (pile.z[k] >= z or _holds(pile, x, z, j, k))):
            break  # on the floor, or held by j and k (a k above the centre, met first, wedges it)
        if k == -2:  # off j's side: a free fall from there
            z, j = _fall(pile, a, x, z)
        else:  # k below and j not holding it: it rolls on over k, leaving j
            j = k
    else:
        raise RuntimeError(f"deposition: grain {i} found no resting place in {MAX_MOVES_PER_GRAIN} moves")
    pile.add(i, x, z)


def deposit(seed: int, count: int, mean_m: float, std_m: float, sigma: float, length_diameters: float,
            version: int = 1) -> LoosePacking:
    """`count` grains of the drop's seeded diameters deposited one at a time on the floor of a strip
    `length_diameters` <d> long, periodic in x (module doc); the box's top is a largest grain above the
    highest grain."""
    if version != 1:
        raise ValueError(f"bed.loose_packing_version: {version!r}; the deposition is version 1")
    rng, d, d_max, length = seeded_strip(seed, count, mean_m, std_m, sigma, length_diameters)
    xs = rng.uniform(0.0, length, count)
    pile = _Pile(d / 2.0, length)
    for i in range(count):
        _place(pile, i, float(xs[i]))
    return LoosePacking(d, pile.x, pile.z, length, d_max, float((pile.z + pile.r).max() + d_max))
