"""Two-grain checks of the capillary block every wet campaign run uses, on the real LIGGGHTS binary.

A pull-apart (templates/pullapart.in.j2) renders the campaign's own contact and capillary partials for
two spheres: grain 1 is held fixed, grain 2 starts from a small overlap (so an easo bridge forms) and is
moved away along x at a constant slow speed by `fix move linear` while `fix print` records the
separation and the pair force on grain 1 every few steps, until well past the rupture distance.

`compare` measures that record against

(a) the law as coded (analysis.capillary.easo_force_N / washino_force_N with the block's own bridge
    volume, plus the coded viscous normal term 6 pi eta rEff v / max(minSep, S/rEff) at the pull speed,
    which the speed keeps below `VISCOUS_TOLERANCE` of the capillary force): does LIGGGHTS apply what
    we think it applies;
(b) Lian's toroidal bridge (the paper's eqs 1-5) with the *intended* bridge volume (paper or moisture
    mapping, campaign.liquid.intended_bridge_volume_m3): how far the campaign's wet physics is from the
    paper's;

and the measured rupture separation against S_c of either volume and against the reach
(maxSeparationDistanceRatio). `approach_test` places two grains that never touched at a gap < S_c.

`python -m studies.capillary_validation [--out docs/capillary_validation.md]` runs the whole table.
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from analysis import capillary
from campaign.derive import derive_numerics, diameter_range_m
from campaign.liquid import CapillaryBlock, capillary_block, intended_bridge_volume_m3, model_bridge_volume_m3
from campaign.process import run_liggghts
from campaign.render import base_context, render

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SWEEP = ROOT / "sweeps" / "dun2022.yaml"
DECK = "pullapart.in"

VISCOUS_TOLERANCE = 1.0e-3
"""The pull speed keeps the coded viscous force below this fraction of the capillary force at 0.95 S_c."""

MAX_SPEED_M_S = 1.0e-2
"""Pull speed used when the viscous force does not limit it (viscosity 0)."""

START_OVERLAP_FRACTION = 1.0e-3
"""Initial overlap of the pull-apart, as a fraction of R1 + R2 (contact is what forms an easo bridge)."""

END_FACTOR = 1.2
"""The pull ends at this multiple of the larger of the two rupture distances (model's and intended)."""

SAMPLES = 2000
"""Records over the pull; the rupture separation is resolved to about 1/SAMPLES of the pull length."""

COMPARE_FRACTION = 0.95
"""Forces are compared over 0 <= S <= COMPARE_FRACTION S_c."""


# --------------------------------------------------------------------------------------------------
# settings
# --------------------------------------------------------------------------------------------------


def wet_point(sweep_path: str | Path = DEFAULT_SWEEP, **liquid: Any) -> dict[str, Any]:
    """A full wet point of the sweep (its first wet impact) with `liquid` keys overridden."""
    from campaign.plan import make_plan
    from campaign.spec import load_sweep

    plan = make_plan(load_sweep(sweep_path))
    point = next(i.point for i in plan.impacts if i.point["liquid"]["moisture"] > 0)
    point = copy.deepcopy(point)
    point["liquid"].update(liquid)
    return point


def size_pairs(point: dict[str, Any]) -> dict[str, tuple[float, float]]:
    """The two pairs of the table: two mean grains, and the bed's extreme pair (smallest with largest)."""
    g = point["grains"]
    dmin, dmax = diameter_range_m(g)
    return {"mean": (g["diameter_mean_m"] / 2, g["diameter_mean_m"] / 2), "extreme": (dmin / 2, dmax / 2)}


def _block(point: dict[str, Any]) -> CapillaryBlock:
    block = capillary_block(point)
    if block is None:
        raise ValueError("the point is dry (liquid.moisture = 0): there is no capillary block to validate")
    return block


def _alpha_rad(block: CapillaryBlock) -> float:
    """The effective contact angle the Debian build computes from the block's (corrected) input angle."""
    return float(capillary.liggghts_effective_contact_angle_rad(block.contact_angle_input_deg,
                                                                block.contact_angle_input_deg))


def liggghts_liquid_content(slc: float) -> float:
    """The per-grain liquid content LIGGGHTS really starts from: the capillary model creates its
    `transportequation/scalar` fix with `default_value` printed by sprintf("%e"), so
    surfaceLiquidContentInitial is rounded to 7 significant digits (measured: with the rounding the
    pull-apart force matches the coded law to ~1e-13, without it to ~1e-7)."""
    return float(f"{float(slc):e}")


def _model_volume_m3(block: CapillaryBlock, r1: float, r2: float) -> float:
    return model_bridge_volume_m3(block.model, liggghts_liquid_content(block.liquid_content),
                                  block.lb_volume_fraction, r1, r2)


def pair_volumes(point: dict[str, Any], r1: float, r2: float) -> dict[str, float]:
    """The model's bridge volume for this pair (what LIGGGHTS builds) and the intended one, with their S_c."""
    block = _block(point)
    alpha_model = _alpha_rad(block)
    alpha = math.radians(block.contact_angle_deg)
    vb_model = _model_volume_m3(block, r1, r2)
    vb_int = intended_bridge_volume_m3(point["liquid"], point["grains"]["density_kg_m3"], r1, r2)
    return {
        "volume_model_m3": vb_model,
        "volume_intended_m3": vb_int,
        "sc_model_m": float(capillary.rupture_distance_m(vb_model, alpha_model)),
        "sc_intended_m": float(capillary.rupture_distance_m(vb_int, alpha)),
    }


def viscous_force_n(block: CapillaryBlock, r1: float, r2: float, separation, speed_m_s: float):
    """The coded normal viscous force of a separating pair (attraction positive), N.

    Both capillary models: F = 6 pi eta rEff vn / max(minSep, S/rEff) for a separated bridge, and
    6 pi eta rEff vn / minSep while the grains overlap.
    """
    reff = r1 * r2 / (r1 + r2)
    s = np.maximum(np.asarray(separation, dtype=float), 0.0)
    return 6.0 * math.pi * block.viscosity_pa_s * reff * speed_m_s / np.maximum(block.min_separation_ratio, s / reff)


def model_static_force_n(point: dict[str, Any], r1: float, r2: float, separation) -> np.ndarray:
    """The capillary law as coded, for the block's own bridge volume of this pair (attraction positive),
    with the liquid content as LIGGGHTS rounds it (`liggghts_liquid_content`)."""
    block = _block(point)
    vb = _model_volume_m3(block, r1, r2)
    fn = capillary.washino_force_N if block.model == "washino" else capillary.easo_force_N
    return np.asarray(fn(r1, r2, np.asarray(separation, dtype=float), vb, block.surface_tension_n_m,
                         _alpha_rad(block)), dtype=float)


def pull_speed_m_s(point: dict[str, Any], r1: float, r2: float, tolerance: float = VISCOUS_TOLERANCE) -> float:
    """The largest speed at which the coded viscous force stays below `tolerance` of the capillary force
    everywhere in 0 <= S <= 0.95 S_c (the capillary force falls with S; the viscous one is largest at
    contact), capped at MAX_SPEED_M_S."""
    block = _block(point)
    sc = pair_volumes(point, r1, r2)["sc_model_m"]
    f_low = float(model_static_force_n(point, r1, r2, COMPARE_FRACTION * sc))
    visc_per_speed = float(viscous_force_n(block, r1, r2, 0.0, 1.0))
    if visc_per_speed <= 0:
        return MAX_SPEED_M_S
    return min(MAX_SPEED_M_S, tolerance * f_low / visc_per_speed)


# --------------------------------------------------------------------------------------------------
# running the deck
# --------------------------------------------------------------------------------------------------


def deck_context(point: dict[str, Any], r1: float, r2: float, start_separation_m: float, speed_m_s: float,
                 steps: int, print_every: int, max_separation_ratio: float | None = None) -> dict[str, Any]:
    """The render context of templates/pullapart.in.j2: the campaign's partials' keys plus the pair."""
    num = derive_numerics(point)
    block = _block(point).as_record()
    if max_separation_ratio is not None:
        block["max_separation_ratio"] = max_separation_ratio
    rs = r1 + r2
    z = 10.0 * rs  # far above the campaign floor (z = 0) that contact.j2 defines
    return base_context(point, num, "pullapart") | {
        "capillary": block,
        "pair": {
            "r1_m": r1,
            "r2_m": r2,
            "density_kg_m3": point["grains"]["density_kg_m3"],
            "start_separation_m": start_separation_m,
            "x2_m": rs + start_separation_m,
            "z_m": z,
        },
        # x is periodic in the campaign header: 40 (R1 + R2) keeps grain 2 far from grain 1's image
        "box": {"xlo_m": -20.0 * rs, "xhi_m": 20.0 * rs, "ylo_m": -2.0 * rs, "yhi_m": 2.0 * rs,
                "zlo_m": 0.0, "zhi_m": 20.0 * rs},
        "pull": {"speed_m_s": speed_m_s, "steps": int(steps), "print_every": int(print_every)},
    }


def _run(ctx: dict[str, Any], workdir: Path) -> pd.DataFrame:
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / DECK).write_text(render(DECK + ".j2", ctx))
    result = run_liggghts(workdir, DECK)
    if result.returncode != 0 or result.error:
        raise RuntimeError(f"LIGGGHTS failed in {workdir}: {result.error}")
    rows = []
    for line in (workdir / "pull.txt").read_text().splitlines():
        parts = line.split()
        if parts and parts[0] == "PULL":
            rows.append([float(p) for p in parts[1:5]])
    if not rows:
        raise RuntimeError(f"LIGGGHTS wrote no records in {workdir}/pull.txt")
    arr = np.array(rows)
    frame = pd.DataFrame({"separation_m": arr[:, 0], "force_n": arr[:, 1]})
    frame.attrs.update({
        "force_on_grain2_n": arr[:, 2].tolist(),
        "max_off_axis_force_n": float(np.max(arr[:, 3])),
        "wall_time_s": result.wall_time_s,
        "timestep_s": ctx["numerics"]["timestep_s"],
        "speed_m_s": ctx["pull"]["speed_m_s"],
        "max_separation_ratio": ctx["capillary"]["max_separation_ratio"],
        "workdir": str(workdir),
    })
    return frame


def pull_apart(point: dict[str, Any], r1_m: float, r2_m: float, workdir: str | Path, *,
               speed_m_s: float | None = None, samples: int = SAMPLES,
               max_separation_ratio: float | None = None) -> pd.DataFrame:
    """Pull two grains apart in LIGGGHTS; columns separation_m (surface gap) and force_n (the pair force
    on the fixed grain along the line of centres, attraction positive; the contact spring makes it
    negative while the grains still overlap).

    The pull starts from an overlap of START_OVERLAP_FRACTION (R1 + R2) and ends at END_FACTOR times
    the larger of the model's and the intended S_c. The speed defaults to `pull_speed_m_s` (viscous
    force below VISCOUS_TOLERANCE of the capillary one); the time step is the campaign's
    (derive_numerics(point).timestep_s). `max_separation_ratio` overrides the block's reach (probes).
    Metadata (speed, time step, wall time, reach, force on grain 2) is in `frame.attrs`.
    """
    vols = pair_volumes(point, r1_m, r2_m)
    speed = pull_speed_m_s(point, r1_m, r2_m) if speed_m_s is None else speed_m_s
    dt = derive_numerics(point).timestep_s
    start = -START_OVERLAP_FRACTION * (r1_m + r2_m)
    end = END_FACTOR * max(vols["sc_model_m"], vols["sc_intended_m"])
    steps = max(1, math.ceil((end - start) / (speed * dt)))
    every = max(1, steps // samples)
    ctx = deck_context(point, r1_m, r2_m, start, speed, steps, every, max_separation_ratio)
    return _run(ctx, Path(workdir))


def approach_test(point: dict[str, Any], r1: float, r2: float, gap_m: float, workdir: str | Path,
                  steps: int = 20) -> dict[str, Any]:
    """Two grains placed `gap_m` apart (< S_c) that never touched, both at rest: the pair force.

    easo forms a bridge on contact only (expected 0); washino forms one on approach (expected its
    coded force at that gap).
    """
    block = _block(point)
    vols = pair_volumes(point, r1, r2)
    ctx = deck_context(point, r1, r2, gap_m, 0.0, steps, 1)
    frame = _run(ctx, Path(workdir))
    measured = float(frame["force_n"].iloc[-1])
    expected_if_formed = float(model_static_force_n(point, r1, r2, gap_m))
    expected = expected_if_formed if block.model == "washino" else 0.0
    return {
        "model": block.model,
        "r1_m": r1,
        "r2_m": r2,
        "gap_m": gap_m,
        "gap_over_sc": gap_m / vols["sc_model_m"],
        "force_n": measured,
        "force_all_steps_equal": bool(np.all(frame["force_n"].to_numpy() == measured)),
        "expected_n": expected,
        "coded_force_if_bridge_n": expected_if_formed,
        "bridge_formed": measured != 0.0,
    }


# --------------------------------------------------------------------------------------------------
# comparison
# --------------------------------------------------------------------------------------------------


def _rel_stats(measured: np.ndarray, reference: np.ndarray) -> dict[str, float]:
    rel = (measured - reference) / reference
    if rel.size == 0:
        return {"max": math.nan, "rms": math.nan, "mean": math.nan, "n": 0}
    return {"max": float(np.max(np.abs(rel))), "rms": float(np.sqrt(np.mean(rel**2))),
            "mean": float(np.mean(rel)), "n": int(rel.size)}


def rupture_separation_m(frame: pd.DataFrame) -> tuple[float, float]:
    """(first separation with force exactly 0 after a non-zero force, the last separation with a
    non-zero force before it); NaN when the bridge never broke within the record."""
    s = frame["separation_m"].to_numpy()
    f = frame["force_n"].to_numpy()
    nonzero = np.flatnonzero(f != 0.0)
    if nonzero.size == 0:
        return math.nan, math.nan
    after = np.flatnonzero((f == 0.0) & (np.arange(f.size) > nonzero[0]))
    if after.size == 0:
        return math.nan, float(s[nonzero[-1]])
    k = after[0]
    return float(s[k]), float(s[k - 1])


def _coded_errors(point: dict[str, Any], block: Any, r1: float, r2: float, s: np.ndarray, f: np.ndarray,
                  sc_m: float, speed: float) -> dict[str, Any]:
    """(a) the law as coded (+ the coded viscous term at the pull speed), over 0 <= S <= 0.95 S_c."""
    win_a = (s >= 0.0) & (s <= COMPARE_FRACTION * sc_m)
    static_a = model_static_force_n(point, r1, r2, s[win_a])
    visc_a = viscous_force_n(block, r1, r2, s[win_a], speed)
    coded = _rel_stats(f[win_a], static_a + visc_a)
    # the same without LIGGGHTS' 7-digit rounding of the liquid content: shows what the rounding is worth
    vb_exact = model_bridge_volume_m3(block.model, block.liquid_content, block.lb_volume_fraction, r1, r2)
    law = capillary.washino_force_N if block.model == "washino" else capillary.easo_force_N
    exact_a = np.asarray(law(r1, r2, s[win_a], vb_exact, block.surface_tension_n_m, _alpha_rad(block)))
    coded_unrounded = _rel_stats(f[win_a], exact_a + visc_a)
    return {"coded_max_rel_err": coded["max"], "coded_rms_rel_err": coded["rms"], "coded_points": coded["n"],
            "coded_max_rel_err_unrounded": coded_unrounded["max"],
            "viscous_share_max": float(np.max(visc_a / static_a)) if win_a.any() else math.nan}


def _lian_errors(block: Any, r1: float, r2: float, s: np.ndarray, f: np.ndarray, vols: dict[str, float]) -> dict[str, Any]:
    """(b) Lian's toroidal bridge with the intended volume, over 0 <= S <= 0.95 S_c (intended), and over
    the range where both bridges exist; toroidal points without a solution are skipped and counted."""
    sc_m, sc_i = vols["sc_model_m"], vols["sc_intended_m"]
    win_b = np.flatnonzero((s >= 0.0) & (s <= COMPARE_FRACTION * sc_i))
    alpha = math.radians(block.contact_angle_deg)
    tor, keep, skipped = [], [], 0
    for k in win_b:
        try:
            tor.append(capillary.toroidal_force_N(r1, r2, float(s[k]), vols["volume_intended_m3"],
                                                  block.surface_tension_n_m, alpha))
            keep.append(k)
        except ValueError:
            skipped += 1
    keep, tor = np.array(keep, dtype=int), np.array(tor, dtype=float)
    lian = _rel_stats(f[keep], tor)
    common = s[keep] <= COMPARE_FRACTION * min(sc_m, sc_i)
    lian_common = _rel_stats(f[keep][common], tor[common])
    try:
        f_contact_lian = float(capillary.toroidal_force_N(r1, r2, 0.0, vols["volume_intended_m3"],
                                                          block.surface_tension_n_m, alpha))
    except ValueError:  # no concave toroidal bridge of this volume at contact
        f_contact_lian = math.nan
    at0 = np.flatnonzero(s >= 0.0)
    return {"lian_max_rel_err": lian["max"], "lian_rms_rel_err": lian["rms"], "lian_mean_rel_err": lian["mean"],
            "lian_points": lian["n"], "lian_common_max_rel_err": lian_common["max"],
            "lian_common_rms_rel_err": lian_common["rms"], "lian_common_mean_rel_err": lian_common["mean"],
            "lian_skipped": skipped, "lian_first_solved_m": float(s[keep[0]]) if keep.size else math.nan,
            "contact_force_measured_n": float(f[at0[0]]) if at0.size else math.nan,
            "contact_force_lian_n": f_contact_lian}


def _rupture_record(block: Any, r1: float, r2: float, s: np.ndarray, frame: pd.DataFrame,
                    vols: dict[str, float]) -> dict[str, Any]:
    """Where the bridge broke, against S_c and the model's reach."""
    sc_m, sc_i = vols["sc_model_m"], vols["sc_intended_m"]
    rupture, last_bridge = rupture_separation_m(frame)
    reach = (frame.attrs.get("max_separation_ratio", block.max_separation_ratio) - 1.0) * (r1 + r2)
    resolution = float(np.max(np.diff(s))) if s.size > 1 else math.nan
    # "cut early": the bridge broke more than one record before the model's own S_c
    cut_early = bool(np.isfinite(rupture) and rupture < sc_m - 2.0 * resolution)
    return {"rupture_m": rupture, "last_bridge_m": last_bridge, "resolution_m": resolution,
            "sc_model_m": sc_m, "sc_intended_m": sc_i, "rupture_over_sc_model": rupture / sc_m,
            "rupture_over_sc_intended": rupture / sc_i, "reach_m": reach, "reach_over_sc_model": reach / sc_m,
            "cut_by_reach": cut_early}


def compare(point: dict[str, Any], r1: float, r2: float, frame: pd.DataFrame) -> dict[str, Any]:
    """The measured pull-apart against the coded law and against Lian's toroidal bridge.

    Relative errors are (measured - reference) / reference over the records with 0 <= S <= 0.95 S_c
    (S_c of the model's volume for (a), of the intended volume for (b)); `*_mean` is the signed mean
    (> 0: LIGGGHTS pulls harder). Toroidal points without a solution are skipped and counted.
    """
    block = _block(point)
    vols = pair_volumes(point, r1, r2)
    speed = float(frame.attrs.get("speed_m_s", 0.0))
    s = frame["separation_m"].to_numpy()
    f = frame["force_n"].to_numpy()
    return {
        "model": block.model,
        "bridge_volume": point["liquid"]["bridge_volume"],
        "moisture": point["liquid"]["moisture"],
        "r1_m": r1,
        "r2_m": r2,
        "speed_m_s": speed,
        "records": int(s.size),
        "volume_model_m3": vols["volume_model_m3"],
        "volume_intended_m3": vols["volume_intended_m3"],
        "volume_ratio_model_intended": vols["volume_model_m3"] / vols["volume_intended_m3"],
        **_coded_errors(point, block, r1, r2, s, f, vols["sc_model_m"], speed),
        **_lian_errors(block, r1, r2, s, f, vols),
        **_rupture_record(block, r1, r2, s, frame, vols),
        "max_off_axis_force_n": frame.attrs.get("max_off_axis_force_n", math.nan),
        "wall_time_s": frame.attrs.get("wall_time_s", math.nan),
    }


# --------------------------------------------------------------------------------------------------
# the table
# --------------------------------------------------------------------------------------------------

CASES = [("moisture", 0.01), ("moisture", 0.02), ("moisture", 0.03), ("paper", 0.03)]


def _pct(x: float, digits: int = 2) -> str:
    return "n/a" if not np.isfinite(x) else f"{100 * x:.{digits}f}%"


def _ratio(a: float, b: float) -> str:
    return "n/a" if not (np.isfinite(a) and np.isfinite(b)) else f"{a / b:.3f}"


def run_table(workdir: Path, sweep: str | Path = DEFAULT_SWEEP, log=print) -> dict[str, Any]:
    rows, approach, probes = [], [], []
    for model in ("easo", "washino"):
        for volume, w in CASES:
            point = wet_point(sweep, model=model, bridge_volume=volume, moisture=w)
            for pair_name, (r1, r2) in size_pairs(point).items():
                tag = f"{model}_{volume}_{w:g}_{pair_name}"
                frame = pull_apart(point, r1, r2, workdir / tag)
                row = compare(point, r1, r2, frame)
                row["pair"] = pair_name
                rows.append(row)
                log(f"{tag}: coded max {row['coded_max_rel_err']:.2e}, Lian max "
                    f"{_pct(row['lian_max_rel_err'], 1)}, rupture/S_c {row['rupture_over_sc_model']:.4f} "
                    f"({row['wall_time_s']:.1f} s)")
    for model in ("easo", "washino"):
        point = wet_point(sweep, model=model, bridge_volume="moisture", moisture=0.03)
        r1, r2 = size_pairs(point)["mean"]
        sc = pair_volumes(point, r1, r2)["sc_model_m"]
        res = approach_test(point, r1, r2, 0.5 * sc, workdir / f"approach_{model}")
        approach.append(res)
        log(f"approach {model}: F = {res['force_n']:.6g} N (coded if formed {res['coded_force_if_bridge_n']:.6g})")
    # reach probe: easo, w = 0.03, mean pair, the reach set to half of S_c
    point = wet_point(sweep, model="easo", bridge_volume="moisture", moisture=0.03)
    r1, r2 = size_pairs(point)["mean"]
    sc = pair_volumes(point, r1, r2)["sc_model_m"]
    ratio = 1.0 + 0.5 * sc / (r1 + r2)
    frame = pull_apart(point, r1, r2, workdir / "reach_probe", max_separation_ratio=ratio)
    row = compare(point, r1, r2, frame)
    probes.append({"kind": "reach", "max_separation_ratio": ratio, **row})
    log(f"reach probe: reach {row['reach_m']:.4g} m, rupture {row['rupture_m']:.4g} m (S_c {sc:.4g} m)")
    # viscous probe: the same pair pulled at 0.2 m/s, against the coded capillary + viscous force
    frame = pull_apart(point, r1, r2, workdir / "viscous_probe", speed_m_s=0.2)
    row = compare(point, r1, r2, frame)
    probes.append({"kind": "viscous", **row})
    log(f"viscous probe: coded max {row['coded_max_rel_err']:.2e} with viscous share "
        f"{_pct(row['viscous_share_max'], 1)}")
    return {"rows": rows, "approach": approach, "probes": probes}


def _markdown_head(point: dict[str, Any]) -> list[str]:
    """What was pulled, how, and what each column of the table means."""
    num = derive_numerics(point)
    return [
        "# Capillary block validation: two-grain pull-apart on the Debian LIGGGHTS 3.8.0 binary",
        "",
        "Generated by `python -m studies.capillary_validation` (studies/capillary_validation.py, templates/pullapart.in.j2).",
        "The deck renders the campaign's own `partials/contact.j2` and `partials/capillary.j2` (liquid frozen",
        "by `partials/liquid_state.j2`); grain 1 is held fixed, grain 2 starts at an overlap of",
        f"{START_OVERLAP_FRACTION:g} (R1+R2) and is moved along +x by `fix move linear`; `fix print` records the",
        "surface gap S and fx of grain 1 (attraction positive). Liquid settings from sweeps/dun2022.yaml:",
        f"gamma = {point['liquid']['surface_tension_n_m']:g} N/m, contact angle {point['liquid']['contact_angle_deg']:g} deg, "
        f"viscosity {point['liquid']['viscosity_pa_s']:g} Pa s (kept: the pull speed keeps the coded viscous force",
        f"below {VISCOUS_TOLERANCE:g} of the capillary force; column 'visc'), time step {num.timestep_s:.4g} s (the campaign's rule).",
        "",
        "Columns: *coded* = measured against the law as coded (easo_force_N / washino_force_N with the block's",
        "own volume for this pair, the liquid content rounded to 7 digits as LIGGGHTS does, plus the coded",
        "viscous term), max and RMS relative error (absolute values, not %) over",
        f"0 <= S <= {COMPARE_FRACTION:g} S_c(model); *Lian* = measured against Lian's toroidal bridge with the intended",
        f"volume over 0 <= S <= {COMPARE_FRACTION:g} S_c(intended), max / RMS / signed mean (> 0: LIGGGHTS stronger;",
        "a bridge LIGGGHTS has already broken counts as -100%); *Lian common* = the same over",
        f"0 <= S <= {COMPARE_FRACTION:g} min(S_c(model), S_c(intended)), where both bridges exist;",
        "F0 = measured force at first S >= 0 over Lian's contact force; Vm/Vi = model over intended bridge volume;",
        "rupture = first S with F = 0 after a bridge, over S_c of the model's and of the intended volume;",
        "reach/S_c = (maxSeparationDistanceRatio - 1)(R1+R2) / S_c(model); cut = the bridge broke before S_c(model).",
        "Pairs: mean = 2 x 0.125 mm; extreme = 0.075 mm with 0.175 mm ((mean -/+ 2 sd)/2).",
        "",
        "| model | volume | w | pair | Vm/Vi | coded max | coded RMS | visc | Lian max / RMS / mean | Lian common max / mean | F0/F0_Lian | Lian skipped | rupture/S_c(model) | rupture/S_c(int.) | reach/S_c | cut |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]


def _markdown_rows(rows: list[dict[str, Any]]) -> list[str]:
    lines = []
    for r in rows:
        lines.append(
            f"| {r['model']} | {r['bridge_volume']} | {r['moisture']:g} | {r['pair']} | "
            f"{r['volume_ratio_model_intended']:.3f} | {r['coded_max_rel_err']:.1e} | "
            f"{r['coded_rms_rel_err']:.1e} | {_pct(r['viscous_share_max'], 3)} | "
            f"{_pct(r['lian_max_rel_err'], 1)} / {_pct(r['lian_rms_rel_err'], 1)} / "
            f"{_pct(r['lian_mean_rel_err'], 1)} | "
            f"{_pct(r['lian_common_max_rel_err'], 1)} / {_pct(r['lian_common_mean_rel_err'], 1)} | "
            f"{_ratio(r['contact_force_measured_n'], r['contact_force_lian_n'])} | "
            f"{r['lian_skipped']}/{r['lian_points'] + r['lian_skipped']} | "
            f"{r['rupture_over_sc_model']:.4f} | {r['rupture_over_sc_intended']:.3f} | "
            f"{r['reach_over_sc_model']:.2f} | {'yes' if r['cut_by_reach'] else 'no'} |"
        )
    return lines


def _markdown_notes(rows: list[dict[str, Any]]) -> list[str]:
    lines = ["", "Sampling: the rupture separation is resolved to one record, "
              f"{max(r['resolution_m'] / r['sc_model_m'] for r in rows):.2%} of S_c at worst; "
              f"max off-axis force {max(r['max_off_axis_force_n'] for r in rows):.3g} N.", ""]
    worst_unrounded = max(r["coded_max_rel_err_unrounded"] for r in rows)
    lines += ["Notes:", "",
              f"- Force against the coded law: at most {max(r['coded_max_rel_err'] for r in rows):.1e} relative over all "
              "rows. LIGGGHTS creates its liquid fix with `default_value` printed by `%e`, so",
              "  surfaceLiquidContentInitial is rounded to 7 significant digits; ignoring that rounding the error is "
              f"up to {worst_unrounded:.1e} (harmless for the campaign, but it sets what 'exact' means here)."]
    for r in rows:
        if r["lian_skipped"]:
            lines.append(f"- {r['model']}, {r['bridge_volume']}, {r['pair']} pair: Lian's concave toroidal bridge "
                         f"has no solution for S < {r['lian_first_solved_m'] / r['sc_intended_m']:.3f} S_c(intended) "
                         f"({r['lian_skipped']} records skipped): the paper's volume "
                         f"{r['volume_intended_m3']:.3g} m^3 exceeds the largest concave toroidal bridge of this "
                         "pair at those gaps.")
    lines.append("")
    return lines


def _markdown_probes(result: dict[str, Any]) -> list[str]:
    """The bridge-formation check and the reach and viscous probes."""
    lines = ["## Bridge formation on approach (grains placed at 0.5 S_c, never in contact, w = 0.03, moisture, mean pair)",
              "", "| model | gap/S_c | force measured (N) | coded force if a bridge existed (N) | bridge formed |",
              "|---|---|---|---|---|"]
    for a in result["approach"]:
        lines.append(f"| {a['model']} | {a['gap_over_sc']:.2f} | {a['force_n']:.6g} | "
                     f"{a['coded_force_if_bridge_n']:.6g} | {'yes' if a['bridge_formed'] else 'no'} |")
    lines += ["", "## Probes (easo, moisture, w = 0.03, mean pair)", ""]
    for p in result["probes"]:
        if p["kind"] == "reach":
            lines.append(f"- reach probe: maxSeparationDistanceRatio {p['max_separation_ratio']:.5f}, i.e. "
                         f"(ratio - 1)(R1+R2) = {p['reach_m']:.4g} m = {p['reach_over_sc_model']:.2f} S_c; the bridge "
                         f"broke at S = {p['rupture_m']:.4g} m = {p['rupture_over_sc_model']:.4f} S_c "
                         f"(= {p['rupture_m'] / p['reach_m']:.4f} x (ratio - 1)(R1+R2)): cut = "
                         f"{'yes' if p['cut_by_reach'] else 'no'}.")
        else:
            lines.append(f"- viscous probe: pulled at {p['speed_m_s']:g} m/s (viscous up to "
                         f"{_pct(p['viscous_share_max'], 1)} of the capillary force): measured against coded "
                         f"capillary + viscous, max {p['coded_max_rel_err']:.1e}, RMS "
                         f"{p['coded_rms_rel_err']:.1e} (relative).")
    return lines


def markdown(result: dict[str, Any], point: dict[str, Any]) -> str:
    lines = (_markdown_head(point) + _markdown_rows(result["rows"]) + _markdown_notes(result["rows"])
             + _markdown_probes(result))
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m studies.capillary_validation", description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help="write the markdown table here")
    ap.add_argument("--sweep", type=Path, default=DEFAULT_SWEEP)
    ap.add_argument("--workdir", type=Path, default=None, help="keep the run directories here")
    args = ap.parse_args(argv)
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="pullapart_") as tmp:
        workdir = args.workdir or Path(tmp)
        result = run_table(workdir, args.sweep, log=lambda m: print(m, file=sys.stderr))
    text = markdown(result, wet_point(args.sweep))
    text += f"\nTotal wall time {time.monotonic() - start:.0f} s.\n"
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
