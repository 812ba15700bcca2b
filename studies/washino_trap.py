"""Why a washino wet bed of the paper's bridge volume does not come to rest, measured on the binary.

Two scenes, both rendered from the tool's own partials (header, contact, liquid_state, rest_check):

- `pair`: pairs of mean grains of the washino sweep's wet point, one grain held, the other pulled apart by
  a constant load inside washino's force jump at contact (analysis/washino_jump.py). It prints, per
  variant (time step, restitution, viscosity, min_separation_ratio), the largest speed and the gap range
  over the last steps: a pair caught in the jump oscillates across contact and never rests.
- `bed`: a wet bed's own deck (a workspace's beds/<id>/in.bed with its parent.data), cooled as the deck
  does, then dumped (grains and pair forces) for a stretch. It prints how many contacts sit within a few nm
  of contact (caught in the jump), their tangential force against the other contacts', which grains move
  faster than the rest speed, and which creep (mean speed over a check above it).

- `background`: a workspace's finished impacts, read without LIGGGHTS: how far the mobile grains away from
  the impact (15 to 25 <d> from its point, inside the frozen-distance shortcut's mobile stretch) moved
  between the bed and the impact's last snapshot, wet against its dry pair: the creep a wet bed carries
  into its impacts.

    python -m studies.washino_trap pair runs/diag/pair_study
    python -m studies.washino_trap bed runs/washino/beds/<wet bed id> runs/diag/bed_study [--rest-speed 3e-4] [--reuse]
    python -m studies.washino_trap background runs/washino
    python -m studies.washino_trap against runs/report_washino OTHER_REPORT --bond 79

- `against`: two reported workspaces' wet impacts paired on (V_in, repeat), the same impact points on wet
  beds of the same dry packing: the mean difference of each observable (first minus second) with its 95%
  interval over the impact points. With --bond, the second workspace's wet runs at that Bond number.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from analysis.dumps import pair_gran_local_columns, read_dump, read_local_dump
from analysis.full_frames import read_full_frames
from analysis.washino_jump import ContactJump, contact_jump

TRAPPED_GAP_M = 2e-9
"""A contact within this of zero overlap (either side) counts as caught in the jump: the pair scene's
oscillation stays within +-3 nm, a resting contact of the bed overlaps by 2.7e-8 m (median)."""

PAIR_DECK = """{% from "partials/rest_check.j2" import rest_setup, rest_loop with context %}
{% include "partials/header.j2" %}
region box block 0.0 {{ length_m | num }} -{{ diameter_m | num }} {{ diameter_m | num }} 0.0 {{ (2 * z_m) | num }} units box
create_box 1 box
{% include "partials/contact.j2" %}
{% for pair in pairs %}
create_atoms 1 single {{ pair.x_m | num }} 0.0 {{ z_m | num }} units box
create_atoms 1 single {{ (pair.x_m + pair.centres_m) | num }} 0.0 {{ z_m | num }} units box
{% endfor %}
set group all diameter {{ diameter_m | num }} density {{ density_kg_m3 | num }}
{% include "partials/liquid_state.j2" %}
unfix gravi
{% for pair in pairs %}
group mover{{ loop.index }} id {{ 2 * loop.index }}
fix pull{{ loop.index }} mover{{ loop.index }} addforce {{ pair.load_n | num }} 0.0 0.0
{% endfor %}
group movers union{% for pair in pairs %} mover{{ loop.index }}{% endfor %}

fix integr movers nve/sphere
{% if settle %}
{{ rest_setup() }}thermo_style custom step atoms c_vmaxc{% if settle.rest_measure == "mean_speed" %} c_vmeanc{% endif %}

thermo {{ settle.chunk_steps }}
{{ rest_loop("quiet", "quieting", "settled", settle) }}
print "CAMPAIGN_SETTLED"
jump SELF end
label unsettled
print "CAMPAIGN_UNSETTLED"
label end
{% else %}
variable gap equal x[2]-x[1]-{{ diameter_m | num }}
variable v2 equal vx[2]
thermo_style custom step v_gap v_v2
thermo 1
run {{ steps }}
{% endif %}
"""
"""Pairs of mean grains in a row, one held and one pulled apart by its load each; with `settle`, the bed
deck's rest checks; without, `steps` steps with the first pair's gap and speed at every step."""


def wet_point() -> dict[str, Any]:
    """The washino sweep's first wet bed's point (the paper's bridge, gamma = 0.025 N/m)."""
    from campaign.plan import make_plan
    from campaign.spec import load_sweep

    sweeps = Path(__file__).resolve().parent.parent / "sweeps"
    plan = make_plan(load_sweep(sweeps / "bond_scan_washino_paper.yaml"))
    return next(b for b in plan.beds if b.point["liquid"].get("moisture", 0) > 0).point


def mean_pair_jump(point: dict[str, Any]) -> ContactJump:
    """washino's two pulls at contact on two mean grains of this point, with the paper's bridge, N."""
    from campaign.liquid import capillary_block

    r = point["grains"]["diameter_mean_m"] / 2
    block = capillary_block(point)
    return contact_jump(r, r, 0.4 / 3 * math.pi * 2 * r**3, block.surface_tension_n_m)


def pair_context(point: dict[str, Any], loads_n: list[float], settle: dict | None = None,
                 steps: int = 0, **changes: dict[str, Any]) -> dict[str, Any]:
    """The PAIR_DECK context: one pair per load (N), each started at its own overlap (1e-5 to 1e-4 <d>) so
    that their oscillations are out of phase; `changes` overrides blocks of the deck context (e.g.
    numerics={"timestep_s": ...}, capillary={"viscosity_pa_s": 0.0})."""
    from campaign.derive import derive_numerics
    from campaign.render import base_context

    ctx = base_context(point, derive_numerics(point), "washino_pair")
    for block, values in changes.items():
        ctx[block] = {**ctx[block], **values}
    d = point["grains"]["diameter_mean_m"]
    pairs = [{"x_m": (2 + 4 * i) * d, "load_n": load, "centres_m": d * (1 - 1e-5 * (1 + 9 * i / len(loads_n)))}
             for i, load in enumerate(loads_n)]
    ctx.update(length_m=(4 * len(pairs) + 2) * d, diameter_m=d, z_m=10 * d, pairs=pairs,
               density_kg_m3=point["grains"]["density_kg_m3"], settle=settle, steps=steps)
    return ctx


def run_pair_deck(folder: Path, ctx: dict[str, Any]) -> tuple[str, float]:
    """Render and run one pair deck in `folder`; its log text and CPU seconds."""
    from campaign.process import run_liggghts
    from campaign.render import environment

    folder.mkdir(parents=True, exist_ok=True)
    (folder / "in.pair").write_text(environment().from_string(PAIR_DECK).render(**ctx))
    result = run_liggghts(folder, "in.pair")
    if result.error is not None:
        raise RuntimeError(f"{folder}: {result.error}")
    return (folder / "log.liggghts").read_text(), result.cpu_time_s


def oscillation(log_text: str, after_step: int, before_step: float = math.inf) -> dict[str, float]:
    """From a pair deck's per-step thermo (step, gap m, speed m/s): the largest |speed| (m/s), the gap's
    range (m) and the share of steps apart, over the steps after `after_step` (and up to `before_step`)."""
    rows = [line.split() for line in log_text.splitlines()]
    data = np.array([[float(x) for x in r] for r in rows if len(r) == 3 and r[0].isdigit()])
    late = data[(data[:, 0] > after_step) & (data[:, 0] <= before_step)]
    return {"max_speed_m_s": float(np.abs(late[:, 2]).max()), "gap_min_m": float(late[:, 1].min()),
            "gap_max_m": float(late[:, 1].max()), "share_apart": float((late[:, 1] > 0).mean())}


def trap_summary(atoms: pd.DataFrame, pairs: pd.DataFrame, rest_speed_m_s: float,
                 gap_m: float = TRAPPED_GAP_M) -> dict[str, float]:
    """One snapshot of a wet bed: its bridges (touching: delta > 0; apart: delta < 0), the contacts within
    gap_m of zero overlap and the grains in them, the grains faster than rest_speed_m_s and how many of them
    are in such a contact, and the median tangential force (N) of the trapped and of the other contacts."""
    trapped = (pairs.delta.abs() < gap_m).to_numpy()
    touching = (pairs.delta > 0).to_numpy()
    in_trap = set(pairs.loc[trapped, ["id1", "id2"]].to_numpy().ravel())
    speed = np.hypot(atoms.vx, atoms.vz)
    fast = set(atoms.id[speed > rest_speed_m_s])
    ft = np.sqrt(pairs.ftx**2 + pairs.fty**2 + pairs.ftz**2).to_numpy()
    return {"bridges touching": int(touching.sum()), "bridges apart": int((~touching).sum()),
            "trapped contacts": int(trapped.sum()), "grains in a trapped contact": len(in_trap),
            "grains": len(atoms), "grains faster than rest": len(fast),
            "of them in a trapped contact": len(fast & in_trap),
            "median |F_t| other contacts (N)": float(np.median(ft[touching & ~trapped])),
            "median |F_t| trapped contacts (N)": float(np.median(ft[trapped]))}


def near_rupture(atoms: pd.DataFrame, pairs: pd.DataFrame, share: float = 0.01) -> dict[str, int]:
    """The bridges apart whose gap is within `share` of their rupture distance S_c (the paper's volume,
    0.4/3 pi (R1^3 + R2^3), theta = 0), and the count in the next band in: a pair that formed and broke
    at S_c step after step would pile up in the first."""
    from analysis.capillary import rupture_distance_m

    radius = atoms.set_index("id").radius
    r1, r2 = radius[pairs.id1].to_numpy(), radius[pairs.id2].to_numpy()
    ratio = -pairs.delta.to_numpy() / rupture_distance_m(0.4 / 3 * np.pi * (r1**3 + r2**3), 0.0)
    return {"bridges within 1% below S_c": int(((ratio > 1 - share) & (ratio <= 1)).sum()),
            "bridges 1-2% below S_c": int(((ratio > 1 - 2 * share) & (ratio <= 1 - share)).sum()),
            "bridges beyond S_c": int((ratio > 1).sum())}


def creep(first: pd.DataFrame, last: pd.DataFrame, interval_s: float, length_m: float,
          rest_speed_m_s: float) -> dict[str, float]:
    """Each grain's mean speed between two snapshots (x periodic over length_m), m/s: the largest, how many
    grains exceed rest_speed_m_s, and the 99th percentile displacement, m."""
    a, b = first.sort_values("id"), last.sort_values("id")
    dx = b.x.to_numpy() - a.x.to_numpy()
    dx -= length_m * np.round(dx / length_m)
    disp = np.hypot(dx, b.z.to_numpy() - a.z.to_numpy())
    mean = disp / interval_s
    return {"largest mean speed (m/s)": float(mean.max()), "grains above rest": int((mean > rest_speed_m_s).sum()),
            "p99 displacement (m)": float(np.quantile(disp, 0.99))}


PAIR_VARIANTS = {"as the bed deck": {}, "dt / 2": {"dt": 0.5}, "dt / 4": {"dt": 0.25},
                 "restitution 0.5": {"contact": {"restitution_coefficient": 0.5}},
                 "restitution 0.99": {"contact": {"restitution_coefficient": 0.99}},
                 "viscosity 0": {"capillary": {"viscosity_pa_s": 0.0}},
                 "min_separation_ratio 0.01": {"capillary": {"min_separation_ratio": 0.01}}}
"""The variants the pair scene runs: none of them brings a caught pair to rest."""


def pair_study(out: Path) -> str:
    """Run every PAIR_VARIANTS on one pair at the middle of the jump (and one below it), 40,000 steps each
    (in the bed deck's time step); a Markdown table of the oscillation over the last 10,000, and its
    largest speed over steps 10,000-20,000 (a decaying one would differ)."""
    point = wet_point()
    jump = mean_pair_jump(point)
    middle = (jump.touching_n + jump.apart_n) / 2
    lines = [f"jump: touching {jump.touching_n:.4g} N, just apart {jump.apart_n:.4g} N; load {middle:.4g} N",
             "", "| variant | load (N) | max speed (m/s), steps 10-20k | max speed (m/s) | gap (m) | share apart | CPU s |",
             "|---|---|---|---|---|---|---|"]
    runs = [(name, middle, v) for name, v in PAIR_VARIANTS.items()] + [("below the jump", jump.touching_n / 2, {})]
    for name, load, variant in runs:
        variant = dict(variant)
        scale = variant.pop("dt", 1.0)
        ctx = pair_context(point, [load], steps=round(40_000 / scale), **variant)
        ctx["numerics"] = {**ctx["numerics"], "timestep_s": ctx["numerics"]["timestep_s"] * scale}
        log, cpu = run_pair_deck(out / name.replace(" ", "_").replace("/", "over"), ctx)
        o = oscillation(log, round(30_000 / scale))
        early = oscillation(log, round(10_000 / scale), round(20_000 / scale))["max_speed_m_s"]
        lines.append(f"| {name} | {load:.3g} | {early:.2e} | {o['max_speed_m_s']:.2e} | {o['gap_min_m']:.2e} .. "
                     f"{o['gap_max_m']:.2e} | {o['share_apart']:.2f} | {cpu:.1f} |")
    return "\n".join(lines)


def diag_deck(bed_deck: str, cool_steps: int, chunk_steps: int, dump_every: int, dump_chunks: int,
              quiet_chunks: int = 0) -> str:
    """A wet bed's deck cut after its setup: cooled by its own drag for cool_steps, then dumped (grains and
    pair forces every dump_every steps) for dump_chunks checks of chunk_steps each, the drag still on; then
    quiet_chunks more checks without the drag (as the deck's own quiet check), still dumped."""
    head, sep, _ = bed_deck.partition("# the liquid: every grain")
    if not sep:
        raise ValueError("not a wet bed deck: no liquid block")
    head = head.replace("pair_coeff * *\n", "pair_coeff * *\ncompute pgl all pair/gran/local pos id force "
                        "force_normal force_tangential delta\n", 1)
    gamma = bed_deck.split("fix cool all viscous ", 1)[1].split()[0]
    columns = " ".join(f"c_pgl[{i}]" for i in range(1, 20))
    return head + f"""run 0
fix_modify liquidtransfer integrate stop
fix integr all nve/sphere
thermo_style custom step time atoms ke c_vmaxc
thermo {chunk_steps}
thermo_modify lost error norm no
fix cool all viscous {gamma}
run {cool_steps}
dump da all custom {dump_every} dump.atoms id radius x z vx vz
dump dl all local {dump_every} dump.pairs {columns}
run {dump_chunks * chunk_steps}
""" + (f"unfix cool\nrun {quiet_chunks * chunk_steps}\n" if quiet_chunks else "")


def _fmt(values: dict[str, float]) -> str:
    return "; ".join(f"{k} {v}" if isinstance(v, int) else f"{k} {v:.3g}" for k, v in values.items())


def bed_study(bed_dir: Path, out: Path, cool_steps: int = 7440, dump_chunks: int = 3, quiet_chunks: int = 12,
              rest_speed_m_s: float | None = None, reuse: bool = False) -> str:
    """Run diag_deck on a wet bed folder (or, with reuse, read the dumps a run left in out) and summarise
    its first and last dumps against rest_speed_m_s (default: the bed's own rest speed), Markdown."""
    import json

    from campaign.process import run_liggghts

    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile((bed_dir / "parent.data").resolve(), out / "parent.data")
    sp = json.loads((bed_dir / "statepoint.json").read_text())
    chunk, dt = sp["settle"]["chunk_steps"], sp["numerics"]["timestep_s"]
    rest = rest_speed_m_s or sp["point"]["bed"]["wet_relax_velocity_m_s"]
    cpu = float("nan")
    if not reuse:
        (out / "in.bed").write_text(diag_deck((bed_dir / "in.bed").read_text(), cool_steps, chunk, chunk,
                                              dump_chunks, quiet_chunks))
        result = run_liggghts(out, "in.bed")
        if result.error is not None:
            raise RuntimeError(f"{out}: {result.error}")
        cpu = result.cpu_time_s
    snaps = read_dump(out / "dump.atoms")
    local = read_local_dump(out / "dump.pairs", columns=pair_gran_local_columns(
        "pos id force force_normal force_tangential delta"))
    length = float(snaps[0].box_m[0, 1] - snaps[0].box_m[0, 0])
    lines = [f"bed {bed_dir.name}: cooled {cool_steps} steps ({cool_steps * dt:.4g} s), then {dump_chunks} "
             f"checks of {chunk} steps with the drag and {quiet_chunks} without; rest speed {rest:g} m/s; "
             f"CPU {cpu:.1f} s", ""]
    drag_off = cool_steps + dump_chunks * chunk
    for snap, pairs in ((snaps[0], local[0]), (snaps[-1], local[-1])):
        lines.append(f"step {snap.timestep}: " + _fmt({**trap_summary(snap.atoms, pairs.entries, rest),
                                                        **near_rupture(snap.atoms, pairs.entries)}))
    for s0, s1 in zip(snaps[:-1], snaps[1:]):
        c = creep(s0.atoms, s1.atoms, (s1.timestep - s0.timestep) * dt, length, rest)
        drag = "drag off" if s0.timestep >= drag_off else "drag on"
        lines.append(f"steps {s0.timestep}-{s1.timestep} ({drag}): " + _fmt(c))
    return "\n".join(lines)


AWAY_DIAMETERS = (15.0, 25.0)
"""The band of distances from the impact point (in <d>) whose grains the background reads: beyond the
splash of a dry impact, inside the mobile stretch (shortcuts.frozen_distance_diameters 25)."""


def away_motion(impact_dir: Path, moved_diameters: float = 0.1) -> dict[str, float]:
    """One impact: of the grains AWAY_DIAMETERS from its point, how many moved more than moved_diameters
    <d> between the bed and the last snapshot of dump.full, and the largest move, in <d>."""
    import json

    from analysis.datafile import read_data_file

    sp = json.loads((impact_dir / "statepoint.json").read_text())
    d = sp["point"]["grains"]["diameter_mean_m"]
    length, target = sp["derived"]["bed_length_m"], sp["derived"]["target_x_m"]
    bed = read_data_file(impact_dir / "bed.data").atoms.set_index("id")
    last = read_full_frames(impact_dir)[-1].atoms.set_index("id")
    both = last.index.intersection(bed.index)
    dx = last.x[both].to_numpy() - bed.x[both].to_numpy()
    dx -= length * np.round(dx / length)
    move = np.hypot(dx, last.z[both].to_numpy() - bed.z[both].to_numpy()) / d
    off = np.abs(bed.x[both].to_numpy() - target)
    off = np.minimum(off, length - off) / d
    band = (off > AWAY_DIAMETERS[0]) & (off < AWAY_DIAMETERS[1])
    return {"grains": int(band.sum()), "moved": int((move[band] > moved_diameters).sum()),
            "largest": float(move[band].max())}


def background(ws: Path) -> str:
    """away_motion for every finished impact of a workspace, wet beside its dry pair (same repeat and
    V_in), as a Markdown table and the paired mean difference of the moved counts with its 95% interval."""
    import json

    from scipy import stats

    rows = []
    for folder in sorted((ws / "impacts").iterdir()):
        status = json.loads((folder / "status.json").read_text())
        if status.get("state") != "done":
            continue
        sp = json.loads((folder / "statepoint.json").read_text())
        key = (sp["point"]["impact"]["incident_velocity_m_s"], sp["identity"].get("repeat"))
        rows.append({"v_in": key[0], "repeat": key[1], "w": sp["point"]["liquid"].get("moisture", 0.0),
                     **away_motion(folder)})
    frame = pd.DataFrame(rows)
    dry, wet = (frame[frame.w == 0], frame[frame.w > 0])
    pairs = dry.merge(wet, on=["v_in", "repeat"], suffixes=("_dry", "_wet")).sort_values(["v_in", "repeat"])
    lines = ["| V_in (m/s) | repeat | grains away | moved > 0.1 <d> dry, wet | largest move dry, wet (<d>) |",
             "|---|---|---|---|---|"]
    lines += [f"| {r.v_in:g} | {r.repeat} | {r.grains_wet} | {r.moved_dry}, {r.moved_wet} | "
              f"{r.largest_dry:.3g}, {r.largest_wet:.3g} |" for r in pairs.itertuples()]
    diff = (pairs.moved_wet - pairs.moved_dry).to_numpy(float)
    half = stats.t.ppf(0.975, len(diff) - 1) * diff.std(ddof=1) / math.sqrt(len(diff))
    lines.append(f"\nwet - dry moved grains: {diff.mean():.3g} +- {half:.3g} (95%, n = {len(diff)} pairs)")
    return "\n".join(lines)


AGAINST_OBSERVABLES = ("n_ej", "v_ej_launch", "e_r", "rose_pulled_back_fraction", "crater_area_m2", "n_rose",
                       "n_bridges_apart")
"""The per-impact numbers `against` compares (tables/runs.csv columns)."""


def against(first: Path, second: Path, bond: float | None = None) -> str:
    """Paired differences first - second of AGAINST_OBSERVABLES over their shared wet impacts (Markdown):
    each impact point's mean difference over V_in, then a t-interval over the points (NaN-free pairs only)."""
    from scipy import stats

    def wet(ws: Path) -> pd.DataFrame:
        runs = pd.read_csv(ws / "tables" / "runs.csv")
        runs = runs[runs.moisture > 0]
        if bond is not None and ws == second:
            runs = runs[np.isclose(runs["capillary.bond_number"], bond, rtol=1e-3)]
        return runs.set_index(["incident_velocity", "repeat"])

    a, b = wet(first), wet(second)
    shared = a.index.intersection(b.index)
    lines = [f"{first.name} - {second.name}" + (f" (Bo = {bond:g})" if bond is not None else "")
             + f": {len(shared)} paired wet impacts", "",
             "| observable | first mean | second mean | difference [95%] | points |", "|---|---|---|---|---|"]
    for name in AGAINST_OBSERVABLES:
        diff = (a.loc[shared, name] - b.loc[shared, name]).dropna()
        per_point = diff.groupby(level="repeat").mean().to_numpy(float)
        n = len(per_point)
        half = stats.t.ppf(0.975, n - 1) * per_point.std(ddof=1) / math.sqrt(n) if n > 1 else float("nan")
        lines.append(f"| {name} | {a.loc[shared, name].mean():.3g} | {b.loc[shared, name].mean():.3g} | "
                     f"{per_point.mean():.3g} [{per_point.mean() - half:.3g}, {per_point.mean() + half:.3g}] | {n} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="scene", required=True)
    sub.add_parser("pair").add_argument("out", type=Path)
    bed = sub.add_parser("bed")
    bed.add_argument("bed_dir", type=Path)
    bed.add_argument("out", type=Path)
    bed.add_argument("--rest-speed", type=float, default=None, help="m/s (default: the bed's own)")
    bed.add_argument("--reuse", action="store_true", help="read the dumps already in OUT, run nothing")
    sub.add_parser("background").add_argument("ws", type=Path)
    pair_of = sub.add_parser("against")
    pair_of.add_argument("first", type=Path)
    pair_of.add_argument("second", type=Path)
    pair_of.add_argument("--bond", type=float, default=None, help="the second workspace's Bond number")
    args = parser.parse_args(argv)
    if args.scene == "pair":
        text = pair_study(args.out)
    elif args.scene == "bed":
        text = bed_study(args.bed_dir, args.out, rest_speed_m_s=args.rest_speed, reuse=args.reuse)
    elif args.scene == "background":
        text = background(args.ws)
    else:
        text = against(args.first, args.second, args.bond)
    sys.stdout.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
