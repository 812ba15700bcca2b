"""Is the cheap bed the same packing? The soft settle (dun2022) against a settle at the impact's E.

`sweeps/bed_check.yaml` settles dun2022's first bed seeds at the impact's own E instead of dropping
them at 5e6 Pa and relaxing them. Both workspaces' `tables/beds.csv` hold each bed's packing
(analysis/packing.py), and the 5 m/s dry impacts of the same repeats hit the same points, so this
module puts the two side by side: per bed seed, porosity, coordination, surface roughness, depth and
the preparation cost (the whole chain of bed runs an impact's bed came from), then the paired
differences of the impacts' splash numbers. It writes Markdown (stdout or --out).

    python -m studies.bed_check [--cheap runs/dun2022] [--direct runs/bed_check] [--out FILE]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from analysis.claims import mean_estimate
from analysis.tables import read_table
from studies import emit

PACKING = {"packing.porosity": "porosity", "packing.coordination": "coordination",
           "packing.surface_roughness_diameters": "roughness (<d>)", "packing.depth_diameters": "depth (<d>)"}
SPLASH = ["e_r", "n_ej", "v_ej_launch", "crater_area_m2"]


def impact_beds(beds: pd.DataFrame) -> pd.DataFrame:
    """The dry beds impacts run on (the last of each seed's chain), with the CPU seconds of the whole
    chain that made them: a soft drop plus its relaxation, or one settle."""
    dry = beds[beds.moisture == 0].set_index("bed_id")
    parents = set(dry.parent_bed_id.dropna())
    leaves = dry[~dry.index.isin(parents)].copy()

    def chain_cpu(bed_id: str) -> float:
        total, node = 0.0, bed_id
        while isinstance(node, str) and node in dry.index:
            total += float(dry.loc[node, "cpu_time_s"])
            node = dry.loc[node, "parent_bed_id"]
        return total

    leaves["chain_cpu_s"] = [chain_cpu(i) for i in leaves.index]
    return leaves.reset_index().set_index("bed_index")


def packing_table(cheap: pd.DataFrame, direct: pd.DataFrame) -> str:
    """One row per bed seed both hold: each packing measure, cheap / direct, and the chain's cost."""
    a, b = impact_beds(cheap), impact_beds(direct)
    common = sorted(set(a.index) & set(b.index))
    head = ["bed seed"] + [f"{label} cheap / direct" for label in PACKING.values()] + ["CPU s cheap / direct"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i in common:
        cells = [str(i)] + [f"{a.loc[i, c]:.4g} / {b.loc[i, c]:.4g}" for c in PACKING]
        cells.append(f"{a.loc[i, 'chain_cpu_s']:.0f} / {b.loc[i, 'chain_cpu_s']:.0f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def paired_table(cheap_runs: pd.DataFrame, direct_runs: pd.DataFrame) -> str:
    """Cheap minus direct for each splash number, paired by V_in, moisture and repeat."""
    key = ["incident_velocity", "moisture", "repeat"]
    both = cheap_runs.merge(direct_runs, on=key, suffixes=("_cheap", "_direct"))
    lines = ["| observable | cheap mean | direct mean | cheap - direct [95%] | n |", "|---|---|---|---|---|"]
    for obs in SPLASH:
        if f"{obs}_cheap" not in both:
            continue
        diff = mean_estimate(both[f"{obs}_cheap"] - both[f"{obs}_direct"])
        interval = f"[{diff.low:.3g}, {diff.high:.3g}]" if diff.estimable else "(no interval)"
        lines.append(f"| {obs} | {both[f'{obs}_cheap'].mean():.3g} | {both[f'{obs}_direct'].mean():.3g} | "
                     f"{diff.value:+.3g} {interval} | {diff.n} |")
    return "\n".join(lines) + "\n"


def report(cheap_ws: Path, direct_ws: Path) -> str:
    parts = ["## Soft settle against a settle at the impact's E\n",
             f"cheap: `{cheap_ws}` (dropped at 5e6 Pa, relaxed to the impact's E); direct: `{direct_ws}` "
             "(dropped and cooled at the impact's E).\n"]
    tables = {(side, name): read_table(ws / "tables", name)
              for side, ws in (("cheap", cheap_ws), ("direct", direct_ws)) for name in ("beds", "runs")}
    missing = [f"{side} {name}" for (side, name), frame in tables.items() if frame is None]
    if missing:
        parts.append(f"not available yet (no tables: {', '.join(missing)}); run `campaign run sweeps/dun2022.yaml` "
                     "and `campaign run sweeps/bed_check.yaml` first\n")
        return "\n".join(parts)
    parts += [packing_table(tables["cheap", "beds"], tables["direct", "beds"]),
              "\nImpacts on those beds, paired (same bed seed and impact point):\n",
              paired_table(tables["cheap", "runs"], tables["direct", "runs"])]
    return "\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cheap", type=Path, default=Path("runs/dun2022"))
    parser.add_argument("--direct", type=Path, default=Path("runs/bed_check"))
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    text = report(args.cheap, args.direct)
    return emit(text, args.out)


if __name__ == "__main__":
    sys.exit(main())
