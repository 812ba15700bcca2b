"""The registry of splash observables: every per-impact number, declared once, in one family module each.

    incident.py  the incident grain: impact, rebound, e_r
    ejecta.py    the grains that left the surface: N_ej, returns, V_ej's readings
    energy.py    the energy ratio P and the kinetic energy left at t_end
    crater.py    the crater and the excavated area
    network.py   the force network at t_end: compression, tension, tension chains

The summary table, the convergence study, the figures, the report, the guide's definitions (docs/guide/splash_definitions.md), the
docstring of analysis/splash.py and the tables' data dictionary read their observables from here
(`names("summary")`, `get("e_r").header()`, ...). A new observable is one line in its family's
`observables` and its value in that family's `compute` (docs/design.md, "How to extend").
"""

from __future__ import annotations

import textwrap
from typing import Any

from ..definitions import definitions
from .base import SHOWN, Family, Observable, Plot
from .context import ImpactContext
from .crater import Crater
from .ejecta import Ejecta
from .energy import Energy
from .incident import IncidentGrain
from .network import ForceNetwork
from .rises import Rises

__all__ = ["FAMILIES", "REGISTRY", "SHOWN", "Family", "ImpactContext", "Observable", "Plot", "get", "names",
           "measure", "definitions_markdown"]

FAMILIES: tuple[Family, ...] = (IncidentGrain(), Ejecta(), Rises(), Energy(), Crater(), ForceNetwork())
"""In the order their numbers stand in splash.json and in the columns of tables/runs."""

REGISTRY: dict[str, Observable] = {o.name: o for family in FAMILIES for o in family.observables}
if len(REGISTRY) != sum(len(f.observables) for f in FAMILIES):
    raise ValueError("two families declare an observable of one name")


def get(name: str) -> Observable:
    """The observable of a column; KeyError names the column."""
    return REGISTRY[name]


def names(*shown: str) -> list[str]:
    """The observables shown in any of these places (all of them when none is named), in registry order."""
    unknown = set(shown) - set(SHOWN)
    if unknown:
        raise ValueError(f"unknown places {sorted(unknown)}; known: {sorted(SHOWN)}")
    return [o.name for o in REGISTRY.values() if not shown or o.shown & set(shown)]


def measure(ctx: ImpactContext) -> dict[str, Any]:
    """Every family's numbers for one impact, in registry order."""
    out: dict[str, Any] = {}
    for family in FAMILIES:
        out.update(family.values(ctx))
    return out


def definitions_markdown() -> str:
    """The splash definitions block of docs/guide/splash_definitions.md (and analysis/splash.py's docstring): each family's paragraph
    with the analysis settings' defaults filled in, then every column with its unit and definition."""
    defaults = definitions()
    lines = [textwrap.fill(f"- **{family.title}**: {family.paragraph(defaults)}", width=105, subsequent_indent="  ",
                           break_on_hyphens=False, break_long_words=False) for family in FAMILIES]
    lines += ["", "| column | unit | definition | shown in |", "|---|---|---|---|"]
    for o in REGISTRY.values():
        shown = ", ".join(p for p in SHOWN if p in o.shown) or "runs table"
        lines.append(f"| `{o.name}` | {o.unit} | {o.definition.replace('|', chr(92) + '|')} | {shown} |")
    return "\n".join(lines) + "\n"
