"""The adaptive rules replayed on a finished fixed-count campaign: the impacts and CPU each would have
spent, and the verdicts it would have reached, against the fixed campaign's own.

Running an adaptive campaign beside a fixed one costs a second campaign. Its first rounds, though, are
a fixed campaign's first repeats: a round of an adaptive sweep brings every case it continues to
ceil(max_points k / rounds) points, and point r of a case is the fixed campaign's repeat r (the same
seeded target). So the looks an adaptive campaign would take are the fixed campaign's tables cut at
repeat < n_k, read at each look's repeated-interval coverage (campaign/adaptive.py). What the replay
cannot copy is the beds: an adaptive round puts its points on new beds, the fixed campaign spreads its
repeats over bed.count beds (repeat mod bed.count), so from the round that passes bed.count points the
replay's points share beds with earlier ones, and its intervals are, if anything, too narrow.

    python -m studies.adaptive_replay runs/dun2022 --max-points 10 --rounds 5

Wall time is projected, not run: each round's new impacts (and the beds they need that no earlier round
ran) are played through `-j` slots (campaign/executors/ordering.py, longest first) at the wall seconds
each of those very runs took in the fixed campaign (status.json; a bed from the store: where it settled),
one round after the other (a round starts when the one before has finished and been judged). The fixed
campaign is the same played as one round.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from analysis.claims import claims_table
from analysis.sequential import CONTINUE
from analysis.tables import read_table
from campaign import adaptive as A
from campaign.spec import AdaptiveRule

DECIDED = A.DECIDED


def looks(runs: pd.DataFrame, rule: AdaptiveRule) -> list[tuple[int, int, pd.DataFrame]]:
    """(round, points per case, the runs that look sees) for each round of the rule."""
    seq = A.sequential(rule)
    return [(k, seq.points_after(k), runs[runs.repeat < seq.points_after(k)]) for k in range(1, rule.rounds + 1)]


def verdicts_by_round(runs: pd.DataFrame, rule: AdaptiveRule) -> pd.DataFrame:
    """One row per round and claim the verdict rule watches: the verdict at that look's coverage."""
    rows = []
    for k, n, seen in looks(runs, rule):
        read = A.read_claims(rule, seen, k)
        rows += [{"round": k, "points": n, "coverage": read["coverage"], "claim": cid, **c}
                 for cid, c in read["claims"].items()]
    return pd.DataFrame(rows)


def claim_rounds(by_round: pd.DataFrame, fixed: pd.DataFrame) -> pd.DataFrame:
    """Per claim: the first round it is decided, its verdict there, and the fixed campaign's 95% verdict."""
    fixed_verdict = fixed.set_index("id").verdict
    rows = []
    for cid, g in by_round.groupby("claim", sort=False):
        decided = g[g.verdict.isin(DECIDED)]
        first = decided.iloc[0] if len(decided) else None
        rows.append({"claim": cid, "first_decided_round": first["round"] if first is not None else None,
                     "points_then": first["points"] if first is not None else None,
                     "verdict_then": first["verdict"] if first is not None else "undecided",
                     "verdict_last_look": g.iloc[-1]["verdict"], "fixed_95": fixed_verdict.get(cid, "")})
    return pd.DataFrame(rows)


def first_round_all(by_round: pd.DataFrame, claims: list[str]) -> int | None:
    """The first round at which every claim of `claims` is decided at once (the verdict rule stops there)."""
    for k, g in by_round.groupby("round"):
        if set(claims) <= set(g[g.verdict.isin(DECIDED)].claim):
            return int(k)
    return None


def precision_stops(runs: pd.DataFrame, rule: AdaptiveRule) -> dict[str, int]:
    """Per case the points the precision rule stops it at, judged round by round as campaign run does."""
    state = A.AdaptiveState(rule.model_dump())
    used: dict[str, int] = {}
    for _, _n, seen in looks(runs, rule):
        stopped = state.stopped()
        entry = A.judge_round(state, rule, seen[~seen.case_id.isin(list(stopped))])
        used.update({cid: c["n"] for cid, c in entry["cases"].items()})
        if all(c["decision"] != CONTINUE for c in entry["cases"].values()):
            break
    return used


def round_points(rule: AdaptiveRule, final: dict[str, int]) -> list[dict[str, int]]:
    """Per round, the points each case has after it, for cases stopped at `final` points."""
    seq = A.sequential(rule)
    out = []
    for k in range(1, rule.rounds + 1):
        out.append({c: min(seq.points_after(k), n) for c, n in final.items()})
        if all(seq.points_after(k) >= n for n in final.values()):
            break
    return out


def projected_wall_s(root: Path, rounds: list[dict[str, int]], jobs: int) -> float | None:
    """The wall seconds of the rounds (module docstring) at each run's measured wall time; None when the
    workspace has no sweep.json or a needed run has no record."""
    from benchmarks.record import read_records
    from campaign.converge import workspace_plan
    from campaign.executors.ordering import longest_first, simulate
    from campaign.plan import make_plan
    from campaign.spec import parse_sweep
    from campaign.workspace import read_json

    data = read_json(Path(root) / "sweep.json")
    if data is None:
        return None
    plan = workspace_plan(make_plan(parse_sweep(data, str(Path(root) / "sweep.json"))))
    seconds = {r.id: r.settle_wall_s for r in read_records(Path(root))}
    total, ran, before = 0.0, set(), {}
    for points in rounds:
        impacts = [i for i in plan.impacts if before.get(i.case_id, 0) <= i.repeat < points.get(i.case_id, 0)]
        beds, seen = [], set()
        for impact in impacts:
            bed = impact.needs
            while bed is not None and bed.id not in ran and bed.id not in seen:
                seen.add(bed.id)
                beds.append(bed)
                bed = bed.needs
        todo = [*reversed(beds), *impacts]
        if any(r.id not in seconds for r in todo):
            return None
        duration = lambda r: seconds[r.id]  # noqa: E731
        total += simulate(todo, duration, jobs, longest_first(todo, duration)).makespan_s
        ran |= {r.id for r in todo}
        before = points
    return total


def cpu_of(runs: pd.DataFrame, points: dict[str, int]) -> tuple[int, float]:
    """Impacts and their CPU seconds (status.json cpu_time_s) when each case has its points."""
    keep = runs[[r < points.get(c, 0) for c, r in zip(runs.case_id, runs.repeat)]]
    return len(keep), float(keep.cpu_time_s.sum())


def frame_markdown(frame: pd.DataFrame) -> list[str]:
    """A frame as markdown table lines (empty cells for missing values)."""
    cells = frame.astype(object).where(frame.notna(), "")
    return ["| " + " | ".join(frame.columns) + " |", "|" + "---|" * len(frame.columns),
            *("| " + " | ".join(str(v) for v in row) + " |" for row in cells.itertuples(index=False))]


def _wall(root: Path, rounds: list[dict[str, int]], jobs: int) -> str:
    wall = projected_wall_s(root, rounds, jobs)
    return "wall time not projected (a run without a record)" if wall is None else \
        f"{wall:.0f} s of wall time projected at -j {jobs} in {len(rounds)} round(s)"


def report(root: Path, max_points: int, rounds: int, target: float, jobs: int = 2) -> str:
    runs = read_table(Path(root) / "tables", "runs")
    fixed = claims_table(runs)
    cases = sorted(runs.case_id.unique())
    verdict_rule = AdaptiveRule(max_points=max_points, rounds=rounds, stop_on="verdicts")
    by_round = verdicts_by_round(runs, verdict_rule)
    per_claim = claim_rounds(by_round, fixed)
    lines = [f"# Adaptive rules replayed on {root} ({len(runs)} impacts, {len(cases)} cases; "
             f"max_points {max_points}, {rounds} rounds)", ""]
    lines += ["| round | points per case | coverage | claims decided | of |", "|---|---|---|---|---|"]
    for k, g in by_round.groupby("round"):
        lines.append(f"| {k} | {g.points.iloc[0]} | {100 * g.coverage.iloc[0]:.5g}% | "
                     f"{int(g.verdict.isin(DECIDED).sum())} | {len(g)} |")
    lines += ["", *frame_markdown(per_claim), ""]
    decided_fixed = sorted(set(fixed[fixed.verdict.isin(DECIDED)].id) & set(per_claim.claim))
    same = first_round_all(by_round, decided_fixed)
    full = {c: max_points for c in cases}
    n_full, cpu_full = cpu_of(runs, full)
    lines.append(f"Fixed campaign: {n_full} impacts, {cpu_full:.0f} CPU s of impacts, {_wall(root, [full], jobs)}; "
                 f"{len(decided_fixed)} claims decided at 95%.")
    if same is None:
        lines.append("stop_on verdicts with claims = those decided: not all decided at once by the last look.")
    else:
        pts = A.sequential(verdict_rule).points_after(same)
        n, cpu = cpu_of(runs, {c: pts for c in cases})
        stops = round_points(verdict_rule, {c: pts for c in cases})
        lines.append(f"stop_on verdicts with claims = those {len(decided_fixed)}: stops after round {same} "
                     f"({pts} points per case): {n} impacts, {cpu:.0f} CPU s of impacts, {_wall(root, stops, jobs)}.")
    prec = AdaptiveRule(max_points=max_points, rounds=rounds, target_relative_half_width=target)
    used = precision_stops(runs, prec)
    n, cpu = cpu_of(runs, used)
    prec_claims = claims_table(runs[[r < used.get(c, 0) for c, r in zip(runs.case_id, runs.repeat)]])
    agree = (prec_claims.set_index("id").verdict == fixed.set_index("id").verdict).sum()
    lines.append(f"stop_on precision (target {target:g} on n_ej, e_r): {n} impacts, {cpu:.0f} CPU s of impacts, "
                 f"{_wall(root, round_points(prec, used), jobs)}; "
                 f"points per case {pd.Series(used).value_counts().sort_index().to_dict()}; its 95% claims "
                 f"table agrees with the fixed one on {agree} of {len(fixed)} rows.")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("workspace", type=Path)
    parser.add_argument("--max-points", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--target", type=float, default=0.1, help="the precision rule's relative half-width")
    parser.add_argument("-j", "--jobs", type=int, default=2, help="slots the projected wall time is played on")
    args = parser.parse_args()
    print(report(args.workspace, args.max_points, args.rounds, args.target, args.jobs))


if __name__ == "__main__":
    main()
