"""One impact at one time (paper Figures 4-6), zoomed on the crater.

* Fig. 4 -- grains as circles of their true radius, coloured by speed (:func:`draw_grains_speed`)
* Fig. 5 -- pair forces as lines between centres, log colour of |F| (:func:`draw_contact_forces`)
* Fig. 6 -- compression (fn > 0) and tension (fn < 0) chains (:func:`draw_force_chains`)

A :class:`Scene` is what one panel shows: the atoms of one snapshot, the crater :class:`Window`,
the pre-impact reference, the incident grain and, for Figures 5-6, the contacts.  Each ``draw_*``
function draws one scene into a given matplotlib Axes on a scale that can be shared between panels
(:func:`speed_scale`, :func:`force_scale`, :func:`chain_scale`); :func:`plot_scenes` puts one panel
per scene into a figure (one colour bar, one legend below, the same window size in every panel)
and writes the PNG.  ``plot_*`` take DataFrames and ``fig0*`` a run folder, each for one panel.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib import colors as mcolors
from matplotlib.cm import ScalarMappable
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..contacts import PAIR_KEYWORDS, contact_frame, read_contact_snapshots
from ..dumps import Snapshot, pair_gran_local_columns
from ..files import DUMP_FULL, DUMP_PAIRS, read_statepoint
from ..full_frames import read_full_frames
from ..plane import box_to_plane, geometry_of, to_plane
from .style import COMPRESSION_COLOUR, TENSION_COLOUR, fmt_ms, fmt_w, message_axes, new_figure, save, styled

__all__ = [
    "Window", "RunView", "Scene", "ColourScale", "WidthScale", "load_run", "crater_window", "run_window",
    "load_contacts", "run_contacts", "run_scene", "shared_window", "speed_scale", "force_scale",
    "chain_scale", "draw_grains_speed", "draw_contact_forces", "draw_force_chains", "plot_scenes",
    "plot_grains_speed", "plot_contact_forces", "plot_force_chains", "fig04_grains_speed",
    "fig05_contact_forces", "fig06_force_chains",
]

log = logging.getLogger(__name__)


# --------------------------------------------------------------------------- loading a run


@dataclass(frozen=True)
class Window:
    """Plot window around the impact point, metres.  ``xc`` is the impact point; x is
    drawn relative to it, unwrapped around it when ``length_m`` (periodic x) is given."""

    xc: float
    x0: float
    x1: float
    z0: float
    z1: float
    length_m: float | None = None

    def unwrap(self, x) -> np.ndarray:
        """x mapped to the periodic image nearest to xc (absolute metres)."""
        x = np.asarray(x, dtype=float)
        if not self.length_m:
            return x
        L = self.length_m
        return self.xc + np.mod(x - self.xc + L / 2.0, L) - L / 2.0


@dataclass(frozen=True)
class RunView:
    """What the one-impact figures need of a run: the chosen full snapshot, the first one
    (pre-impact reference), time and run metadata."""

    run_dir: Path
    statepoint: dict
    snapshot: Snapshot
    reference: Snapshot
    time_s: float
    timestep_s: float
    d_mean_m: float | None
    target_x_m: float | None
    incident_id: int | None

    @property
    def label(self) -> str:
        return self.describe()

    def describe(self, impact_time_s: float | None = None) -> str:
        """V_in, w, time (and how long after ``impact_time_s``, if given) and run id, for a title."""
        pt = self.statepoint.get("point", {})
        parts = []
        v = pt.get("impact", {}).get("incident_velocity_m_s")
        w = pt.get("liquid", {}).get("moisture")
        if v is not None:
            parts.append(f"$V_{{in}}$ = {v:g} m/s")
        if w is not None:
            parts.append(f"w = {fmt_w(w)} kg/kg")
        after = "" if impact_time_s is None else f" ({fmt_ms(self.time_s - impact_time_s)} after impact)"
        parts.append(f"t = {fmt_ms(self.time_s)}{after}")
        parts.append(f"run {self.run_dir.name}")
        return ",  ".join(parts)


def _timestep_s(sp: dict) -> float:
    for section in ("numerics", "derived"):
        dt = sp.get(section, {}).get("timestep_s")
        if dt:
            return float(dt)
    raise KeyError("statepoint.json has no numerics.timestep_s")


def _nearest(times: Sequence[float], time_s: float | None) -> int:
    times = np.asarray(times, dtype=float)
    if time_s is None:
        return int(len(times) - 1)
    return int(np.argmin(np.abs(times - float(time_s))))


def _speed(atoms: pd.DataFrame) -> np.ndarray:
    comps = [c for c in ("vx", "vy", "vz") if c in atoms.columns]
    if not comps:
        return np.zeros(len(atoms))
    return np.sqrt(sum(atoms[c].to_numpy(dtype=float) ** 2 for c in comps))


def _guess_incident(reference: pd.DataFrame) -> int | None:
    """The incident grain when statepoint.json does not say: the one that moves fast in the
    first snapshot while the bed is at rest."""
    if reference.empty or "id" not in reference.columns:
        return None
    sp = _speed(reference)
    k = int(np.argmax(sp))
    rest = np.delete(sp, k)
    if sp[k] > 0 and (rest.size == 0 or sp[k] > 10 * max(np.median(rest), 1e-12)):
        return int(reference["id"].iloc[k])
    return None


def load_run(run_dir: Path | str, time_s: float | None = None) -> RunView:
    """Read ``dump.full`` and ``statepoint.json`` of a run; pick the snapshot nearest to
    ``time_s`` (seconds after launch, t = timestep * numerics.timestep_s; None = the last one)."""
    run_dir = Path(run_dir)
    sp = read_statepoint(run_dir)
    dt = _timestep_s(sp)
    geometry = geometry_of(sp)
    snaps = [Snapshot(timestep=s.timestep, box_m=box_to_plane(s.box_m, geometry), atoms=to_plane(s.atoms, geometry),
                      boundary=s.boundary) for s in read_full_frames(run_dir)]
    if not snaps:
        raise ValueError(f"{run_dir / DUMP_FULL}: no snapshot")
    k = _nearest([s.timestep * dt for s in snaps], time_s)
    d = sp.get("point", {}).get("grains", {}).get("diameter_mean_m")
    target = sp.get("derived", {}).get("target_x_m")
    inc = sp.get("incident", {}).get("id")
    inc = int(inc) if inc is not None else _guess_incident(snaps[0].atoms)
    return RunView(run_dir, sp, snaps[k], snaps[0], snaps[k].timestep * dt, dt,
                   float(d) if d else None, float(target) if target is not None else None, inc)


def _box_length(box_m, boundary: tuple[str, ...] = ()) -> float | None:
    if box_m is None:
        return None
    if boundary and not str(boundary[0]).startswith("p"):
        return None
    box = np.asarray(box_m, dtype=float)
    return float(box[0, 1] - box[0, 0])


def _d_from_atoms(atoms: pd.DataFrame | None) -> float:
    if atoms is not None and "radius" in atoms.columns and len(atoms):
        return float(2 * np.median(atoms["radius"].to_numpy(dtype=float)))
    return 1e-3


# --------------------------------------------------------------------------- the crater window


def _moved_grains(cur: pd.DataFrame, ref: pd.DataFrame, d: float, L: float | None):
    """(original, current) x z of the grains that moved by more than <d>/2 since ``ref``."""
    if "id" not in cur.columns or not len(cur):
        return cur.iloc[:0][["x", "z"]], cur.iloc[:0][["x", "z"]]
    m = cur[["id", "x", "z"]].merge(ref[["id", "x", "z"]], on="id", suffixes=("", "_0"))
    dx = m["x"].to_numpy() - m["x_0"].to_numpy()
    if L:
        dx = np.mod(dx + L / 2.0, L) - L / 2.0
    moved = np.hypot(dx, m["z"].to_numpy() - m["z_0"].to_numpy()) > 0.5 * d
    moved_ref = m.loc[moved, ["x_0", "z_0"]].rename(columns={"x_0": "x", "z_0": "z"})
    return moved_ref, m.loc[moved, ["x", "z"]]


def _crater_centre(moved_ref: pd.DataFrame, atoms: pd.DataFrame, box_m, L: float | None) -> float:
    """Median original x of the moved grains (circular around the periodic box), else the
    box centre, else the median x of the grains."""
    if len(moved_ref):
        xs = moved_ref["x"].to_numpy()
        if not L:
            return float(np.median(xs))
        lo = np.asarray(box_m, dtype=float)[0, 0]
        ang = (xs - lo) / L * 2 * np.pi
        c0 = lo + (np.arctan2(np.sin(ang).mean(), np.cos(ang).mean()) % (2 * np.pi)) / (2 * np.pi) * L
        return float(c0 + np.median(np.mod(xs - c0 + L / 2, L) - L / 2))
    if box_m is not None:
        return float(np.mean(np.asarray(box_m, dtype=float)[0]))
    return float(np.median(atoms["x"])) if len(atoms) else 0.0


def _bed_levels(ref: pd.DataFrame, probe: Window, half: float, box_m, fallback_depth_m: float):
    """(pre-impact surface within the window, bottom of the bed) in metres."""
    has_r = "radius" in ref and len(ref)
    rx = probe.unwrap(ref["x"]) if len(ref) else np.empty(0)
    inside = np.abs(rx - probe.xc) <= half
    tops = (ref["z"].to_numpy() + ref["radius"].to_numpy())[inside] if has_r else np.empty(0)
    surface = float(np.max(tops)) if tops.size else (float(ref["z"].max()) if len(ref) else 0.0)
    bottoms = ref["z"].to_numpy() - ref["radius"].to_numpy() if has_r else np.empty(0)
    floor = float(np.min(bottoms)) if bottoms.size else surface - fallback_depth_m
    if box_m is not None:
        floor = max(min(floor, float(np.asarray(box_m)[2, 0])), float(np.asarray(box_m)[2, 0]))
    return surface, floor


def crater_window(
    atoms: pd.DataFrame,
    *,
    reference: pd.DataFrame | None = None,
    box_m=None,
    boundary: tuple[str, ...] = (),
    center_x_m: float | None = None,
    d_mean_m: float | None = None,
    incident_id: int | None = None,
    min_width_d: float = 30.0,
    depth_d: float = 12.0,
    margin_d: float = 4.0,
) -> Window:
    """The crater region: a window around the impact point ``center_x_m`` (or, if None, the
    median original position of the grains that moved by more than <d>/2 since
    ``reference``; or the box centre), wide enough for the moved bed grains (at least
    ``min_width_d`` <d>, at most the box), from ``depth_d`` <d> below the pre-impact surface
    (deeper if grains moved deeper) up to the highest moved grain, the height capped so
    that the window is at most about as tall as wide.  The incident grain is left out (it
    may fly far away after the rebound)."""
    d = d_mean_m or _d_from_atoms(atoms)
    L = _box_length(box_m, boundary)
    ref = reference if reference is not None else atoms
    cur = atoms
    if incident_id is not None and "id" in atoms.columns:
        ref, cur = ref[ref["id"] != incident_id], cur[cur["id"] != incident_id]
    moved_ref, moved_cur = (_moved_grains(cur, ref, d, L) if reference is not None
                            else (cur.iloc[:0][["x", "z"]], cur.iloc[:0][["x", "z"]]))
    if center_x_m is None:
        center_x_m = _crater_centre(moved_ref, atoms, box_m, L)
    probe = Window(center_x_m, 0, 0, 0, 0, L)
    half = 0.5 * min_width_d * d
    pts = pd.concat([moved_ref, moved_cur])
    if len(pts):
        half = max(half, float(np.max(np.abs(probe.unwrap(pts["x"]) - center_x_m))) + margin_d * d)
    if L:
        half = min(half, L / 2.0)
    surface, floor = _bed_levels(ref, probe, half, box_m, depth_d * d)
    z0 = surface - depth_d * d
    if len(pts):
        z0 = min(z0, float(pts["z"].min()) - margin_d * d)
    z0 = max(z0, floor)
    z1 = surface + margin_d * d
    if len(moved_cur):
        sel = np.abs(probe.unwrap(moved_cur["x"]) - center_x_m) <= half
        if sel.any():
            z1 = max(z1, float(moved_cur["z"].to_numpy()[sel].max()) + margin_d * d)
    z1 = min(z1, z0 + 1.1 * 2 * half)
    return Window(center_x_m, center_x_m - half, center_x_m + half, z0, z1, L)


def run_window(view: RunView) -> Window:
    """The crater window of a run's chosen snapshot, centred on its impact point."""
    return crater_window(view.snapshot.atoms, reference=view.reference.atoms, box_m=view.snapshot.box_m,
                         boundary=view.snapshot.boundary, center_x_m=view.target_x_m, d_mean_m=view.d_mean_m,
                         incident_id=view.incident_id)


def shared_window(windows: Sequence[Window]) -> list[Window]:
    """The windows made the same size (the widest half-width, the union of the heights), each
    around its own impact point, so that panels side by side are on one scale."""
    half = max(0.5 * (w.x1 - w.x0) for w in windows)
    z0, z1 = min(w.z0 for w in windows), max(w.z1 for w in windows)
    return [replace(w, x0=w.xc - half, x1=w.xc + half, z0=z0, z1=z1) for w in windows]


# --------------------------------------------------------------------------- contacts


def load_contacts(pairs_path: Path | str, time_s: float | None, timestep_s: float,
                  columns: Sequence[str] | None = None,
                  geometry: str = "monolayer") -> tuple[pd.DataFrame, float, float | None] | None:
    """The ``dump local`` snapshot of ``pairs_path`` nearest to ``time_s`` as a
    :func:`contact_frame`, with its time and periodic box length; None if the file is
    missing or empty.  Columns: ``columns`` if given; else the header names, replaced by
    :data:`PAIR_KEYWORDS`' names when the header only has ``c_ID[k]`` and the count fits."""
    pairs_path = Path(pairs_path)
    if not pairs_path.exists():
        return None
    snaps = read_contact_snapshots(pairs_path, columns)
    if not snaps:
        return None
    snap = snaps[_nearest([s.timestep * timestep_s for s in snaps], time_s)]
    entries = snap.entries
    if columns is None and len(entries.columns) and all(re.fullmatch(r"c_\w+\[\d+\]", str(c)) for c in entries.columns):
        names = pair_gran_local_columns(PAIR_KEYWORDS)
        if len(names) != len(entries.columns):
            raise ValueError(f"{pairs_path}: {len(entries.columns)} unnamed columns; pass columns= "
                             f"(pair_gran_local_columns of the compute's keywords)")
        entries = entries.set_axis(names, axis=1)
    L = _box_length(snap.box_m, snap.boundary)
    return contact_frame(to_plane(entries, geometry), L), snap.timestep * timestep_s, L


def run_contacts(run_dir: Path | str, view: RunView, pairs_path=None, columns=None):
    """:func:`load_contacts` of a run at its view's time (``dump.pairs`` unless ``pairs_path``);
    None, with a logged warning, when the run has no pair dump."""
    pairs_path = Path(pairs_path) if pairs_path is not None else Path(run_dir) / DUMP_PAIRS
    got = load_contacts(pairs_path, view.time_s, view.timestep_s, columns, geometry_of(view.statepoint))
    if got is None:
        log.warning("%s: no pair dump (%s): contact-force figures skipped", run_dir, pairs_path.name)
    return got


def _contacts_window(contacts: pd.DataFrame, atoms: pd.DataFrame | None, window: Window | None) -> Window:
    if window is not None:
        return window
    if atoms is not None and len(atoms):
        return crater_window(atoms)
    xs = np.concatenate([contacts["x1"], contacts["x2"]]) if len(contacts) else np.array([0.0, 1e-3])
    zs = np.concatenate([contacts["z1"], contacts["z2"]]) if len(contacts) else np.array([0.0, 1e-3])
    pad = 0.05 * max(np.ptp(xs), np.ptp(zs), 1e-6)
    xc = float(np.mean([xs.min(), xs.max()]))
    return Window(xc, xs.min() - pad, xs.max() + pad, zs.min() - pad, zs.max() + pad)


# --------------------------------------------------------------------------- scenes and scales


@dataclass(frozen=True)
class Scene:
    """One panel of Figures 4-6.  ``title`` heads the panel; ``name`` (e.g. "w = 0.03")
    prefixes its notes in the legend of a figure with several panels."""

    window: Window
    atoms: pd.DataFrame | None = None
    reference: pd.DataFrame | None = None
    incident_id: int | None = None
    d_mean_m: float | None = None
    contacts: pd.DataFrame | None = None
    title: str | None = None
    name: str | None = None

    @property
    def d(self) -> float:
        return self.d_mean_m or _d_from_atoms(self.atoms)


@dataclass(frozen=True)
class ColourScale:
    """A colour scale shared by the panels of a figure (one colour bar)."""

    norm: mcolors.Normalize
    cmap: str
    label: str
    extend: str = "neither"
    note: str | None = None  # said once in the legend (e.g. what the lowest colour holds)

    def mappable(self) -> ScalarMappable:
        return ScalarMappable(norm=self.norm, cmap=self.cmap)


@dataclass(frozen=True)
class WidthScale:
    """Line width against log |fn|, shared by the panels of Figure 6."""

    fmin: float = 1.0
    decades: float = 1e-12

    def widths(self, mag: np.ndarray) -> np.ndarray:
        m = np.clip(mag, self.fmin, None)
        return 0.5 + 1.6 * np.clip((np.log10(m) - np.log10(self.fmin)) / self.decades, 0, 1)


@dataclass
class PanelArt:
    """What a panel adds to the figure's legend: generic handles (shared by all panels, one
    entry each) and notes about this panel."""

    handles: list = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _in_view(atoms: pd.DataFrame | None, window: Window):
    """x (unwrapped), z, r of the atoms and the mask of those touching the window."""
    if atoms is None or not len(atoms):
        e = np.empty(0)
        return e, e, e, np.zeros(0, bool)
    x = window.unwrap(atoms["x"].to_numpy(dtype=float))
    z, r = atoms["z"].to_numpy(dtype=float), atoms["radius"].to_numpy(dtype=float)
    vis = (x + r >= window.x0) & (x - r <= window.x1) & (z + r >= window.z0) & (z - r <= window.z1)
    return x, z, r, vis


def _is_incident(scene: Scene) -> np.ndarray:
    n = 0 if scene.atoms is None else len(scene.atoms)
    if scene.incident_id is None or not n:
        return np.zeros(n, bool)
    return scene.atoms["id"].to_numpy() == scene.incident_id


def speed_scale(scenes: Sequence[Scene]) -> ColourScale:
    """0 to the fastest bed grain in view in any scene (the incident grain, usually much faster,
    is left out: the colour bar is then open-ended)."""
    vmax, vtop = None, 0.0
    for sc in scenes:
        _, _, _, vis = _in_view(sc.atoms, sc.window)
        if vis.any():
            speed = _speed(sc.atoms)
            bed = vis & ~_is_incident(sc)
            vmax = max(vmax or 0.0, float(speed[bed].max()) if bed.any() else float(speed[vis].max()))
            vtop = max(vtop, float(speed[vis].max()))
    vmax = 1.0 if vmax is None else vmax
    if not np.isfinite(vmax) or vmax <= 0:
        vmax = 1e-3
    return ColourScale(mcolors.Normalize(0.0, vmax), "viridis", "grain speed |v|  (m/s)",
                       "max" if vtop > vmax * 1.0001 else "neither")


def _segments(contacts: pd.DataFrame, window: Window) -> tuple[np.ndarray, np.ndarray]:
    """(n, 2, 2) segments in mm relative to xc, and a mask of those touching the window."""
    x1 = window.unwrap(contacts["x1"].to_numpy(float))
    dx = contacts["x2"].to_numpy(float) - contacts["x1"].to_numpy(float)
    if window.length_m:
        L = window.length_m
        dx = np.mod(dx + L / 2.0, L) - L / 2.0
    x2 = x1 + dx
    z1, z2 = contacts["z1"].to_numpy(float), contacts["z2"].to_numpy(float)
    inside = (
        (np.maximum(x1, x2) >= window.x0) & (np.minimum(x1, x2) <= window.x1)
        & (np.maximum(z1, z2) >= window.z0) & (np.minimum(z1, z2) <= window.z1)
    )
    seg = np.stack([np.column_stack([(x1 - window.xc) * 1e3, z1 * 1e3]),
                    np.column_stack([(x2 - window.xc) * 1e3, z2 * 1e3])], axis=1)
    return seg, inside


def _forces_in_view(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segments, |F| and fn of the scene's contacts that touch the window (finite ones)."""
    c = scene.contacts
    if c is None or not len(c):
        e = np.empty(0)
        return np.empty((0, 2, 2)), e, e
    seg, inside = _segments(c, scene.window)
    fn = c["fn"].to_numpy(float)
    fabs = (c["f_abs"] if "f_abs" in c.columns else c["fn"].abs()).to_numpy(float)
    ok = inside & np.isfinite(fabs)
    return seg[ok], fabs[ok], fn[ok]


def force_scale(scenes: Sequence[Scene], dynamic_range: float = 1e5) -> ColourScale:
    """Log |F| from ``dynamic_range`` below the largest force in view of any scene (or the
    weakest force, if stronger) up to the largest; weaker forces get the lowest colour."""
    pos = np.concatenate([f[f > 0] for f in (_forces_in_view(sc)[1] for sc in scenes)] + [np.empty(0)])
    label = "pair force magnitude |F|  (N, log scale)"
    if not pos.size:
        return ColourScale(mcolors.LogNorm(1e-6, 1e-3), "plasma_r", label)
    vmax = float(pos.max())
    vmin = max(float(pos.min()), vmax / dynamic_range)
    if vmin >= vmax:
        vmin = vmax / 10.0
    below = float(pos.min()) < vmin
    return ColourScale(mcolors.LogNorm(vmin=vmin, vmax=vmax), "plasma_r", label, "min" if below else "neither",
                       f"forces below {vmin:.2e} N get the lowest colour" if below else None)


def chain_scale(scenes: Sequence[Scene]) -> WidthScale:
    """Line widths over five decades below the largest |fn| in view of any scene."""
    mag = np.concatenate([np.abs(fn[fn != 0]) for fn in (_forces_in_view(sc)[2] for sc in scenes)] + [np.empty(0)])
    mag = mag[np.isfinite(mag)]
    if not mag.size:
        return WidthScale()
    fmax = float(mag.max())
    fmin = max(float(mag.min()), fmax / 1e5)
    return WidthScale(fmin, max(np.log10(fmax / fmin), 1e-12))


# --------------------------------------------------------------------------- drawing one panel


def _frame_axes(ax, window: Window) -> None:
    """Equal-aspect side view of the window, mm relative to the impact point."""
    ax.set_aspect("equal")
    ax.set_xlim((window.x0 - window.xc) * 1e3, (window.x1 - window.xc) * 1e3)
    ax.set_ylim(window.z0 * 1e3, window.z1 * 1e3)
    ax.set_xlabel(r"$x - x_{impact}$  (mm)")
    ax.set_ylabel(r"height $z$  (mm)")


def _circles(ax, x, z, r, window: Window, **style) -> EllipseCollection:
    """Grains as circles of their true radius (mm, relative to the impact point)."""
    d = 2 * np.asarray(r) * 1e3
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy",
                             offsets=np.column_stack([(np.asarray(x) - window.xc) * 1e3, np.asarray(z) * 1e3]),
                             offset_transform=ax.transData, **style)
    ax.add_collection(coll)
    return coll


def _faint_grains(ax, scene: Scene) -> None:
    x, z, r, vis = _in_view(scene.atoms, scene.window)
    if vis.any():
        _circles(ax, x[vis], z[vis], r[vis], scene.window, facecolors="0.96", edgecolors="0.82",
                 linewidths=0.3, zorder=1)


def _pre_impact_surface(ax, scene: Scene) -> list:
    """Dashed line: top of the bed before the impact (highest grain top within <d>); returns
    its legend handle (empty without a reference)."""
    ref, window = scene.reference, scene.window
    if ref is None:
        return []
    if scene.incident_id is not None and "id" in ref.columns:
        ref = ref[ref["id"] != scene.incident_id]
    if len(ref) < 2 or "radius" not in ref.columns:
        return []
    x = window.unwrap(ref["x"].to_numpy())
    top = ref["z"].to_numpy() + ref["radius"].to_numpy()
    grid = np.linspace(window.x0, window.x1, 200)
    near = np.abs(x[None, :] - grid[:, None]) <= scene.d
    z = np.where(near, top[None, :], -np.inf).max(axis=1)
    if not np.isfinite(z).any():
        return []
    z[~np.isfinite(z)] = np.nan
    ax.plot((grid - window.xc) * 1e3, z * 1e3, color="0.25", linestyle="--", linewidth=1.0, zorder=4)
    return [Line2D([], [], color="0.25", linestyle="--", linewidth=1.0, label="surface before impact")]


def _incident_grain(ax, scene: Scene, x, z, r, vis, speed) -> PanelArt:
    """Red outline on the incident grain, or where it is when out of view."""
    is_inc = _is_incident(scene)
    if not is_inc.any():
        return PanelArt()
    k, w = int(np.nonzero(is_inc)[0][0]), scene.window
    if not vis[k]:
        return PanelArt(notes=[f"incident grain out of view: x − x$_{{impact}}$ = {(x[k] - w.xc) * 1e3:.3g} mm, "
                               f"z = {z[k] * 1e3:.3g} mm, |v| = {speed[k]:.2g} m/s"])
    _circles(ax, [x[k]], [z[k]], [r[k]], w, facecolors="none", edgecolors="red", linewidths=1.8, zorder=5)
    handle = Line2D([], [], marker="o", linestyle="none", markerfacecolor="none", markeredgecolor="red",
                    markeredgewidth=1.8, label="incident grain")
    return PanelArt([handle], [f"incident grain at {speed[k]:.2g} m/s"])


def draw_grains_speed(ax, scene: Scene, scale: ColourScale | None = None) -> PanelArt:
    """Paper Fig. 4 into ``ax``: the grains of one snapshot as circles of their true radius
    (the monolayer seen from the side, x horizontal, z up), coloured by their speed |v| on
    ``scale`` (default: :func:`speed_scale` of this scene), zoomed on the crater; the dashed
    line is the bed surface before the impact, the incident grain has a red outline."""
    scale = scale or speed_scale([scene])
    _frame_axes(ax, scene.window)
    x, z, r, vis = _in_view(scene.atoms, scene.window)
    speed = _speed(scene.atoms) if scene.atoms is not None else np.empty(0)
    if vis.any():
        coll = _circles(ax, x[vis], z[vis], r[vis], scene.window, cmap=scale.cmap, norm=scale.norm,
                        edgecolors="0.15", linewidths=0.25, zorder=2)
        coll.set_array(speed[vis])
    else:
        message_axes(ax, "no grain in this window")
    art = PanelArt(_pre_impact_surface(ax, scene))
    inc = _incident_grain(ax, scene, x, z, r, vis, speed)
    art.handles += inc.handles
    art.notes += inc.notes
    w = scene.window
    above = int(np.sum(~_is_incident(scene) & (z - r > w.z1) & (x + r >= w.x0) & (x - r <= w.x1)))
    if above:
        art.notes.append(f"{above} grain{'s' if above != 1 else ''} above the view")
    return art


def draw_contact_forces(ax, scene: Scene, scale: ColourScale | None = None) -> PanelArt:
    """Paper Fig. 5 into ``ax``: every pair force as a line between the two centres, coloured
    by its magnitude |F| (N) on the log ``scale`` (default: :func:`force_scale` of this scene),
    stronger forces on top and slightly thicker; the atoms as faint outlines."""
    scale = scale or force_scale([scene])
    _frame_axes(ax, scene.window)
    _faint_grains(ax, scene)
    seg, fabs, _ = _forces_in_view(scene)
    pos = fabs > 0
    if not pos.any():
        message_axes(ax, "no contact force in this window at this time")
        return PanelArt()
    vmin, vmax = scale.norm.vmin, scale.norm.vmax
    order = np.argsort(fabs)
    f = np.clip(fabs[order], vmin, None)
    frac = np.clip((np.log10(f) - np.log10(vmin)) / max(np.log10(vmax / vmin), 1e-12), 0, 1)
    lc = LineCollection(seg[order], cmap=scale.cmap, norm=scale.norm, linewidths=0.6 + 1.8 * frac,
                        zorder=3, capstyle="round")
    lc.set_array(f)
    ax.add_collection(lc)
    return PanelArt(notes=[f"{fabs.size} pair forces in view, |F| from {float(fabs[pos].min()):.2e} "
                           f"to {float(fabs.max()):.2e} N"])


def draw_force_chains(ax, scene: Scene, scale: WidthScale | None = None) -> PanelArt:
    """Paper Fig. 6 into ``ax``: force chains split by the sign of the normal force,
    compression (fn > 0, grains pressed together) and tension (fn < 0, a stretched liquid
    bridge pulling two grains together, possibly without contact), in two contrasting
    colours; line width grows with log |fn| on ``scale`` (default: :func:`chain_scale`)."""
    scale = scale or chain_scale([scene])
    _frame_axes(ax, scene.window)
    _faint_grains(ax, scene)
    seg, _, fn = _forces_in_view(scene)
    art, counts = PanelArt(), []
    for sign, colour, name in ((1, COMPRESSION_COLOUR, "compression"), (-1, TENSION_COLOUR, "tension")):
        sel = np.sign(fn) == sign
        if sel.any():
            ax.add_collection(LineCollection(seg[sel], colors=colour, linewidths=scale.widths(np.abs(fn[sel])),
                                             zorder=3 if sign > 0 else 4, capstyle="round"))
            n = int(sel.sum())
            counts.append(f"{name}: {n} pair{'s' if n != 1 else ''}, max |f$_n$| {np.abs(fn[sel]).max():.2e} N")
        else:
            counts.append(f"{name}: none")
        art.handles.append(Line2D([], [], color=colour, linewidth=2.2, label=(
            "compression, $f_n$ > 0" if sign > 0 else "tension, $f_n$ < 0 (liquid bridges)")))
    if not (np.isfinite(fn) & (fn != 0)).any():
        message_axes(ax, "no contact force in this window at this time")
    art.notes.append("; ".join(counts))
    return art


# --------------------------------------------------------------------------- the figure


@dataclass(frozen=True)
class _Kind:
    heading: str
    draw: Callable[[Any, Scene, Any], PanelArt]
    scale: Callable[[Sequence[Scene]], Any]
    colourbar_w: float  # inches the colour bar takes


KINDS: dict[str, _Kind] = {
    "grains_speed": _Kind("Fig. 4 analogue: grains coloured by speed", draw_grains_speed, speed_scale, 1.6),
    "contact_forces": _Kind("Fig. 5 analogue: contact forces between grain centres", draw_contact_forces,
                            force_scale, 1.6),
    "force_chains": _Kind("Fig. 6 analogue: compression and tension force chains", draw_force_chains,
                          chain_scale, 0.4),
}


def _layout(n: int, window: Window, colourbar_w: float) -> tuple[int, int, tuple[float, float]]:
    """Rows, columns and figure size: one panel as the window is; several stacked when the
    window is flat (wider than tall), else two side by side per row."""
    aspect = (window.z1 - window.z0) / max(window.x1 - window.x0, 1e-30)
    if n == 1:
        return 1, 1, (8.6, float(np.clip((8.6 - colourbar_w) * aspect + 1.3, 3.0, 9.0)))
    ncols = 1 if aspect < 0.75 else 2
    nrows = math.ceil(n / ncols)
    width = 8.6 if ncols == 1 else 12.0
    panel_w = (width - colourbar_w - 0.8 * ncols) / ncols
    height = nrows * (panel_w * aspect + 0.75) + 1.2 + 0.22 * (n + 2)
    return nrows, ncols, (width, float(np.clip(height, 3.0, 24.0)))


def _panel_axes(fig: Figure, n: int, nrows: int, ncols: int) -> list:
    """n axes on a grid sharing x and y; the unused cells hidden, tick labels and axis labels
    only on the outer panels."""
    grid = fig.subplots(nrows, ncols, squeeze=False, sharex=True, sharey=True).ravel()
    for ax in grid[n:]:
        ax.set_visible(False)
    return list(grid[:n])


def _outer_labels(axes: list, ncols: int) -> None:
    n = len(axes)
    for i, ax in enumerate(axes):
        bottom, left = i + ncols >= n, i % ncols == 0
        ax.tick_params(labelbottom=bottom, labelleft=left)
        if not bottom:
            ax.set_xlabel("")
        if not left:
            ax.set_ylabel("")


def _legend_below(fig: Figure, scenes: Sequence[Scene], arts: Sequence[PanelArt], note: str | None) -> None:
    """One legend under the panels, outside the pictures so that it never hides a grain: each
    generic handle once, then the notes of each panel (prefixed by its name when there are
    several) as handle-less entries; constrained layout makes room for it."""
    handles, seen = [], set()
    for h in (h for a in arts for h in a.handles):
        if h.get_label() not in seen:
            seen.add(h.get_label())
            handles.append(h)
    for sc, art in zip(scenes, arts):
        prefix = f"{sc.name}: " if len(scenes) > 1 and sc.name else ""
        handles += [Line2D([], [], linestyle="none", label=prefix + t) for t in art.notes]
    if note:
        handles.append(Line2D([], [], linestyle="none", label=note))
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncol=1, frameon=False, fontsize=9.5,
                   handletextpad=0.6, borderaxespad=0.2)


def plot_scenes(kind: str, scenes: Sequence[Scene], out_path: Path | str, *, title: str | None = None,
                scale: Any = None) -> Path:
    """Figure 4, 5 or 6 (``kind``: a key of :data:`KINDS`) with one panel per scene, all on one
    scale (``scale``, default shared over the scenes: one colour bar) and in windows of one size,
    each titled with its scene's title; ``title`` is the common part (figure title).  One scene
    gives the single-panel figure.  Writes the PNG and returns its path."""
    spec = KINDS[kind]
    scenes = list(scenes)
    if len(scenes) > 1:
        scenes = [replace(sc, window=w) for sc, w in zip(scenes, shared_window([sc.window for sc in scenes]))]
    scale = scale if scale is not None else spec.scale(scenes)
    nrows, ncols, size = _layout(len(scenes), scenes[0].window, spec.colourbar_w)
    with styled():
        fig = new_figure(size)
        axes = _panel_axes(fig, len(scenes), nrows, ncols)
        arts = [spec.draw(ax, sc, scale) for ax, sc in zip(axes, scenes)]
        if len(scenes) == 1:
            axes[0].set_title(spec.heading + (f"\n{scenes[0].title}" if scenes[0].title else ""), fontsize=11.5)
        else:
            fig.suptitle(spec.heading + (f"\n{title}" if title else ""), fontsize=12.5)
            for ax, sc in zip(axes, scenes):
                ax.set_title(sc.title or "", fontsize=10.5)
            _outer_labels(axes, ncols)
        if isinstance(scale, ColourScale):
            cb = fig.colorbar(scale.mappable(), ax=axes, extend=scale.extend, shrink=0.9, pad=0.02)
            cb.set_label(scale.label)
        _legend_below(fig, scenes, arts, getattr(scale, "note", None))
        return save(fig, out_path, tight=True)


# --------------------------------------------------------------------------- one panel from frames or a run


def plot_grains_speed(atoms: pd.DataFrame, out_path: Path | str, *, window: Window | None = None,
                      reference: pd.DataFrame | None = None, incident_id: int | None = None,
                      d_mean_m: float | None = None, box_m=None, title: str | None = None) -> Path:
    """Paper Fig. 4 (:func:`draw_grains_speed`) of one snapshot as a PNG.  It shows the crater
    left by the impact and the ejected grains in the air (the paper: the crater is wide and
    shallow on dry sand, smaller and slightly deeper on wet sand, and fewer grains are ejected).
    The colour scale runs from 0 to the fastest bed grain in view; the incident grain is
    usually much faster, so the colour bar is open-ended.  When it is outside the window its
    position and speed are given below.  ``window`` default: :func:`crater_window`."""
    d = d_mean_m or _d_from_atoms(atoms)
    if window is None:
        window = crater_window(atoms, reference=reference, box_m=box_m, d_mean_m=d, incident_id=incident_id)
    scene = Scene(window, atoms, reference, incident_id, d, title=title)
    return plot_scenes("grains_speed", [scene], out_path)


def plot_contact_forces(contacts: pd.DataFrame, out_path: Path | str, *, window: Window | None = None,
                        atoms: pd.DataFrame | None = None, title: str | None = None,
                        dynamic_range: float = 1e5) -> Path:
    """Paper Fig. 5 (:func:`draw_contact_forces`) as a PNG.  The paper uses it to show where
    the bed resists the impact: large forces at the bottom of the bed, and on wet sand a dense
    closed ring of forces around the crater.  The colour scale spans ``dynamic_range`` below
    the largest force.  ``contacts`` is a :func:`contact_frame` (x1 z1 x2 z2 fn [f_abs])."""
    scene = Scene(_contacts_window(contacts, atoms, window), atoms, contacts=contacts, title=title)
    return plot_scenes("contact_forces", [scene], out_path, scale=force_scale([scene], dynamic_range))


def plot_force_chains(contacts: pd.DataFrame, out_path: Path | str, *, window: Window | None = None,
                      atoms: pd.DataFrame | None = None, title: str | None = None) -> Path:
    """Paper Fig. 6 (:func:`draw_force_chains`) as a PNG.  The paper finds only compression on
    dry sand and, on wet sand, long tension chains under the surface and around the crater
    that hold back the ejected grains.  The legend counts the pairs of each kind in view."""
    scene = Scene(_contacts_window(contacts, atoms, window), atoms, contacts=contacts, title=title)
    return plot_scenes("force_chains", [scene], out_path)


def run_scene(view: RunView, window: Window | None = None, contacts: tuple | None = None,
              title: str | None = None, name: str | None = None) -> Scene:
    """The scene of a run's chosen snapshot; ``contacts`` as returned by :func:`run_contacts`
    (the title then says when the pair snapshot is not at the same time)."""
    window = window or run_window(view)
    title = title or view.label
    frame = None
    if contacts is not None:
        frame, t_pairs, _ = contacts
        shown = fmt_ms(t_pairs)
        if abs(t_pairs - view.time_s) >= 0.5 * view.timestep_s and shown != fmt_ms(view.time_s):
            title += f"\n(contacts at t = {shown}: the nearest pair snapshot)"
    return Scene(window, view.snapshot.atoms, view.reference.atoms, view.incident_id, view.d_mean_m,
                 frame, title, name)


def fig04_grains_speed(run_dir: Path | str, out_path: Path | str, time_s: float | None = None,
                       window: Window | None = None) -> Path:
    """Figure 4 for one run at the full snapshot nearest to ``time_s`` (None: the last),
    zoomed on the impact point ``derived.target_x_m`` of statepoint.json (if absent, on the
    grains that moved).  See :func:`plot_grains_speed`."""
    return plot_scenes("grains_speed", [run_scene(load_run(run_dir, time_s), window)], out_path)


def _run_force_figure(kind, run_dir, out_path, time_s, pairs_path, columns, window) -> Path | None:
    """Figures 5 and 6 for one run: contacts nearest the chosen full snapshot, Figure 4's window."""
    view = load_run(run_dir, time_s)
    got = run_contacts(run_dir, view, pairs_path, columns)
    if got is None:
        return None
    return plot_scenes(kind, [run_scene(view, window, got)], out_path)


def fig05_contact_forces(run_dir: Path | str, out_path: Path | str, time_s: float | None = None,
                         pairs_path: Path | str | None = None, columns: Sequence[str] | None = None,
                         window: Window | None = None) -> Path | None:
    """Figure 5 for one run, from ``dump.pairs`` (``dump local`` of ``compute pair/gran/local``)
    at the snapshot nearest to the chosen full snapshot, in the same window as Figure 4.
    Returns None, with a logged warning, when the run has no pair dump."""
    return _run_force_figure("contact_forces", run_dir, out_path, time_s, pairs_path, columns, window)


def fig06_force_chains(run_dir: Path | str, out_path: Path | str, time_s: float | None = None,
                       pairs_path: Path | str | None = None, columns: Sequence[str] | None = None,
                       window: Window | None = None) -> Path | None:
    """Figure 6 for one run (see :func:`fig05_contact_forces` for the inputs): compression
    and tension chains.  Returns None, with a logged warning, without a pair dump."""
    return _run_force_figure("force_chains", run_dir, out_path, time_s, pairs_path, columns, window)
