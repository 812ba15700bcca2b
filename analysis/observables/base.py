"""What an observable is and how a family of them is computed: the registry's two types.

An observable is one per-impact number, a column of tables/runs (its `name`, which users' scripts read,
never changes). It declares its SI unit, a short label, its definition, and the places it is shown, so
that the summary table, the convergence study, the figures, the report, the guide's definitions and the data
dictionary all read one declaration instead of keeping lists of their own (issue 27).

A family (in the manner of MDAnalysis's `AnalysisBase`) is a group of observables measured together
from one impact's context (analysis/observables/context.py): it declares them and computes them in
one `compute` call, so what it computes and what it declares are checked against each other.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

SHOWN = {
    "paper": "the paper's own numbers (its Figures 7-10): summarised first and printed by `campaign run`",
    "summary": "summarised per case in tables/summary (mean, std, sem, 95% interval, count)",
    "convergence": "compared between the rungs of a convergence study (tables/convergence)",
    "headline": "in the convergence study's headline table (tables/convergence_summary.md)",
    "figures": "drawn against V_in in the report's figures",
    "report": "a column of the report's per-case table (report.html)",
}
"""Where an observable can be shown, and what each place means."""

DIMENSIONLESS = "1"
"""The SI unit of a ratio or a count."""


@dataclass(frozen=True)
class Plot:
    """How the report's figures draw an observable against V_in (analysis/figures/summary.py)."""

    ylabel: str
    title: str
    zero_baseline: bool
    """y axis from 0 (counts, speeds); else autoscaled, never below 0."""
    reference: tuple[float, str] | None = None
    """A horizontal reference line: (value, legend text)."""


@dataclass(frozen=True)
class Observable:
    """One per-impact number, as the tables, figures and texts know it."""

    name: str
    """The column of tables/runs (and the key of splash.json)."""
    unit: str
    """SI unit (`1` for ratios, counts and flags; deg for angles, as the column names say)."""
    label: str
    """Short symbol for headers and panel titles: "N_ej", "V_ej launch"."""
    definition: str
    """One sentence: what is measured, for the data dictionary and the guide's table."""
    shown: frozenset[str] = frozenset()
    """Places from SHOWN."""
    display_unit: str | None = None
    """The unit a header prints, where it is not the SI one ("grains" for a count, "–" by default for 1)."""
    title: str | None = None
    """A longer label where space allows (the report's table); the label otherwise."""
    plot: Plot | None = None
    """How the figures draw it; required when shown in "figures"."""

    def __post_init__(self) -> None:
        unknown = set(self.shown) - set(SHOWN)
        if unknown:
            raise ValueError(f"{self.name}: unknown places {sorted(unknown)}; known: {sorted(SHOWN)}")
        if ("figures" in self.shown) != (self.plot is not None):
            raise ValueError(f"{self.name}: an observable shown in figures needs a Plot, and only then")

    def header(self, long: bool = False) -> str:
        """"label (unit)" as a table column's header: "N_ej (grains)", "e_r (–)", "V_ej launch (m/s)"."""
        unit = self.display_unit or ("–" if self.unit == DIMENSIONLESS else self.unit)
        return f"{(self.title or self.label) if long else self.label} ({unit})"


def observable(name: str, unit: str, label: str, definition: str, *shown: str, **more: Any) -> Observable:
    """An Observable written on one line in a family's list: the places shown as trailing words."""
    return Observable(name, unit, label, definition, frozenset(shown), **more)


class Family:
    """A group of observables computed together, and the paragraph that defines them.

    Subclasses set `title`, `text` (the definition paragraph of docs/guide/splash_definitions.md and of analysis/splash.py's
    docstring; `{name}` fields are filled with the analysis settings' defaults) and `observables`, and
    implement `compute`."""

    title: ClassVar[str] = ""
    text: ClassVar[str] = ""
    observables: ClassVar[tuple[Observable, ...]] = ()

    def compute(self, ctx: Any) -> dict[str, Any]:
        """The family's numbers for one impact, keyed by observable name."""
        raise NotImplementedError

    def values(self, ctx: Any) -> dict[str, Any]:
        """compute, refusing any key the family does not declare: an undeclared number would reach the
        tables with no unit, no definition and no place to be shown."""
        out = self.compute(ctx)
        declared = {o.name for o in self.observables}
        undeclared = [k for k in out if k not in declared]
        if undeclared:
            raise KeyError(f"{type(self).__name__} computed undeclared observables {undeclared}")
        return out

    def paragraph(self, defaults: Mapping[str, Any]) -> str:
        """The definition text with the analysis settings' defaults filled in."""
        return self.text.format(**defaults)
