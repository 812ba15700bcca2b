"""The splash definitions' settings and their defaults: the one place both the sweep schema (the
`analysis:` block) and the analysis of a run read them from."""

from __future__ import annotations

from typing import Any

DEFINITIONS: dict[str, tuple[Any, str]] = {
    "ejection_height_diameters": (
        1.0, "a bed grain is ejected once its centre rises this far above the pre-impact local surface "
        "while moving up, in <d>"),
    "surface_window_diameters": (
        2.0, "width of the x-window over which the local surface height is the top grain, in <d>"),
    "lift_height_diameters": (
        0.5, "a bed grain has left the surface once its centre rises this far above the pre-impact surface "
        "while moving up, in <d>; a left grain back below it sooner than 0.8 of its free flight was pulled back"),
    "rise_diameters": (
        0.1, "a bed grain has risen once its centre is this far above its own height in the first snapshot "
        "while moving up, in <d>: a rise within a liquid bridge's reach (its rupture distance is 0.19-0.28 <d> "
        "at w = 0.01-0.03), where the pulled-back fraction is counted"),
    "ejection_speed_definition": (
        "launch", "which speed v_ej averages: launch (ejected grains as they clear the ejection height), "
        "all_left (every grain that left the surface, pulled-back ones included, as it left), t_end (the "
        "ejected grains' speed at t_end); all three are always in the tables"),
    "crater_depth_diameters": (0.25, "the crater is where the surface fell more than this, in <d>"),
    "crater_window_diameters": (
        1.0, "x-window of the surface profiles the crater is measured on, in <d>: narrower than the ejection "
        "surface window, since a running maximum fills depressions narrower than itself"),
    "crater_span_diameters": (
        20.0, "x-span around the impact point over which the excavated area (the surface's fall, where it "
        "fell, integrated over x) is summed, in <d>: no threshold, so one bin cannot cut the crater in two"),
    "chain_window_diameters": (
        20.0, "contacts within this x-window around the impact point count as near the crater, in <d>"),
}
"""name -> (default, meaning). Analysis settings never change a run's id: `campaign report` re-reads
finished runs under new definitions."""

SPEED_DEFINITIONS = ("launch", "all_left", "t_end")


def definitions(overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """The defaults with a run's (or a sweep's) own values over them."""
    return {**{k: v for k, (v, _) in DEFINITIONS.items()}, **(overrides or {})}
