"""`make bench`, part 3: what a finished campaign's own records say about where its wall time went.

Read from a workspace (never run): history.csv's last finished `campaign run` (its wall seconds and -j)
and every run's status.json and statepoint.json (when it ended, its wall and CPU seconds, what it
needed; a bed taken from the bed store, campaign/bedstore.py, took only its taking's seconds).

- critical path: the longest chain of runs, each waiting for the one before (a drop, its relaxation,
  its wetting, one impact): no number of cores makes the campaign shorter than it;
- idle core-seconds: -j x the campaign's wall seconds - the runs' wall seconds (the tool's own work
  between runs counts as idle: no LIGGGHTS ran in that slot);
- bed preparation per method (`bed.preparation`, "drop" where a run does not record it) and kind of work
  (drop, relax, wet): beds, mean CPU seconds with a 95% t interval, and the beds' share of the CPU;
- the projected campaign: the workspace's sweep (sweep.json) from an empty workspace at the measured mean
  seconds of each kind of work, played through -j slots (campaign/executors/ordering.py): in the
  longest-first order, in the order before it, and with every bed from the store;
- the impacts against the binary: their integrated particle-steps per CPU second against the binary's
  own particle-steps per second (benchmarks.run's all-active impact, read from runs/bench/latest.json).

`python -m benchmarks.record --workspace runs/dun2022` prints it and writes runs/bench/record.json.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pandas as pd

from analysis.files import BEDS, DONE, HISTORY, SWEEP, impacts_dir, read_json
from analysis.stats import t_quantile_95
from campaign.bedstore import FROM_STORE
from campaign.executors.ordering import PRIOR_S, longest_first, plan_order, simulate, work_kind

ROOT = Path(__file__).resolve().parent.parent
SLACK_S = 2.0
"""A run belongs to the last campaign if it ended within its wall time plus this (statuses keep whole
seconds)."""


@dataclass(frozen=True)
class Record:
    """One finished run as its files recorded it."""

    id: str
    kind: str
    work: str
    needs: str | None
    end_s: float
    """When it ended (or was taken from the store), Unix seconds."""
    wall_s: float
    """Its wall seconds in this workspace (a bed from the store: the taking's)."""
    settle_wall_s: float
    """Its wall seconds where it ran (a bed from the store: the settling's, elsewhere)."""
    cpu_s: float
    method: str
    from_store: bool
    cost: dict


def _unix(text: str | None) -> float | None:
    try:
        return datetime.fromisoformat(text).timestamp() if text else None
    except ValueError:
        return None


def _record(folder: Path) -> Record | None:
    """The run of one folder, or None when it is not done or its files cannot be read."""
    st, sp = read_json(folder / "status.json"), read_json(folder / "statepoint.json")
    if not st or not sp or st.get("state") != DONE or st.get("wall_time_s") is None:
        return None
    kind, point = sp.get("kind"), sp.get("point") or {}
    taken = st.get(FROM_STORE)
    end = _unix(taken["taken"] if taken else st.get("finished"))
    if kind not in ("bed", "impact") or end is None:
        return None
    parent = sp.get("parent_bed_id") if kind == "bed" else sp.get("bed_id")
    shape = SimpleNamespace(kind=kind, point=point, parent=parent if kind == "bed" else None)
    return Record(id=str(sp.get("id")), kind=kind, work=work_kind(shape), needs=parent, end_s=end,
                  wall_s=float(taken["take_wall_s"]) if taken else float(st["wall_time_s"]),
                  settle_wall_s=float(st["wall_time_s"]), cpu_s=0.0 if taken else float(st.get("cpu_time_s") or 0.0),
                  method=str((point.get("bed") or {}).get("preparation") or "drop"), from_store=bool(taken),
                  cost=st.get("cost") or {})


def read_records(root: Path) -> list[Record]:
    """Every finished bed and impact of the workspace."""
    folders = [*sorted((root / BEDS).glob("*/")), *sorted(impacts_dir(root).glob("*/"))]
    return [r for r in (_record(f) for f in folders) if r is not None]


def last_campaign(root: Path) -> dict[str, Any] | None:
    """history.csv's last `campaign run` (finished or interrupted: its wall seconds are spent either way):
    started (Unix s), wall_s, jobs, ended; None without one."""
    try:
        history = pd.read_csv(root / HISTORY)
    except (OSError, ValueError):
        return None
    if history.empty:
        return None
    row = history.iloc[-1]
    started = _unix(str(row.started_utc).replace("Z", "+00:00"))
    if started is None:
        return None
    return {"started_s": started, "wall_s": float(row.wall_s), "jobs": int(row.jobs),
            "ended": str(row.get("ended", "finished"))}


def in_campaign(records: list[Record], campaign: dict[str, Any] | None) -> list[Record]:
    """The runs that ended within the campaign (all of them when no history says when it ran)."""
    if campaign is None:
        return records
    start, end = campaign["started_s"] - SLACK_S, campaign["started_s"] + campaign["wall_s"] + SLACK_S
    return [r for r in records if start <= r.end_s <= end]


def critical_path(records: list[Record]) -> tuple[float, list[Record]]:
    """The longest chain of runs by wall seconds, each needing the one before, and its runs."""
    by_id = {r.id: r for r in records}
    best: dict[str, tuple[float, list[Record]]] = {}

    def chain(r: Record) -> tuple[float, list[Record]]:
        if r.id not in best:
            before = chain(by_id[r.needs]) if r.needs in by_id else (0.0, [])
            best[r.id] = (before[0] + r.wall_s, [*before[1], r])
        return best[r.id]

    return max((chain(r) for r in records), key=lambda found: found[0], default=(0.0, []))


def mean_interval(values: list[float]) -> dict[str, Any]:
    """n, mean and the half-width of its two-sided 95% t interval (NaN for n < 2)."""
    n = len(values)
    half = t_quantile_95(n) * statistics.stdev(values) / math.sqrt(n) if n > 1 else math.nan
    return {"n": n, "mean": statistics.mean(values) if values else math.nan, "ci95": half}


def preparation_costs(records: list[Record]) -> list[dict[str, Any]]:
    """Per bed.preparation method and kind of work: the beds settled (not taken) and their CPU seconds."""
    rows = []
    settled = [r for r in records if r.kind == "bed" and not r.from_store]
    for method, work in sorted({(r.method, r.work) for r in settled}):
        cpu = [r.cpu_s for r in settled if (r.method, r.work) == (method, work)]
        rows.append({"method": method, "work": work, **mean_interval(cpu), "cpu_s_total": sum(cpu)})
    return rows


def per_kind_seconds(records: list[Record]) -> dict[str, float]:
    """Mean wall seconds of each kind of work where it ran (a bed from the store: where it settled)."""
    walls: dict[str, list[float]] = {}
    for r in records:
        walls.setdefault(r.work, []).append(r.settle_wall_s)
    return {k: statistics.mean(walls[k]) if k in walls else prior for k, prior in PRIOR_S.items()}


def projection(root: Path, seconds: dict[str, float], jobs: int) -> dict[str, Any] | None:
    """The workspace's sweep from empty at `seconds` per kind of work on `jobs` slots: the makespan and
    idle core-seconds in the longest-first order and the order before, and with every bed from the store."""
    from campaign.converge import workspace_plan
    from campaign.plan import make_plan
    from campaign.spec import parse_sweep

    data = read_json(root / SWEEP)
    if data is None:
        return None
    plan = workspace_plan(make_plan(parse_sweep(data, str(root / SWEEP))))
    runs = [*plan.beds, *plan.impacts]

    def duration(run) -> float:
        return seconds[work_kind(run)]

    def stored(run) -> float:
        return 0.0 if run.kind == "bed" else duration(run)

    out = {"runs": len(runs), "jobs": jobs, "seconds_per_kind": seconds}
    for name, cost, key in (("longest_first", duration, longest_first(runs, duration)),
                            ("order_before", duration, plan_order(runs)),
                            ("beds_from_store", stored, longest_first(runs, stored))):
        sim = simulate(runs, cost, jobs, key)
        out[name] = {"makespan_s": sim.makespan_s, "idle_core_s": sim.idle_core_s}
    return out


def throughput(records: list[Record], binary_ps_per_s: float | None) -> dict[str, Any]:
    """The impacts' integrated (and all) particle-steps per CPU second, against the binary's own."""
    impacts = [r for r in records if r.kind == "impact" and r.cpu_s > 0 and r.cost]
    integrated = [r.cost.get("integrated_particle_steps", 0.0) / r.cpu_s for r in impacts]
    every = [r.cost.get("particle_steps", 0.0) / r.cpu_s for r in impacts]
    out = {"impacts": len(impacts), "integrated_per_cpu_s": mean_interval(integrated) if impacts else None,
           "all_per_cpu_s": mean_interval(every) if impacts else None, "binary_per_s": binary_ps_per_s}
    if impacts and binary_ps_per_s:
        out["integrated_fraction_of_binary"] = statistics.mean(integrated) / binary_ps_per_s
    return out


def campaign_report(root: Path, bench_json: Path | None = None) -> dict[str, Any]:
    """Everything the module docstring lists, for the workspace at `root`."""
    campaign = last_campaign(root)
    records = in_campaign(read_records(root), campaign)
    jobs = campaign["jobs"] if campaign else 1
    wall = campaign["wall_s"] if campaign else (max(r.end_s for r in records) - min(r.end_s - r.wall_s for r in records)
                                                if records else 0.0)
    length, path = critical_path(records)
    cpu = sum(r.cpu_s for r in records)
    bed_cpu = sum(r.cpu_s for r in records if r.kind == "bed")
    binary = (read_json(bench_json) or {}).get("particle_steps_per_s") if bench_json else None
    return {
        "workspace": str(root), "from_history": campaign is not None, "jobs": jobs, "wall_s": wall,
        "ended": campaign["ended"] if campaign else None,
        "runs": len(records), "beds_settled": sum(r.kind == "bed" and not r.from_store for r in records),
        "beds_from_store": sum(r.from_store for r in records),
        "critical_path_s": length, "critical_path": [{"id": r.id, "work": r.work, "wall_s": r.wall_s} for r in path],
        "runs_wall_s": sum(r.wall_s for r in records),
        "idle_core_s": jobs * wall - sum(r.wall_s for r in records),
        "cpu_s": cpu, "bed_cpu_share": bed_cpu / cpu if cpu else None,
        "preparation": preparation_costs(records),
        "projection": projection(root, per_kind_seconds(records), jobs),
        "throughput": throughput(records, binary),
    }


def _print(report: dict[str, Any]) -> None:
    print(f"5. the campaign in {report['workspace']} ({report['runs']} runs, -j {report['jobs']}"
          + ("" if report["from_history"] else "; no history.csv: every finished run")
          + ("; the campaign was interrupted: its finished runs" if report["ended"] == "interrupted" else "") + ")")
    print(f"   wall {report['wall_s']:.1f} s; critical path {report['critical_path_s']:.1f} s ("
          + " -> ".join(f"{s['work']} {s['wall_s']:.1f}" for s in report["critical_path"]) + ")")
    print(f"   idle core-seconds {report['idle_core_s']:.1f} of {report['jobs'] * report['wall_s']:.1f} "
          f"(runs' wall {report['runs_wall_s']:.1f} s); beds settled {report['beds_settled']}, "
          f"from the store {report['beds_from_store']}")
    if report["bed_cpu_share"] is not None:
        print(f"   CPU {report['cpu_s']:.1f} s, beds {100 * report['bed_cpu_share']:.1f}% of it")
    for row in report["preparation"]:
        print(f"   bed.preparation {row['method']}, {row['work']}: n {row['n']}, CPU {row['mean']:.2f} "
              f"+- {row['ci95']:.2f} s per bed (95% t)")
    if (proj := report["projection"]) is not None:
        print(f"   projected from empty ({proj['runs']} runs, -j {proj['jobs']}): longest first "
              f"{proj['longest_first']['makespan_s']:.1f} s (idle {proj['longest_first']['idle_core_s']:.1f} "
              f"core-s), the order before {proj['order_before']['makespan_s']:.1f} s, every bed from the store "
              f"{proj['beds_from_store']['makespan_s']:.1f} s")
    tp = report["throughput"]
    if tp["impacts"]:
        line = (f"   impacts: {tp['integrated_per_cpu_s']['mean']:.3g} +- {tp['integrated_per_cpu_s']['ci95']:.2g} "
                f"integrated particle-steps per CPU s (n {tp['impacts']})")
        if tp.get("integrated_fraction_of_binary") is not None:
            line += (f", {100 * tp['integrated_fraction_of_binary']:.0f}% of the binary's own "
                     f"{tp['binary_per_s']:.3g} particle-steps/s")
        print(line)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workspace", type=Path, default=ROOT / "runs" / "dun2022")
    parser.add_argument("--bench", type=Path, default=ROOT / "runs" / "bench" / "latest.json",
                        help="benchmarks.run's output, for the binary's particle-steps per second")
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "bench" / "record.json")
    args = parser.parse_args(argv)
    if not (args.workspace / BEDS).is_dir():
        print(f"5. no campaign in {args.workspace} (`make sweep` makes runs/dun2022; --workspace names another)")
        return 0
    report = campaign_report(args.workspace, args.bench)
    _print(report)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=2, default=float) + "\n")
    print(f"   written: {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
