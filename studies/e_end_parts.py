"""Where a rung's E_end differs from its reference's, pair by pair: the incident grain's flight.

E_end (analysis/splash.py) is the kinetic energy of every grain at the fixed t_end = 0.05 s, when the
incident grain and the ejecta are mid-flight; the splash analysis splits it into the incident grain's,
the grains' in flight and the bed's. This study follows the incident grain of each pair of a convergence
workspace whose two runs are both here (their dumps stay with the machine that ran them): its kinetic
energy at the rebound sample (the e_r one) and at t_end, and its mechanical energy (kinetic plus m g z,
J; constant in free flight) at both. A grain still in flight at t_end keeps the rebound's mechanical
energy and has traded part of its kinetic energy for height, so a small difference in the rebound's
speed and angle becomes a larger relative difference in the kinetic energy left at t_end. It writes
Markdown (stdout or --out).

    python -m studies.e_end_parts [--workspace runs/convergence_faithful] [--rung dun2022]
                                  [--reference faithful] [--out FILE]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.constants import G_M_S2
from analysis.dumps import read_dump_stacked
from analysis.files import DUMP_INCIDENT, read_statepoint
from studies import emit
from studies.reproduction import md_table

RATIOS = ["e_r", "ke_rebound_j", "ke_t_end_j"]
"""Compared as rung / reference per pair; the mechanical energy is only compared with itself (its zero
is the box floor)."""


def flight_energies(track: pd.DataFrame, dt_s: float, rebound_time_s: float) -> dict[str, float]:
    """The incident grain's kinetic and mechanical energy (J, z in m from the box floor) at the sample
    nearest its rebound and at the last sample (t_end), from its dump: columns timestep, mass, z and
    the velocity components it holds (vx, vz; vy too in 3D)."""
    track = track.sort_values("timestep")
    v2 = sum(track[c].to_numpy(float) ** 2 for c in ("vx", "vy", "vz") if c in track)
    m = track["mass"].to_numpy(float)
    ke = 0.5 * m * v2
    mech = ke + m * G_M_S2 * track["z"].to_numpy(float)
    r = int(np.argmin(np.abs(track["timestep"].to_numpy(float) * dt_s - rebound_time_s)))
    return {"ke_rebound_j": float(ke[r]), "ke_t_end_j": float(ke[-1]), "mech_rebound_j": float(mech[r]),
            "mech_end_j": float(mech[-1])}


def run_energies(run_dir: Path, rebound_time_s: float) -> dict[str, float]:
    """flight_energies of one finished impact's dump.incident; NaN when the grain never rebounded."""
    if not math.isfinite(rebound_time_s):
        return dict.fromkeys(["ke_rebound_j", "ke_t_end_j", "mech_rebound_j", "mech_end_j"], math.nan)
    dt = read_statepoint(run_dir)["numerics"]["timestep_s"]
    return flight_energies(read_dump_stacked(run_dir / DUMP_INCIDENT), dt, rebound_time_s)


def local_rows(workspace: Path, rungs: list[str]) -> pd.DataFrame:
    """The study's rows (tables/convergence_runs.csv) of these rungs whose run folder is here, with the
    incident grain's flight energies."""
    runs = pd.read_csv(workspace / "tables" / "convergence_runs.csv")
    runs = runs[runs.rung.isin(rungs)]
    here = runs[[(workspace / "impacts" / r / DUMP_INCIDENT).exists() for r in runs.run_id]].copy()
    energies = [run_energies(workspace / "impacts" / r.run_id, r.rebound_time_s) for r in here.itertuples()]
    return pd.concat([here.reset_index(drop=True), pd.DataFrame(energies)], axis=1)


def pair_ratios(rows: pd.DataFrame, rung: str, reference: str) -> pd.DataFrame:
    """Per pair (pair_key) where both rungs have the run: each RATIOS quantity's ratio rung / reference,
    and how far the incident grain's mechanical energy moved between rebound and t_end in each rung."""
    a = rows[rows.rung == rung].set_index("pair_key")
    b = rows[rows.rung == reference].set_index("pair_key")
    common = a.index.intersection(b.index)
    a, b = a.loc[common], b.loc[common]
    out = a[["moisture", "incident_velocity", "repeat"]].copy()
    for q in RATIOS:
        out[f"{q} ratio"] = a[q] / b[q]
    for name, side in ((rung, a), (reference, b)):
        out[f"mech drift {name}"] = (side.mech_end_j - side.mech_rebound_j) / side.mech_rebound_j
    return out.sort_values(["moisture", "incident_velocity", "repeat"]).reset_index(drop=True)


def report(workspace: Path, rung: str, reference: str) -> str:
    rows = local_rows(workspace, [rung, reference])
    table = pair_ratios(rows, rung, reference)
    head = (f"# The incident grain's flight, {rung} against {reference}\n\n"
            f"Pairs of `{workspace}` whose two runs are on this machine: {len(table)}. Ratios {rung} / "
            f"{reference}; mech drift: (E_mech at t_end - E_mech at rebound) / E_mech at rebound, where "
            "E_mech = KE + m g z of the incident grain (0 to rounding while it flies; negative once it "
            "has hit the bed again).\n\n")
    rows = [[f"{v:.4g}" for v in r] for r in table.itertuples(index=False)]
    return head + "\n".join(md_table(list(table.columns), rows)) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--workspace", type=Path, default=Path("runs/convergence_faithful"))
    parser.add_argument("--rung", default="dun2022")
    parser.add_argument("--reference", default="faithful")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    if not (args.workspace / "tables" / "convergence_runs.csv").exists():
        print(f"{args.workspace}/tables/convergence_runs.csv is missing: run `campaign converge` on the "
              "study first (`make faithful-tables` for runs/convergence_faithful)", file=sys.stderr)
        return 2
    return emit(report(args.workspace, args.rung, args.reference), args.out)


if __name__ == "__main__":
    raise SystemExit(main())
