"""Splash statistics of one impact, from its dumps and statepoint.json.

Time t = 0 is the launch. The pre-impact surface z_s(x) is the top of the bed grains in the first full
snapshot (analysis/surface.py, window `surface_window_diameters` <d>); every height below is measured
from it. The numbers are the observables of analysis/observables/, one family a module, computed from
one impact context (analysis/observables/context.py) read once per run. Their definitions follow,
generated from the families' own text (docs/guide/splash_definitions.md's block is the same text, `make docs`):

"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .constants import G_M_S2
from .kinematics import kinetic_energy_j
from .observables import ImpactContext, definitions_markdown, measure
from .observables.context import _stack, airborne, pre_impact_surface, surface_after
from .observables.crater import crater, excavated_area_m2
from .observables.ejecta import EJECTA_COLUMNS, PULL_BACK_FRACTION, Ejecta, ejecta_table, ejection_summary
from .observables.energy import energy_ratio, kinetic_energy_parts_j, rest_speed_m_s
from .observables.incident import DEPARTURE_TOLERANCE, incident_stats
from .observables.network import contact_network_stats
from .surface import SurfaceProfile
from .version import analysis_code_hash

__doc__ = (__doc__ or "") + definitions_markdown()

__all__ = ["analyse_impact", "G_M_S2", "DEPARTURE_TOLERANCE", "EJECTA_COLUMNS", "PULL_BACK_FRACTION",
           "SurfaceProfile", "_stack", "airborne", "contact_network_stats", "crater", "ejecta_table",
           "ejection_summary", "energy_ratio", "excavated_area_m2", "incident_stats", "kinetic_energy_j",
           "kinetic_energy_parts_j", "pre_impact_surface", "rest_speed_m_s", "surface_after"]
"""The pure parts live in their families' modules; they are named here too, where scripts found them."""


def analyse_impact(run_dir: Path, analysis: dict[str, Any] | None = None, full: list | None = None) -> dict[str, Any]:
    """Every per-impact number of the splash, plus its per-ejectum rows under 'ejecta'.

    `analysis` overrides the definitions the run was made with (the sweep's `analysis:` block), so
    finished runs can be re-read under new definitions without rerunning LIGGGHTS. `full`: the frames
    of dump.full, when the caller has read them already (the runner's checks have; they found no NaN).
    """
    ctx = ImpactContext(Path(run_dir), analysis, full)
    return {
        "analysis": ctx.definitions,
        "analysis_code": analysis_code_hash(),
        **measure(ctx),
        "kinetic_energy_j": [[s.timestep * ctx.dt_s, kinetic_energy_j(s.atoms)] for s in ctx.full],
        "geometry": ctx.geometry,
        "surface_before": {"x_m": ctx.fine_before.x_m.tolist(), "z_m": ctx.fine_before.z_m.tolist()},
        "surface_after": {"x_m": ctx.after.x_m.tolist(), "z_m": ctx.after.z_m.tolist()},
        "ejecta": Ejecta.table(ctx).to_dict(orient="records"),
    }
