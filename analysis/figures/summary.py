"""Campaign statistics against the incident speed (paper Figures 7-10) and the distribution of
ejection speeds, from ``tables/summary`` and ``tables/ejecta``.

One line per moisture content w (and per combination of any other swept setting).  Markers are
the means over the repeats of a case; a filled marker has an error bar, the 95 % confidence
interval of that mean (Student t, ``{obs}_ci95_low/high`` of the summary).  A case whose interval
cannot be estimated (fewer than :data:`analysis.tables.MIN_VALUES_FOR_INTERVAL` values: NaN
bounds, or a ``{obs}_count`` below it) is drawn as an open marker without a bar, and the legend
says so: no t-interval is ever drawn from one or two values.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.transforms import offset_copy

from ..constants import G_M_S2
from ..observables import Plot, get, names
from ..tables import MIN_VALUES_FOR_INTERVAL
from .style import SERIES_COLOURS, SERIES_MARKERS, finite, fmt_w, message_axes, new_figure, save, styled

__all__ = [
    "G_M_S2",
    "STAT_SUFFIXES",
    "OPEN_MARKER_NOTE",
    "Series",
    "extra_axes",
    "mean_diameter",
    "draw_vs_velocity",
    "plot_vs_velocity",
    "fig07_energy_ratio",
    "fig08_restitution",
    "fig09_ejection_speed",
    "fig10_ejected_number",
    "draw_ejecta_hist",
    "fig_ejecta_speed_hist",
]

STAT_SUFFIXES = ("_mean", "_std", "_sem", "_ci95_low", "_ci95_high", "_count")
OPEN_MARKER_NOTE = f"open: no interval\n(fewer than {MIN_VALUES_FOR_INTERVAL} values)"


_OBS: dict[str, Plot] = {name: get(name).plot for name in names("figures")}
"""How each observable shown in "figures" is drawn (analysis/observables/)."""


@dataclass(frozen=True)
class Series:
    """What :func:`draw_vs_velocity` drew for one line: its legend label and the number of
    points with an interval (filled marker and bar) and without (open marker, no bar)."""

    label: str
    filled: int
    open: int


# --------------------------------------------------------------------------- table helpers


def extra_axes(summary: pd.DataFrame) -> list[str]:
    """Swept settings other than V_in and w (summary columns that are not statistics)."""
    return [
        c for c in summary.columns
        if c not in ("incident_velocity", "moisture", "impacts") and not str(c).endswith(STAT_SUFFIXES)
    ]


def mean_diameter(runs: pd.DataFrame | None) -> float | None:
    """<d> of the campaign if all runs share one value (else None: no single V_in/sqrt(g<d>))."""
    if runs is None or "grains.diameter_mean_m" not in runs.columns or runs.empty:
        return None
    vals = finite(runs["grains.diameter_mean_m"])
    vals = np.unique(vals[np.isfinite(vals)])
    if vals.size == 0:
        return None
    if vals.size > 1 and (vals.max() - vals.min()) > 1e-9 * vals.max():
        return None
    return float(vals[0])


def _with_intervals(summary: pd.DataFrame, obs: str) -> pd.DataFrame:
    """The summary with float columns _mean, _lo, _hi; the bounds NaN where the interval cannot
    be estimated (missing, or fewer than MIN_VALUES_FOR_INTERVAL values behind the mean)."""
    s = summary.copy()
    s["incident_velocity"] = finite(s["incident_velocity"])
    s["moisture"] = finite(s["moisture"])
    nan = np.full(len(s), np.nan)
    s["_mean"] = finite(s[f"{obs}_mean"])
    s["_lo"] = finite(s[f"{obs}_ci95_low"]) if f"{obs}_ci95_low" in s else nan
    s["_hi"] = finite(s[f"{obs}_ci95_high"]) if f"{obs}_ci95_high" in s else nan
    if f"{obs}_count" in s:
        few = ~(finite(s[f"{obs}_count"]) >= MIN_VALUES_FOR_INTERVAL)
        s.loc[few, ["_lo", "_hi"]] = np.nan
    return s


# --------------------------------------------------------------------------- Figures 7-10


def _velocity_axis(ax, v: np.ndarray) -> float:
    """x limits and ticks (the V_in values themselves when few); returns the sideways step
    that keeps the bars of different lines at one V_in apart."""
    v = v[np.isfinite(v)]
    vmin, vmax = (float(v.min()), float(v.max())) if v.size else (0.0, 8.0)
    span = vmax - vmin
    pad = 0.06 * span if span > 0 else max(0.5, 0.2 * abs(vmax))
    ax.set_xlim(max(0.0, vmin - pad) if vmin >= 0 else vmin - pad, vmax + pad)
    distinct = np.unique(np.round(v, 9))
    if 0 < distinct.size <= 12:
        ax.set_xticks(distinct)
        ax.set_xticklabels([f"{x:g}" for x in distinct])
    return (span if span > 0 else 2 * pad) * 0.012


def _series_label(key: tuple, extra: list[str]) -> str:
    """w, then the values of the other swept settings in the order the legend title names them."""
    return ", ".join([fmt_w(key[0])] + ["–" if isinstance(v, float) and math.isnan(v) else f"{v}" for v in key[1:]])


def _draw_series(ax, g: pd.DataFrame, dx: float, colour: str, marker: str, label: str) -> Series:
    """One line: filled markers with bars where there is an interval, open markers without."""
    x = g["incident_velocity"].to_numpy() + dx
    y, lo, hi = (g[c].to_numpy() for c in ("_mean", "_lo", "_hi"))
    has_y = np.isfinite(y)
    bar = has_y & np.isfinite(lo) & np.isfinite(hi)
    bare = has_y & ~bar
    ax.plot(x, y, color=colour, linewidth=1.6, zorder=3)  # NaN rows break the line at a missing case
    ax.plot(x[bar], y[bar], linestyle="none", color=colour, marker=marker, markersize=6.5, zorder=4)
    ax.plot(x[bare], y[bare], linestyle="none", marker=marker, markersize=6.5, markerfacecolor="white",
            markeredgecolor=colour, markeredgewidth=1.5, zorder=4)
    if bar.any():
        yerr = np.clip(np.vstack([y[bar] - lo[bar], hi[bar] - y[bar]]), 0.0, None)
        ax.errorbar(x[bar], y[bar], yerr=yerr, fmt="none", ecolor=colour, elinewidth=1.2,
                    capsize=3.5, capthick=1.2, zorder=2)
    return Series(label, int(bar.sum()), int(bare.sum()))


def _draw_all_series(ax, s: pd.DataFrame, extra: list[str], step: float) -> tuple[list, list[Series]]:
    """Every line of the summary; returns the legend handles and what was drawn per line."""
    groups = list(s.groupby(["moisture"] + extra, sort=True, dropna=False))
    offsets = (np.arange(len(groups)) - (len(groups) - 1) / 2.0) * step
    handles, drawn = [], []
    for k, (key, g) in enumerate(groups):
        key = key if isinstance(key, tuple) else (key,)
        g = g.sort_values("incident_velocity")
        g = g[np.isfinite(g["incident_velocity"].to_numpy())]
        label = _series_label(key, extra)
        colour, marker = SERIES_COLOURS[k % len(SERIES_COLOURS)], SERIES_MARKERS[k % len(SERIES_MARKERS)]
        if not np.isfinite(g["_mean"].to_numpy()).any():
            label += " (no data)"
            drawn.append(Series(label, 0, 0))
        else:
            drawn.append(_draw_series(ax, g, offsets[k], colour, marker, label))
        handles.append(Line2D([], [], color=colour, marker=marker, markersize=6.5, linewidth=1.6, label=label))
    return handles, drawn


def _key_handles(ax, drawn: list[Series]) -> list:
    """Legend entries that explain the markers: filled with bar, open without."""
    handles = []
    if any(d.filled for d in drawn):
        h = ax.errorbar([], [], yerr=[], fmt="o", color="0.3", capsize=3.5, markersize=5)
        h.set_label("mean ± 95% CI\n(over repeats)")
        handles.append(h)
    if any(d.open for d in drawn):
        handles.append(Line2D([], [], linestyle="none", marker="o", markersize=6, markerfacecolor="white",
                              markeredgecolor="0.3", markeredgewidth=1.5, label=OPEN_MARKER_NOTE))
    return handles


def _legend(ax, handles: list, extra: list[str]) -> None:
    """Right of the axes; below them when other swept settings make the labels long."""
    if not extra:
        ax.legend(handles=handles, title="w (kg/kg)", loc="upper left", bbox_to_anchor=(1.02, 1.0),
                  borderaxespad=0.0, frameon=False)
        return
    below = offset_copy(ax.transAxes, fig=ax.figure, y=-48, units="points")  # under the x label
    ax.legend(handles=handles, title="w (kg/kg), " + ", ".join(c.split(".")[-1] for c in extra),
              loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below, borderaxespad=0.0,
              frameon=False)


def _y_limits(ax, s: pd.DataFrame, spec: Plot) -> list:
    """From 0 for counts and speeds (or when autoscale dips below 0 without need); the reference
    line (P = 1) when the data come near it.  Returns its legend handle, if drawn."""
    low = np.where(np.isfinite(s["_lo"]), s["_lo"], s["_mean"])
    handles = []
    if spec.reference is not None and np.isfinite(np.nanmin(low)) and np.nanmin(low) < 3 * spec.reference[0]:
        ref, label = spec.reference
        ax.axhline(ref, color="0.5", linestyle="--", linewidth=1.0, zorder=1)
        handles.append(Line2D([], [], color="0.5", linestyle="--", linewidth=1.0, label=label))
    bottom, top = ax.get_ylim()
    if spec.zero_baseline or (bottom < 0 <= np.nanmin(low)):
        ax.set_ylim(0.0, top if top > 0 else 1.0)
    return handles


def _top_axis(ax, d_mean_m: float | None) -> None:
    """Top axis of the dimensionless speed V_in / sqrt(g <d>) (paper Fig. 7)."""
    if d_mean_m is None or d_mean_m <= 0:
        return
    scale = math.sqrt(G_M_S2 * d_mean_m)
    sec = ax.secondary_xaxis("top", functions=(lambda v: v / scale, lambda u: u * scale))
    sec.set_xlabel(r"$V_{in}/\sqrt{g\langle d\rangle}$  (–),  $\langle d\rangle$ = "
                   f"{d_mean_m * 1e3:.3g} mm", fontsize=11)


def draw_vs_velocity(ax, summary: pd.DataFrame | None, obs: str, *, d_mean_m: float | None = None,
                     ylabel: str | None = None) -> list[Series]:
    """Draw the mean of ``obs`` per case against V_in into ``ax``, one line per moisture w (see
    the module docstring for markers and bars); lines of different w are shifted sideways a
    little so that their bars do not hide each other.  With ``d_mean_m`` a top axis gives
    V_in / sqrt(g <d>).  Returns what was drawn per line (empty: nothing to draw)."""
    spec = _OBS.get(obs, Plot(obs, obs, zero_baseline=False))
    ax.set_xlabel(r"incident speed $V_{in}$  (m/s)")
    ax.set_ylabel(ylabel or spec.ylabel)
    if summary is None or summary.empty or not {"incident_velocity", "moisture", f"{obs}_mean"} <= set(summary):
        message_axes(ax, "no finished impacts in the summary" if summary is None or summary.empty
                     else f"the summary has no column {obs}_mean")
        ax.set_xlim(0, 8)
        return []
    extra = extra_axes(summary)
    s = _with_intervals(summary, obs)
    step = _velocity_axis(ax, s["incident_velocity"].to_numpy(dtype=float))
    handles, drawn = _draw_all_series(ax, s, extra, step)
    if any(d.filled or d.open for d in drawn):
        handles += _key_handles(ax, drawn) + _y_limits(ax, s, spec)
    else:
        message_axes(ax, f"no finite value of {obs} in any case")
        ax.set_ylim(0, 1)
        ax.set_yticks([])
    _legend(ax, handles, extra)
    ax.grid(True, color="0.9", linewidth=0.8, zorder=0)
    ax.set_axisbelow(True)
    _top_axis(ax, d_mean_m)
    return drawn


def plot_vs_velocity(
    summary: pd.DataFrame,
    obs: str,
    out_path: Path | str,
    *,
    d_mean_m: float | None = None,
    ylabel: str | None = None,
    title: str | None = None,
) -> Path:
    """Mean of ``obs`` per case against the incident speed V_in, one line per moisture w, as a
    PNG (:func:`draw_vs_velocity` on a figure of its own).  Error bars: the 95 % confidence
    interval of the mean over the repeats, as the paper shows the spread of its 10 repeats in
    Figs. 8-10; open markers: no interval (fewer than 3 values).  When the summary has other
    swept settings besides V_in and w, each combination is its own line."""
    spec = _OBS.get(obs, Plot(obs, obs, zero_baseline=False))
    extra = extra_axes(summary) if summary is not None and len(summary) else []
    lines = summary.groupby(["moisture"] + extra, dropna=False).ngroups if extra else 0
    with styled():
        fig = new_figure((7.6, 5.6 + 0.3 * lines) if extra else (7.6, 4.8))
        fig.suptitle(title or spec.title)
        draw_vs_velocity(fig.add_subplot(), summary, obs, d_mean_m=d_mean_m, ylabel=ylabel)
        return save(fig, out_path)


def fig07_energy_ratio(summary: pd.DataFrame, out_path: Path | str, d_mean_m: float | None = None) -> Path:
    """Paper Fig. 7: energy ratio P = m_in V_in^2 / sum_i m_i V_i^2 (kinetic energy of the
    incident grain before the impact over that of all grains at the end) against V_in, per w.
    P > 1 measures the dissipation; the paper finds wet beds dissipate more at low V_in and
    less at high V_in (the incident grain bounces off the harder wet surface).  Impacts whose bed
    is at rest at t_end (no grain faster than the run's speed at rest) have no P
    (analysis.splash.energy_ratio) and do not enter the mean: they
    are the most dissipative ones, so a mean over fewer impacts than the case has is a low one.  Top
    axis: V_in/sqrt(g<d>) as in the paper."""
    return plot_vs_velocity(summary, "energy_ratio", out_path, d_mean_m=d_mean_m)


def fig08_restitution(summary: pd.DataFrame, out_path: Path | str, d_mean_m: float | None = None) -> Path:
    """Paper Fig. 8: restitution coefficient e_r (rebound speed / impact speed) of the incident
    grain against V_in, per w, with 95 % intervals.  The paper has e_r = 0.5-0.6 on dry sand,
    growing with V_in and dipping slightly at low moisture.  Trapped grains (no rebound) have
    no e_r and do not enter the mean."""
    return plot_vs_velocity(summary, "e_r", out_path, d_mean_m=d_mean_m)


def fig09_ejection_speed(summary: pd.DataFrame, out_path: Path | str, d_mean_m: float | None = None) -> Path:
    """Paper Fig. 9: mean ejection speed V_ej of the ejected grains (m/s) against V_in, per w.
    The paper finds it nearly independent of V_in, ~0.3 m/s dry and 0.1-0.15 m/s wet.
    Impacts without ejecta have no V_ej and do not enter the mean."""
    return plot_vs_velocity(summary, "v_ej", out_path, d_mean_m=d_mean_m)


def fig10_ejected_number(summary: pd.DataFrame, out_path: Path | str, d_mean_m: float | None = None) -> Path:
    """Paper Fig. 10: number of ejected grains N_ej per impact against V_in, per w.  The paper
    finds N_ej linear in V_in on dry sand and smaller, non-linear, on wet sand."""
    return plot_vs_velocity(summary, "n_ej", out_path, d_mean_m=d_mean_m)


# --------------------------------------------------------------------------- ejecta histogram


def _ejection_speeds(ejecta: pd.DataFrame | None, incident_velocity: float | None) -> pd.DataFrame:
    """Ejecta with a finite positive speed (_v) and moisture (_w), optionally at one V_in."""
    ej = ejecta if ejecta is not None else pd.DataFrame()
    if len(ej) and incident_velocity is not None and "incident_velocity" in ej.columns:
        ej = ej[np.isclose(finite(ej["incident_velocity"]), incident_velocity)]
    if not len(ej) or not {"moisture", "ejection_speed_m_s"} <= set(ej.columns):
        return pd.DataFrame({"_v": [], "_w": []})
    ej = ej.assign(_v=finite(ej["ejection_speed_m_s"]), _w=finite(ej["moisture"]))
    return ej[np.isfinite(ej["_v"]) & (ej["_v"] > 0) & np.isfinite(ej["_w"])]


def _hist_panel(ax, v: np.ndarray, edges: np.ndarray, colour: str) -> None:
    """One moisture level: density histogram (the last bin holds what is above it) and fit."""
    from scipy import stats

    hi = float(edges[-1])
    if v.size == 0:
        message_axes(ax, "no ejected grain")
        ax.set_ylim(0, 1)
        return
    over = int(np.sum(v > hi))
    ax.hist(np.clip(v, None, hi), bins=edges, density=True, color=colour, alpha=0.55, edgecolor="white",
            linewidth=0.6, label=f"simulation: {v.size} ejecta"
            + (f" ({over} above {hi:.3g} m/s, in the last bin)" if over else ""))
    if v.size >= 3 and np.ptp(v) > 0:
        s, _, scale = stats.lognorm.fit(v, floc=0)
        grid = np.linspace(hi / 400.0, hi, 400)
        ax.plot(grid, stats.lognorm.pdf(grid, s, 0, scale), color="0.1", linewidth=1.8,
                label=f"log-normal fit: σ = {s:.2f}, median = {scale:.3g} m/s\n(sample mean {np.mean(v):.3g} m/s)")
    else:
        ax.plot([], [], color="0.1", label="too few ejecta for a fit")
    ax.legend(loc="upper right", fontsize=9, frameon=False)
    ax.set_ylim(0, ax.get_ylim()[1] * 1.25)  # head room for the legend


def draw_ejecta_hist(axes: Sequence, ej: pd.DataFrame, levels: Sequence[float]) -> None:
    """One histogram panel per moisture level into ``axes`` (as many as ``levels``), on common
    bins; ``ej`` as returned by :func:`_ejection_speeds` (columns _v, _w)."""
    v_all = ej["_v"].to_numpy()
    hi = float(np.quantile(v_all, 0.995)) * 1.05 if v_all.size > 20 else float(v_all.max()) * 1.1
    nbins = int(np.clip(np.sqrt(v_all.size / max(len(levels), 1)) * 1.5, 6, 40))
    edges = np.linspace(0.0, hi, nbins + 1)
    for k, (ax, w) in enumerate(zip(axes, levels)):
        ax.set_title(f"w = {fmt_w(w)} kg/kg", fontsize=11)
        ax.set_ylabel("probability density  (s/m)")
        ax.set_xlim(0, hi)
        ax.tick_params(labelbottom=True)
        v = ej.loc[np.isclose(ej["_w"], w, rtol=0, atol=1e-12), "_v"].to_numpy()
        _hist_panel(ax, v, edges, SERIES_COLOURS[k % len(SERIES_COLOURS)])


def fig_ejecta_speed_hist(ejecta: pd.DataFrame | None, out_path: Path | str, *,
                          incident_velocity: float | None = None,
                          moisture_levels: Sequence[float] | None = None) -> Path:
    """Distribution of the ejection speeds of all ejected grains, one panel per moisture w
    (all incident speeds pooled, or only ``incident_velocity``), as a probability density
    histogram against the maximum-likelihood log-normal fit (scipy.stats.lognorm, loc = 0).
    The legend gives the fitted shape sigma (std of ln v) and median exp(mu) in m/s; splash
    models commonly take ejection speeds as log-normal, so the fit says how far the wet-bed
    ejecta follow the dry-bed law.  Moisture levels with fewer than 3 ejecta have no fit;
    ``moisture_levels`` (e.g. those of the runs table) get a panel even without any ejecta,
    so that "no grain ejected" is shown rather than silently left out."""
    ej = _ejection_speeds(ejecta, incident_velocity)
    levels = sorted(ej["_w"].unique()) if len(ej) else []
    if moisture_levels is not None and len(ej):
        extra = [float(w) for w in finite(list(moisture_levels)) if np.isfinite(w)]
        levels = sorted({round(float(w), 12) for w in list(levels) + extra})
    ncols = 1 if len(levels) <= 1 else 2
    nrows = math.ceil(max(len(levels), 1) / ncols)
    sub = "" if incident_velocity is None else f" at $V_{{in}}$ = {incident_velocity:g} m/s"
    with styled():
        fig = new_figure((6.4 if ncols == 1 else 10.5, 3.3 * nrows + 0.8))
        axes = fig.subplots(nrows, ncols, squeeze=False, sharex=True).ravel()
        fig.suptitle("Ejection speeds per moisture level" + sub + ", with log-normal fits")
        if not len(ej):
            message_axes(axes[0], "no ejected grains in this campaign")
            axes[0].set_xlabel("ejection speed  (m/s)")
            axes[0].set_ylabel("probability density  (s/m)")
            axes[0].set_xlim(0, 1)
            return save(fig, out_path)
        draw_ejecta_hist(axes, ej, levels)
        for ax in axes[len(levels):]:
            ax.set_visible(False)
        for k in range(len(levels)):
            if k + ncols >= len(levels):  # the lowest panel of its column
                axes[k].set_xlabel("ejection speed  (m/s)")
        return save(fig, out_path)
