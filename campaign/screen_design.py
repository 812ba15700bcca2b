"""The design of a screen: which parameter sets run, as dotted settings over the sweep's base.

Two parts, added, never crossed (a cross would multiply the cost):
- the continuous parameters (`range`) get a Morris elementary-effects design (SALib): r trajectories of
  k + 1 sets each, consecutive sets of a trajectory differing in one parameter by one grid step, the
  discrete parameters at their first level;
- the discrete parameters (`levels`) get a 2-level fractional factorial (SALib.sample.ff: a Hadamard
  contrast and its foldover, so each level is in half the sets and the main effects are clear of each
  other and of two-factor interactions), the continuous parameters at the sweep's base values.
Both are seeded from the sweep's seed, so a sweep file always means the same design.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .spec import Screen, Sweep, screen_values

MORRIS, FACTORIAL = "morris", "factorial"


@dataclass(frozen=True)
class DesignRow:
    """One parameter set: its settings over the sweep's base, and where in the design it sits."""
    index: int
    part: str
    """morris or factorial."""
    group: int
    """The Morris trajectory (or 0 for the factorial)."""
    settings: dict[str, Any] = field(default_factory=dict)
    unit: dict[str, float] = field(default_factory=dict)
    """Each screened parameter's position in [0, 1] (a range's fraction; a level's index, 0 or 1)."""


def continuous(screen: Screen) -> list[str]:
    return [k for k, p in screen.parameters.items() if p.range is not None]


def discrete(screen: Screen) -> list[str]:
    return [k for k, p in screen.parameters.items() if p.levels is not None]


def _problem(names: list[str]) -> dict[str, Any]:
    return {"num_vars": len(names), "names": list(names), "bounds": [[0.0, 1.0]] * len(names)}  # ff pads a copy


def morris_unit(names: list[str], trajectories: int, levels: int, seed: int) -> np.ndarray:
    """The Morris sets in [0, 1]^k, r (k + 1) rows (SALib's sampler, seeded)."""
    from SALib.sample import morris

    if len(names) == 1:  # SALib needs two factors: sample with a dummy one and drop its steps
        unit = morris.sample(_problem([*names, "_dummy"]), trajectories, num_levels=levels, seed=seed)
        rows = [row for t in unit.reshape(trajectories, 3, 2) for row in _single_steps(t)]
        return np.asarray(rows)[:, :1]
    return morris.sample(_problem(names), trajectories, num_levels=levels, seed=seed)


def _single_steps(trajectory: np.ndarray) -> list[np.ndarray]:
    """A two-factor trajectory reduced to its first factor's step (start and end of that step)."""
    for a, b in zip(trajectory[:-1], trajectory[1:]):
        if a[0] != b[0]:
            return [a, b]
    raise AssertionError("a Morris trajectory moves every factor once")


def factorial_unit(names: list[str], seed: int) -> np.ndarray:
    """The fractional factorial in {0, 1}^k (SALib.sample.ff; its dummy columns dropped)."""
    from SALib.sample import ff

    if len(names) == 1:
        return np.array([[0.0], [1.0]])
    unit = ff.sample(_problem(names), seed=seed)
    return (unit[:, :len(names)] > 0.5).astype(float)


def _value(screen: Screen, key: str, u: float) -> Any:
    param = screen.parameters[key]
    if param.range is not None:  # the grid point screen_values checked: u is i / (p - 1)
        i = int(round(u * (screen.levels - 1)))
        return float(screen_values(param, screen.levels)[i])
    return param.levels[int(round(u))]


def design(sweep: Sweep) -> list[DesignRow]:
    """Every parameter set of the sweep's screen, Morris part first."""
    screen = sweep.screen
    if screen is None:
        raise ValueError("the sweep has no screen: block")
    cont, disc = continuous(screen), discrete(screen)
    rows: list[DesignRow] = []
    if cont:
        unit = morris_unit(cont, screen.trajectories, screen.levels, sweep.seed)
        per = len(unit) // screen.trajectories
        for i, u in enumerate(unit):
            settings = {k: _value(screen, k, float(x)) for k, x in zip(cont, u)}
            settings.update({k: _value(screen, k, 0.0) for k in disc})
            rows.append(DesignRow(len(rows), MORRIS, i // per, settings,
                                  {**dict(zip(cont, map(float, u))), **dict.fromkeys(disc, 0.0)}))
    if disc:
        for u in factorial_unit(disc, sweep.seed):
            settings = {k: _value(screen, k, float(x)) for k, x in zip(disc, u)}
            rows.append(DesignRow(len(rows), FACTORIAL, 0, settings, dict(zip(disc, map(float, u)))))
    return rows
