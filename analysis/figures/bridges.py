"""A Figure 6 companion: the network of liquid bridges between grains that do not touch.

Figure 6 of the paper draws tension chains; a pull between two grains in contact may be a bridge or a
dashpot unloading (LIGGGHTS' hooke without limitForce pulls as a contact separates), but a pull across a
gap (overlap delta < 0 in the pair dump) can only be a bridge. This panel draws those alone, their width
by |f_n| on the chains' scale, over the grains, and counts them against every pulling pair.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D

from .snapshot import KINDS, PanelArt, Scene, WidthScale, _faint_grains, _frame_axes, _Kind, _segments, chain_scale
from .style import TENSION_COLOUR, message_axes

KIND = "separated_bridges"


def separated_bridges(contacts) -> np.ndarray:
    """Which pairs pull across a gap: tension (f_n < 0) at a negative overlap (delta < 0)."""
    if contacts is None or not len(contacts) or "delta" not in contacts.columns:
        return np.zeros(0 if contacts is None else len(contacts), dtype=bool)
    fn = contacts["fn"].to_numpy(float)
    return (contacts["delta"].to_numpy(float) < 0) & (fn < 0)


def draw_separated_bridges(ax, scene: Scene, scale: WidthScale | None = None) -> PanelArt:
    """The separated bridges of the scene's contacts in its window (module docstring)."""
    scale = scale or chain_scale([scene])
    _frame_axes(ax, scene.window)
    _faint_grains(ax, scene)
    c = scene.contacts
    art = PanelArt(handles=[Line2D([], [], color=TENSION_COLOUR, linewidth=2.2,
                                   label="bridge pulling across a gap (delta < 0, $f_n$ < 0)")])
    if c is None or not len(c) or "delta" not in c.columns:
        message_axes(ax, "no pair dump with overlaps (delta) at this time")
        return art
    seg, inside = _segments(c, scene.window)
    gap = separated_bridges(c) & inside
    pulling = int(((c["fn"].to_numpy(float) < 0) & inside).sum())
    if gap.any():
        fn = np.abs(c["fn"].to_numpy(float)[gap])
        ax.add_collection(LineCollection(seg[gap], colors=TENSION_COLOUR, linewidths=scale.widths(fn), zorder=4,
                                         capstyle="round"))
        art.notes.append(f"{int(gap.sum())} of {pulling} pulling pairs in view pull across a gap, max |f$_n$| "
                         f"{fn.max():.2e} N")
    else:
        message_axes(ax, "no bridge pulls across a gap in this window at this time")
        art.notes.append(f"none of {pulling} pulling pairs in view pulls across a gap")
    return art


KINDS[KIND] = _Kind("Fig. 6 companion: liquid bridges pulling between grains that do not touch",
                    draw_separated_bridges, chain_scale, 0.4)
