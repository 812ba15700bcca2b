"""One spring for a size distribution: the linear law's k_n and damping over a settled disk bed's contacts.

`numerics.contact_law: linear_paper` gives LIGGGHTS `hooke/stiffness` one k_n per atom-type pair (the mean
pair's, E x 1 m / 2) where the paper gives each pair E min(R_i,R_j)/(R_i+R_j). Each statepoint states the
error over independent pairs of the size distribution; this measures it over the pairs that touch in a
real bed (a packing puts small grains next to large ones at its own rate):

    python -m studies.contact_pairs runs/convergence_disks/beds/<bed_id>/bed.data [--youngs-pa 7e6]

It prints one line per quantity (Markdown), with the number of contacts.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from analysis.datafile import read_data_file
from analysis.packing import touching_pairs
from analysis.plane import box_to_plane, to_plane
from campaign.contact_law import pairs_error, paper_pair_kn_n_m


def bed_contact_error(data_path: Path, youngs_pa: float, restitution: float) -> dict:
    """The pair error over the touching pairs of one bed (the disks' x-y plane read as x-z)."""
    statepoint = json.loads((data_path.parent / "statepoint.json").read_text())
    grains = statepoint["point"]["grains"]
    data = read_data_file(data_path)
    atoms = to_plane(data.atoms, "disks")
    box = box_to_plane(data.box_m, "disks")
    length_m = float(box[0][1] - box[0][0])
    x = np.mod(atoms.x.to_numpy() - box[0][0], length_m)
    r = atoms.diameter.to_numpy() / 2
    pairs = touching_pairs(x, atoms.z.to_numpy(), r, length_m)
    ra, rb = r[pairs[:, 0]], r[pairs[:, 1]]
    err = pairs_error(ra, rb, grains["density_kg_m3"], youngs_pa, restitution, grains["diameter_mean_m"])
    rel = np.abs(err.kn_used_n_m / paper_pair_kn_n_m(ra, rb, youngs_pa) - 1.0)
    return {"contacts": int(len(pairs)), **err.as_record(), "kn_rel_error_median": float(np.median(rel)),
            "kn_rel_error_p95": float(np.quantile(rel, 0.95))}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bed_data", type=Path, help="a disk bed's bed.data (its statepoint.json beside it)")
    p.add_argument("--youngs-pa", type=float, default=7.0e6, help="E the linear law is taken at, Pa")
    p.add_argument("--restitution", type=float, default=0.9, help="the set restitution coefficient")
    args = p.parse_args(argv)
    for key, value in bed_contact_error(args.bed_data, args.youngs_pa, args.restitution).items():
        print(f"| {key} | {value:.4g} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
