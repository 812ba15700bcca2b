"""`make bench`: what this machine and the Debian binary deliver, and what the defaults cost.

1. Restitution against the time step: a head-on binary collision (the mean pair, and the bed's smallest
   with its largest grain) at each time-step fraction, run in LIGGGHTS with the contact block every
   campaign run uses, at ten phases of the contact onset within a step; min, mean and max against
   the set restitution. The cost of an impact scales as 1/fraction.
2. The dun2022 scene at its default settings, on one bed: the bed's preparation (dry, then wetted to
   w = 0.03), one dry and one wet impact at 5 m/s, and the same dry impact with every grain active and
   the flight integrated, whose loop gives the binary's particle-steps per second.
3. The faithful rung (70 GPa, every grain active, dt = t_c/10): its wall time per impact alone on a core
   is the CPU time of finished faithful impacts in any workspace under runs/ if there are any
   (`campaign converge sweeps/convergence_faithful.yaml`), otherwise projected from its particle-steps
   and the measured throughput.
4. The projected wall time of the whole dun2022 campaign with one run per core.

Everything is printed and written as JSON to runs/bench/ (latest.json and a dated copy), so figures
can be compared over time. `python -m benchmarks.run [--skip-scene]`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import statistics
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

from campaign.derive import derive_numerics, diameter_range_m, steps_for
from campaign.execution import execute
from campaign.executors.ordering import bed_work
from campaign.physics import Pair, contact_time_s
from campaign.plan import make_plan
from campaign.process import run_liggghts
from campaign.render import base_context, render
from campaign.spec import load_sweep, rung_sweep
from campaign.workspace import DONE, Workspace

ROOT = Path(__file__).resolve().parent.parent
SWEEP = ROOT / "sweeps" / "dun2022.yaml"
FRACTIONS = (0.05, 0.1, 0.2, 0.25)
PHASES = 10
FAITHFUL = {"numerics.stiffness_policy": "paper", "numerics.timestep_fraction": 0.1,
            "shortcuts.frozen_depth_diameters": None, "shortcuts.frozen_distance_diameters": None,
            "shortcuts.flight": "simulated", "shortcuts.sleep_after_impact_s": None}
"""The faithful rung's settings over dun2022's (sweeps/convergence.yaml names the same rung)."""


def collision_restitution(point: dict, d_a: float, d_b: float, fraction: float, speed: float,
                          workdir: Path) -> float:
    """Measured restitution of one head-on collision at relative speed 2 * speed."""
    point = {s: dict(b) for s, b in point.items()}
    point["numerics"]["timestep_fraction"] = fraction
    num = derive_numerics(point)
    m = point["material"]
    pair = Pair(d_a / 2, d_b / 2, point["grains"]["density_kg_m3"])
    t_c = contact_time_s(pair, num.youngs_modulus_pa, m["poissons_ratio"], num.characteristic_velocity_m_s,
                         m["restitution_coefficient"])
    gap = 0.2 * (d_a + d_b) / 2
    ctx = base_context(point, num, "bench")
    ctx["capillary"] = None
    ctx.update({
        "box": {"length_m": 20 * d_b, "half_width_m": d_b, "height_m": 10 * d_b, "z_m": 5 * d_b},
        "grain_a": {"x_m": 5 * d_b, "diameter_m": d_a},
        "grain_b": {"x_m": 5 * d_b + (d_a + d_b) / 2 + gap, "diameter_m": d_b},
        "density_kg_m3": point["grains"]["density_kg_m3"],
        "speed_m_s": speed,
        "steps": steps_for(gap / (2 * speed) + 2 * t_c, num.timestep_s),
    })
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.collision").write_text(render("collision.in.j2", ctx))
    result = run_liggghts(workdir, "in.collision")
    if result.error:
        raise RuntimeError(f"{workdir}: {result.error}")
    text = (workdir / "stdout.txt").read_text()
    va, vb = map(float, re.search(r"CAMPAIGN_COLLISION va (\S+) vb (\S+)", text).groups())
    return (vb - va) / (2 * speed)


def restitution_table(point: dict, tmp: Path) -> list[dict]:
    """Per fraction and pair: min, mean, max of e over PHASES contact-onset phases (the onset phase
    moves with the approach speed: 1.1% apart, over more than one step)."""
    e_set = point["material"]["restitution_coefficient"]
    dmin, dmax = diameter_range_m(point["grains"])
    dmean = point["grains"]["diameter_mean_m"]
    rows = []
    for f in FRACTIONS:
        for label, (a, b) in (("mean pair", (dmean, dmean)), ("smallest-largest", (dmin, dmax))):
            es = [collision_restitution(point, a, b, f, 0.5 * (1 + 0.011 * k), tmp / f"{label}_{f}_{k}")
                  for k in range(PHASES)]
            rows.append({"timestep_fraction": f, "pair": label, "e_min": min(es), "e_mean": statistics.mean(es),
                         "e_max": max(es), "worst_error": max(abs(e - e_set) for e in es) / e_set,
                         "relative_cost": 0.1 / f})
    return rows


def _pick(plan, velocity: float, moisture: float):
    return next(r for r in plan.impacts if r.incident_velocity == velocity and r.moisture == moisture
                and r.repeat == 0)


def _chain(bed) -> list:
    out = []
    while bed is not None:
        out.insert(0, bed)
        bed = bed.parent
    return out


def scene_costs(ws: Workspace) -> dict:
    """Bed preparation and impact costs of the dun2022 defaults, and the all-active throughput."""
    sweep = load_sweep(SWEEP)
    plan = make_plan(sweep)
    dry, wet = _pick(plan, 5.0, 0.0), _pick(plan, 5.0, 0.03)
    beds = {}
    for bed in _chain(wet.bed):
        if not ws.is_done(ws.bed_dir(bed.id)):
            status = execute(ws, bed)
            if status["state"] != DONE:
                raise RuntimeError(f"bed {bed.id} failed: {status.get('error')}")
        beds[bed_role(bed)] = ws.status(ws.bed_dir(bed.id))
    impacts = {}
    for name, run in (("dry", dry), ("wet", wet)):
        status = execute(ws, run)
        if status["state"] != DONE:
            raise RuntimeError(f"impact {run.id} failed: {status.get('error')}")
        impacts[name] = status
    active_sweep = rung_sweep(sweep, {k: v for k, v in FAITHFUL.items() if k.startswith("shortcuts.")})
    active = _pick(make_plan(active_sweep), 5.0, 0.0)
    for bed in _chain(active.bed):
        if not ws.is_done(ws.bed_dir(bed.id)):
            execute(ws, bed)
    status = execute(ws, active)
    cost = status.get("cost") or {}
    return {"plan": plan, "beds": beds, "impacts": impacts, "active": status,
            "particle_steps_per_s": cost["particle_steps"] / cost["loop_time_s"]}


def is_faithful(point: dict) -> bool:
    """A run of the dun2022 scene (all 5000 grains) at every setting of FAITHFUL: the rung this bench
    projects is the one it recognises among finished runs."""
    return point["grains"]["count"] == 5000 and all(
        point[section].get(field) == value
        for key, value in FAITHFUL.items() for section, field in [key.split(".", 1)])


def measured_faithful(runs_root: Path) -> dict | None:
    """The finished faithful impacts of any workspace under runs_root (convergence studies).

    Their wall times depend on what shared the cores (a faithful impact takes 20-45 minutes, and the
    studies run several at once); their CPU time is what one such impact costs a core of its own, which
    is its wall time when it runs alone (the binary is single-threaded: 12.6 s of wall for 12.25 s of CPU
    for a dun2022 impact alone, measured here). So the CPU time is the estimate of a lone run's wall."""
    cpu, wall, where = [], [], set()
    for status_path in sorted(runs_root.glob("*/impacts/*/status.json")):
        try:
            st = json.loads(status_path.read_text())
            sp = json.loads((status_path.parent / "statepoint.json").read_text())
        except (OSError, ValueError):
            continue
        if st.get("state") == DONE and st.get("cpu_time_s") and "point" in sp and is_faithful(sp["point"]):
            cpu.append(float(st["cpu_time_s"]))
            wall.append(float(st["wall_time_s"]))
            where.add(status_path.parent.parent.parent.name)
    if not cpu:
        return None
    return {"impacts": len(cpu), "cpu_s_mean": statistics.mean(cpu), "wall_s_mean_shared": statistics.mean(wall),
            "workspaces": sorted(where)}


def faithful_wall_s(throughput: float, runs_root: Path = ROOT / "runs") -> tuple[float, str]:
    """A faithful impact's wall time alone on a core: measured (CPU time of finished faithful impacts), else
    projected from its particle-steps over the measured all-active throughput."""
    found = measured_faithful(runs_root)
    if found:
        return found["cpu_s_mean"], (f"measured: mean CPU time of {found['impacts']} faithful impacts in "
                                     f"{', '.join(found['workspaces'])} (their wall, cores shared: "
                                     f"{found['wall_s_mean_shared']:.0f} s)")
    sweep = rung_sweep(load_sweep(SWEEP), FAITHFUL)
    point = _pick(make_plan(sweep), 5.0, 0.0).point
    num = derive_numerics(point)
    psteps = math.ceil(point["impact"]["t_end_s"] / num.timestep_s) * (point["grains"]["count"] + 1)
    return psteps / throughput, "projected: its particle-steps over the measured all-active throughput"


bed_role = bed_work
"""What a bed run does, which sets its cost: drop (a loose packing settled from scratch), relax (a
settled bed brought to another stiffness) or wet (a dry bed given its liquid)."""


def projected_campaign_s(plan, beds: dict, impacts: dict, jobs: int) -> float:
    """Every bed and impact of the dun2022 plan at the measured wall times, spread over `jobs` cores.

    `beds` holds the measured bed of each role (drop, relax, wet); every bed of the plan costs what the
    measured one of its role did. The beds of one seed form a chain (drop, relax, then wet), whose total
    bounds the wall time from below."""
    wall = {role: status["wall_time_s"] for role, status in beds.items()}
    n_dry = sum(1 for r in plan.impacts if r.moisture == 0)
    n_wet = len(plan.impacts) - n_dry
    work = sum(wall[bed_role(b)] for b in plan.beds) + n_dry * impacts["dry"]["wall_time_s"] \
        + n_wet * impacts["wet"]["wall_time_s"]
    return max(work / jobs, sum(wall.values()))


def _cpu_times(stat_text: str) -> tuple[int, int]:
    """(idle, total) jiffies of all cores from /proc/stat's first line (idle includes iowait)."""
    fields = [int(x) for x in stat_text.splitlines()[0].split()[1:]]
    return fields[3] + fields[4], sum(fields[:8])


def busy_fraction(seconds: float = 1.0, stat: Path = Path("/proc/stat")) -> float | None:
    """Share of all cores' time spent busy over the next `seconds`: whether other work shares the machine
    now (a load average lags a job that just ended by minutes). None where /proc/stat is not there."""
    try:
        idle0, total0 = _cpu_times(stat.read_text())
        time.sleep(seconds)
        idle1, total1 = _cpu_times(stat.read_text())
    except (OSError, ValueError, IndexError):
        return None
    return 1.0 - (idle1 - idle0) / (total1 - total0) if total1 > total0 else None


def cpu_model() -> str | None:
    """The processor's name: cloud VMs of one name differ in it, and the same faithful impacts have taken
    1192 and 1870 CPU s on two of them (2026-12-16 and 2026-12-22)."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return None
    fields = dict(line.split(":", 1) for line in lines[:30] if ":" in line)
    fields = {k.strip(): v.strip() for k, v in fields.items()}
    if "model name" not in fields:
        return None
    detail = ", ".join(f"{k} {fields[k]}" for k in ("cpu family", "model", "cpu MHz") if k in fields)
    return f"{fields['model name']} ({detail})" if detail else fields["model name"]


def _print_restitution(rows: list[dict]) -> None:
    for r in rows:
        print(f"{r['timestep_fraction']:9.2f} {r['pair']:>17} {r['e_min']:7.4f} {r['e_mean']:7.4f} "
              f"{r['e_max']:7.4f} {100 * r['worst_error']:11.2f} {r['relative_cost']:5.2f}")


def _scene_report(tmp: Path) -> dict:
    """The dun2022 scene's costs at its defaults: one bed chain, a dry and a wet impact, one with every
    grain active; the faithful impact's projected wall time and the campaign's."""
    start = time.monotonic()
    scene = scene_costs(Workspace(tmp / "scene"))
    beds, impacts, active = scene["beds"], scene["impacts"], scene["active"]
    faithful, source = faithful_wall_s(scene["particle_steps_per_s"])
    jobs = os.cpu_count() or 1
    return {
        "particle_steps_per_s": scene["particle_steps_per_s"],
        "bed_wall_s_default": sum(b["wall_time_s"] for b in beds.values()),
        "bed_chain": [{"role": role, "wall_time_s": b["wall_time_s"], "cpu_time_s": b.get("cpu_time_s")}
                      for role, b in beds.items()],
        "bed_roles": list(beds),
        "beds_planned": len(scene["plan"].beds),
        "impact_wall_s_default": impacts["dry"]["wall_time_s"],
        "impact_wall_s_default_wet": impacts["wet"]["wall_time_s"],
        "impact_cpu_s_default": impacts["dry"].get("cpu_time_s"),
        "impact_peak_memory_mb": max(s.get("peak_memory_mb") or 0 for s in (*impacts.values(), active)),
        "impact_wall_s_all_active": active["wall_time_s"],
        "impact_wall_s_faithful": faithful,
        "impact_wall_s_faithful_source": source,
        "projected_campaign_wall_s": projected_campaign_s(scene["plan"], beds, impacts, jobs),
        "projected_campaign_jobs": jobs,
        "scene_bench_wall_s": time.monotonic() - start,
        "busy_fraction_at_end": busy_fraction(),
    }


def _print_scene(report: dict) -> None:
    print("\n2. the dun2022 scene at its defaults (one bed, V_in = 5 m/s, one run at a time)")
    print(f"   binary throughput: {report['particle_steps_per_s']:.3g} particle-steps/s "
          "(every grain active)")
    print(f"   bed preparation: {report['bed_wall_s_default']:.1f} s wall ("
          + " + ".join(f"{b['wall_time_s']:.1f}" for b in report["bed_chain"]) + " s: "
          + ", ".join(report["bed_roles"]) + " to w = 0.03)")
    print(f"   impact: {report['impact_wall_s_default']:.1f} s dry, {report['impact_wall_s_default_wet']:.1f} s "
          f"wet; {report['impact_wall_s_all_active']:.1f} s dry with every grain active and the flight "
          f"integrated; peak memory {report['impact_peak_memory_mb']:.0f} MB")
    print(f"3. faithful impact: {report['impact_wall_s_faithful']:.0f} s wall ({report['impact_wall_s_faithful_source']})")
    print(f"4. projected dun2022 campaign (280 impacts, {report['beds_planned']} beds, "
          f"-j {report['projected_campaign_jobs']}): {report['projected_campaign_wall_s'] / 60:.1f} min")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-scene", action="store_true", help="only the restitution table (seconds)")
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "bench")
    args = parser.parse_args(argv)
    plan = make_plan(load_sweep(SWEEP))
    point = plan.impacts[0].point
    num = derive_numerics(point)
    report: dict = {"machine_cores": os.cpu_count(), "cpu_model": cpu_model(),
                     "date": datetime.now(UTC).isoformat(timespec="seconds"), "busy_fraction_at_start": busy_fraction()}
    if (report["busy_fraction_at_start"] or 0.0) > 0.2:
        print(f"note: {100 * report['busy_fraction_at_start']:.0f}% of the cores were busy at the start: other work "
              "shares them, and the wall times below are longer than on an idle machine")
    print(f"1. restitution against the time step (dun2022 contact model, E_sim = {num.youngs_modulus_pa:.3g} Pa, "
          f"set e = {point['material']['restitution_coefficient']}, {PHASES} contact-onset phases)")
    print(f"{'dt / t_c':>9} {'pair':>17} {'e min':>7} {'e mean':>7} {'e max':>7} {'worst err %':>11} {'cost':>5}")
    with tempfile.TemporaryDirectory() as tmp:
        rows = restitution_table(point, Path(tmp))
        _print_restitution(rows)
        report["restitution"] = rows
        if not args.skip_scene:
            report.update(_scene_report(Path(tmp)))
            _print_scene(report)
    args.out.mkdir(parents=True, exist_ok=True)
    text = json.dumps(report, indent=2, default=float) + "\n"
    (args.out / "latest.json").write_text(text)
    (args.out / f"bench-{report['date'].replace(':', '')}.json").write_text(text)
    print(f"\nwritten: {args.out / 'latest.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
