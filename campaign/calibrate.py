"""`campaign calibrate`: the rounds of a screen's Bayesian calibration, as ordinary plans.

Each round's parameter sets are planned as a screen's rows are (campaign/screen.py): the sweep with the
set's settings over its base, the same bed seeds and impact points in every set, so sets are paired and
sets that differ only in settings shaping no bed share their beds. Round 0 is a scrambled Sobol design
over the calibrated ranges; round r draws its sets from the posterior of rounds 0..r-1 (analysis/
calibration.py). Everything is seeded from the sweep's seed and the results, so running the command again
plans the same rounds and runs only what has not finished (resumable, as `campaign run`).

Outputs (the calibration workspace, by default runs/<sweep name>_calibration): tables/calibration.csv
(one line per set: round, settings, each target's value and bootstrap sd), tables/calibration_posterior.csv
(per parameter: posterior mean, sd, 2.5/50/97.5% quantiles, the MAP, in the setting's unit),
figures/calibration.png and calibration_best.yaml (the MAP set as a ready sweep file).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from analysis.calibration import Posterior, Statement, posterior, sobol_unit
from analysis.screen import Quantity, cube, quantity_values

from .plan import Plan
from .screen import screen_plan_of
from .screen_design import DesignRow
from .spec import Sweep

TABLES = ("calibration", "calibration_posterior")
BEST = "calibration_best.yaml"
SIGNIFICANT_DIGITS = 4
"""A set's values are rounded to this many significant digits: readable sweep values and stable ids."""


def _rounded(value: float) -> float:
    return float(f"{value:.{SIGNIFICANT_DIGITS}g}")


def unit_to_settings(sweep: Sweep, unit: np.ndarray) -> tuple[dict[str, float], np.ndarray]:
    """A set's settings from its unit coordinates, rounded; and the unit coordinates of the rounded values."""
    settings, back = {}, []
    for key, u in zip(sweep.screen.calibrate.parameters, unit):
        low, high = sweep.screen.parameters[key].range
        settings[key] = value = _rounded(low + float(u) * (high - low))
        back.append((value - low) / (high - low))
    return settings, np.array(back)


def _ranges(sweep: Sweep) -> np.ndarray:
    """(low, high) of each calibrated setting, one row each, in calibrate.parameters' order."""
    return np.array([sweep.screen.parameters[k].range for k in sweep.screen.calibrate.parameters], float)


def unit_to_values(sweep: Sweep, unit: np.ndarray) -> np.ndarray:
    ranges = _ranges(sweep)
    return ranges[:, 0] + np.asarray(unit, float) * (ranges[:, 1] - ranges[:, 0])


def statements(sweep: Sweep) -> dict[str, tuple[Quantity, Statement]]:
    """Each screen target as the quantity it reads and the statement the likelihood conditions on."""
    return {t.name: (Quantity(t.name, t.observable, t.statistic, t.moisture),
                     Statement(t.low, t.high, t.precision)) for t in sweep.screen.targets}


@dataclass
class Evaluated:
    """Every set run so far: unit coordinates, and per target its value and bootstrap variance per set."""
    unit: np.ndarray
    values: dict[str, np.ndarray]
    variances: dict[str, np.ndarray]


def evaluate(sweep: Sweep, membership: pd.DataFrame, runs: pd.DataFrame, n_sets: int, unit: np.ndarray,
             resamples: int) -> Evaluated:
    """The targets' values on each set from the runs table (one line per finished impact), with their
    variance over bootstrap resamples of the impact points (drawn once for every set: paired)."""
    targets = statements(sweep)
    obs = sorted({q.observable for q, _ in targets.values()})
    frame = membership.merge(runs[["run_id", *obs]], on="run_id", how="left") if len(runs) else \
        membership.assign(**dict.fromkeys(obs, np.nan))
    c = cube(frame, obs, n_sets)
    rng = np.random.default_rng(sweep.seed)
    draws = [rng.integers(0, c.repeats, c.repeats) for _ in range(resamples)]
    values, variances = {}, {}
    for name, (q, _) in targets.items():
        values[name] = quantity_values(c, q, np.arange(c.repeats))
        with np.errstate(invalid="ignore"):
            boot = np.array([quantity_values(c, q, d) for d in draws])
            variances[name] = np.nanvar(boot, axis=0) if len(draws) else np.zeros(n_sets)
    return Evaluated(np.asarray(unit, float), values, variances)


def candidates(sweep: Sweep) -> np.ndarray:
    cal = sweep.screen.calibrate
    return sobol_unit(cal.candidates, len(cal.parameters), sweep.seed + 1)


def round_units(sweep: Sweep, round_index: int, so_far: Evaluated | None) -> np.ndarray:
    """The unit coordinates of one round's sets: Sobol for round 0, else drawn from the posterior so far."""
    cal = sweep.screen.calibrate
    if round_index == 0 or so_far is None:
        return sobol_unit(cal.sets_per_round, len(cal.parameters), sweep.seed)
    post = posterior_of(sweep, so_far)[0]
    return post.draw(cal.sets_per_round, sweep.seed + 100 + round_index)


def posterior_of(sweep: Sweep, evaluated: Evaluated):
    targets = statements(sweep)
    return posterior(evaluated.unit, evaluated.values, evaluated.variances,
                     {name: s for name, (_, s) in targets.items()}, candidates(sweep))


@dataclass
class CalibrationPlan:
    plan: Plan
    rows: list[DesignRow]
    rounds: list[int]
    """The round of each row."""
    unit: np.ndarray
    membership: pd.DataFrame


def calibration_plan(sweep: Sweep, units_by_round: list[np.ndarray]) -> CalibrationPlan:
    """Every set of the rounds given as one plan (a screen's plan of these rows)."""
    rows, rounds, unit = [], [], []
    for r, units in enumerate(units_by_round):
        for u in units:
            settings, back = unit_to_settings(sweep, u)
            rows.append(DesignRow(len(rows), "calibration", r, settings,
                                  dict(zip(sweep.screen.calibrate.parameters, map(float, back)))))
            rounds.append(r)
            unit.append(back)
    plan, membership = screen_plan_of(sweep, rows)
    return CalibrationPlan(plan, rows, rounds, np.array(unit).reshape(len(rows), -1), membership)


def set_table(cp: CalibrationPlan, evaluated: Evaluated) -> pd.DataFrame:
    """tables/calibration.csv."""
    frame = pd.DataFrame([{"row": r.index, "round": cp.rounds[r.index], **r.settings} for r in cp.rows])
    for name in evaluated.values:
        frame[name] = evaluated.values[name]
        frame[f"{name}_sd"] = np.sqrt(evaluated.variances[name])
    return frame


def posterior_table(sweep: Sweep, post: Posterior, n_sets: int, rounds: int) -> pd.DataFrame:
    """tables/calibration_posterior.csv: one line per calibrated parameter, in its own unit."""
    keys = sweep.screen.calibrate.parameters
    to_values = lambda u: unit_to_values(sweep, u)  # noqa: E731
    low, mid, high = (to_values(post.quantile(q)) for q in (0.025, 0.5, 0.975))
    ranges = _ranges(sweep)
    return pd.DataFrame({
        "parameter": keys, "mean": to_values(post.mean()), "sd": post.sd() * (ranges[:, 1] - ranges[:, 0]),
        "q2.5": low, "median": mid, "q97.5": high, "map": to_values(post.map_point()),
        "range_low": ranges[:, 0], "range_high": ranges[:, 1], "effective_size": post.effective_size,
        "sets": n_sets, "rounds": rounds, "source": [sweep.screen.parameters[k].source for k in keys]})


def predicted_targets(emulators: dict, post: Posterior, sweep: Sweep) -> pd.DataFrame:
    """Each target's emulated value at the MAP, with the emulator's sd, against the paper's interval."""
    rows = []
    for t in sweep.screen.targets:
        mu, sd = emulators[t.name].predict(post.map_point()[None, :])
        rows.append({"target": t.name, "at_map": float(mu[0]), "emulator_sd": float(sd[0]), "low": t.low,
                     "high": t.high, "precision": t.precision})
    return pd.DataFrame(rows)


def best_settings(sweep: Sweep, post: Posterior) -> dict[str, Any]:
    return unit_to_settings(sweep, post.map_point())[0]


def write_calibration(sweep: Sweep, cp: CalibrationPlan, evaluated: Evaluated, ws, sweep_file: Path) -> dict[str, Any]:
    """Every calibration output from the sets run (module docstring); returns the tables and paths."""
    import yaml

    from analysis.calibration_plot import calibration_figure
    from analysis.tables import write_frame

    from .screen_run import best_sweep
    from .tableset import table_generation
    from .workspace import atomic_write_text

    post, emulators = posterior_of(sweep, evaluated)
    sets = set_table(cp, evaluated)
    table = posterior_table(sweep, post, len(cp.rows), max(cp.rounds) + 1)
    predicted = predicted_targets(emulators, post, sweep)
    with ws.lock(), table_generation(ws.tables_dir, TABLES, by="calibrate") as out:
        write_frame(sets, out, "calibration")
        write_frame(table, out, "calibration_posterior")
    keys = sweep.screen.calibrate.parameters
    figure = calibration_figure(unit_to_values(sweep, post.candidates), post.weights, sets, keys,
                                ws.figures_dir / "calibration.png")
    settings = best_settings(sweep, post)
    data = best_sweep(sweep_file, sweep, settings)
    data["name"] = f"{sweep.name}_calibrated"
    data["description"] = f"the MAP set of the calibration of {sweep.name} (campaign calibrate)"
    lines = [f"# written by campaign calibrate: the posterior's MAP over {', '.join(keys)} after "
             f"{len(cp.rows)} sets in {max(cp.rounds) + 1} rounds (tables/calibration_posterior.csv);",
             f"# posterior effective size {post.effective_size:.0f} of {len(post.weights)} candidates; emulated "
             "targets at the MAP:"]
    bound = lambda v: "none" if v is None or pd.isna(v) else f"{v:g}"  # noqa: E731
    lines += [f"#   {r.target}: {r.at_map:.4g} +- {r.emulator_sd:.2g} (paper: {bound(r.low)} to {bound(r.high)}, "
              f"precision {r.precision:g})" for r in predicted.itertuples()]
    atomic_write_text(ws.root / BEST, "\n".join(lines) + "\n" + yaml.safe_dump(data, sort_keys=False))
    return {"sets": sets, "posterior": table, "predicted": predicted, "figure": figure, "best": ws.root / BEST}
