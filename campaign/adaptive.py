"""Adaptive impact points: the rounds of a sweep whose `impact.repeats` is `{adaptive: {...}}`.

A fixed count of points both wastes impacts (a case whose interval is narrow after four) and leaves
verdicts open (one that needs eighty). Here a campaign runs round 1 (ceil(max_points / rounds) points per
case), reads each case's watched observables, and adds the next round's points only to the cases whose
repeated interval (analysis/sequential.py) is not yet within the target. The state lives in the
workspace's `adaptive.json`, one entry per round, so that `campaign status` can say why each case stopped,
`campaign report` can plan every point already run, and a rerun after an interrupt goes on from the last
judged round. Points keep their ids when later rounds add others (a point's id is its case and repeat).

Under `stop_on: verdicts` the cases go on together until every watched statement of the paper is
decided: each round reads the claims table (analysis/claims.py) at that round's repeated-interval
coverage (analysis/confidence.py), the coverage that O'Brien-Fleming spending gives the look, so a verdict
read at the round the campaign stopped keeps its 95% over all the looks taken.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd
from scipy import stats

from analysis import confidence
from analysis.claims import CLAIMS, CONTRADICTED, NOT_SHOWN, NOT_TESTABLE, REPRODUCED, claims_table
from analysis.files import atomic_write_json
from analysis.sequential import CONTINUE, STOP_DECIDED, STOP_MAX_POINTS, STOP_PRECISE, SequentialRule, look

from .spec import AdaptiveRule, Sweep, adaptive_rule

STATE = "adaptive.json"
TABLE = "adaptive"
"""tables/adaptive.csv: one row per round, case and watched observable."""


@dataclass
class AdaptiveState:
    """What the rounds so far decided: per case the points planned and, once judged, why it stopped."""
    rule: dict[str, Any]
    rounds: list[dict[str, Any]] = field(default_factory=list)
    """Each judged round: {"round": k, "cases": {case_id: {"n": ..., "decision": ..., "looks": {obs: {...}}}}}."""

    @property
    def judged(self) -> int:
        return len(self.rounds)

    def history(self, case_id: str) -> list[int]:
        """The point counts this case was looked at with, round by round (the spending's fractions)."""
        return [r["cases"][case_id]["n"] for r in self.rounds if case_id in r["cases"]]

    def stopped(self) -> dict[str, str]:
        """case id -> why it stopped, for every case a judged round stopped."""
        out: dict[str, str] = {}
        for r in self.rounds:
            out.update({cid: c["decision"] for cid, c in r["cases"].items() if c["decision"] != CONTINUE})
        return out


def rule_of(sweep: Sweep) -> AdaptiveRule | None:
    return adaptive_rule(sweep.impact.repeats)


def sequential(rule: AdaptiveRule) -> SequentialRule:
    return SequentialRule(rule.max_points, rule.rounds, rule.target_relative_half_width, rule.alpha)


def load_state(root: Path, rule: AdaptiveRule) -> AdaptiveState:
    """The workspace's rounds; a state written under another rule is refused (its looks spent another
    alpha: continuing would void the error rate the rule promises)."""
    path = Path(root) / STATE
    if not path.exists():
        return AdaptiveState(rule.model_dump())
    data = json.loads(path.read_text())
    if isinstance(data.get("rule"), dict):  # a state written before a setting existed has its default
        data["rule"] = {**AdaptiveRule.model_construct().model_dump(), **data["rule"]}
    if data.get("rule") != rule.model_dump():
        raise ValueError(f"{path}: written under the adaptive rule {data.get('rule')}, the sweep now says "
                         f"{rule.model_dump()}: a group-sequential rule is fixed before the first run; "
                         "use a new workspace for a new rule")
    return AdaptiveState(data["rule"], data.get("rounds", []))


def save_state(root: Path, state: AdaptiveState) -> None:
    atomic_write_json(Path(root) / STATE, {"rule": state.rule, "rounds": state.rounds})


def planned_points(state: AdaptiveState, rule: AdaptiveRule) -> dict[str, int]:
    """Per case the points the next plan holds: a stopped case keeps what it had, a continuing one goes
    to the next round's count (cases not judged yet get round 1's, the plan's default)."""
    seq = sequential(rule)
    stopped = state.stopped()
    out: dict[str, int] = {}
    for r in state.rounds:
        for cid, c in r["cases"].items():
            out[cid] = c["n"] if cid in stopped else seq.points_after(min(r["round"] + 1, seq.rounds))
    return out


def look_coverage(rule: AdaptiveRule, round_no: int) -> float:
    """The two-sided coverage of round `round_no`'s repeated interval, at the planned information
    fractions of the rounds so far (0.95 is the last round's only for one round)."""
    seq = sequential(rule)
    z = seq.boundaries([seq.points_after(k) for k in range(1, round_no + 1)])[-1]
    return float(1.0 - 2.0 * stats.norm.sf(z))


DECIDED = (REPRODUCED, CONTRADICTED)


def undecided(verdict: str, why: str) -> bool:
    """A row more points can decide: not shown, or not testable for too few values so far (a row not
    testable for another reason, a visual statement or a level the sweep lacks, never will be)."""
    return verdict == NOT_SHOWN or (verdict == NOT_TESTABLE and why.startswith("too few values"))


def read_claims(rule: AdaptiveRule, runs: pd.DataFrame, round_no: int) -> dict[str, Any]:
    """The watched claims at this round's coverage: {"coverage": c, "claims": {id: verdict, interval}}."""
    level = look_coverage(rule, round_no)
    watched = None if rule.claims is None else [c for c in CLAIMS if c.id in rule.claims]
    with confidence.at_coverage(level):
        table = claims_table(runs, watched)
    if watched is None:
        table = table[[v in DECIDED or undecided(v, w) for v, w in zip(table.verdict, table.why)]]
    return {"coverage": level, "claims": {r.id: {"verdict": r.verdict, "measured": r.measured, "low": r.ci95_low,
                                                 "high": r.ci95_high, "n_points": r.n_points}
                                          for r in table.itertuples()}}


def judge_round(state: AdaptiveState, rule: AdaptiveRule, runs: pd.DataFrame) -> dict[str, Any]:
    """Look at every case still running: each watched observable's repeated interval; a case stops when
    every one is precise (or decided away from its null, which a mean has none of), or at max_points.
    Under stop_on verdicts every case goes on until each watched claim is decided. Appends the round to
    `state` and returns it."""
    seq = sequential(rule)
    stopped = state.stopped()
    round_no = state.judged + 1
    verdicts = read_claims(rule, runs, round_no) if rule.stop_on == "verdicts" else None
    all_decided = verdicts is not None and all(c["verdict"] in DECIDED for c in verdicts["claims"].values())
    cases: dict[str, Any] = {}
    for cid, group in runs.groupby("case_id", sort=False):
        if cid in stopped:
            continue
        n = int(len(group))
        # a round is judged only when all its runs are done, and ceil(max_points k / rounds) grows with k
        # (rounds <= max_points): every look has more points than the last, and the last look has max_points
        history = [*state.history(cid), n]
        looks = {obs: look(group[obs].to_numpy(dtype=float), seq, history, null=None) for obs in rule.observables}
        decisions = {lk.decision for lk in looks.values()}
        if n >= rule.max_points or round_no >= rule.rounds:
            decision = STOP_MAX_POINTS
        elif verdicts is not None:
            decision = STOP_DECIDED if all_decided else CONTINUE
        elif decisions <= {STOP_PRECISE, STOP_DECIDED}:
            decision = STOP_PRECISE
        else:
            decision = CONTINUE
        cases[str(cid)] = {"n": n, "decision": decision,
                           "looks": {o: {"n": lk.n, "mean": lk.mean, "low": lk.low, "high": lk.high,
                                         "critical_z": lk.critical, "critical_t": lk.critical_t,
                                         "decision": lk.decision}
                                     for o, lk in looks.items()}}
    entry = {"round": round_no, "cases": cases, **(verdicts or {})}
    state.rounds.append(entry)
    return entry


def finished(state: AdaptiveState, rule: AdaptiveRule) -> bool:
    """Whether no case goes on: every judged case stopped, or the last round was judged."""
    if state.judged >= rule.rounds:
        return True
    last = state.rounds[-1]["cases"] if state.rounds else None
    return last is not None and all(c["decision"] != CONTINUE for c in last.values())


def state_table(state: AdaptiveState, keys: pd.DataFrame | None = None) -> pd.DataFrame:
    """tables/adaptive.csv: round, case, observable, n, mean, repeated interval, critical z, the
    observable's and the case's decision, and the rule (so the table says under what it stopped)."""
    rows = []
    for r in state.rounds:
        for cid, c in r["cases"].items():
            for obs, lk in c["looks"].items():
                rows.append({"round": r["round"], "case_id": cid, "observable": obs, **lk,
                             "observable_decision": lk["decision"], "case_decision": c["decision"],
                             **{f"rule.{k}": (",".join(v) if isinstance(v, list) else v) for k, v in state.rule.items()}})
    frame = pd.DataFrame(rows).drop(columns=["decision"], errors="ignore")
    if keys is not None and not frame.empty:
        frame = frame.merge(keys, on="case_id", how="left")
    return frame


def status_lines(state: AdaptiveState, rule: AdaptiveRule) -> list[str]:
    """What `campaign status` says about the rounds: how many, and per round how many cases stopped why."""
    goal = (f"until every watched claim is decided ({len(rule.claims) if rule.claims else 'all decidable'})"
            if rule.stop_on == "verdicts" else
            f"target half-width {rule.target_relative_half_width:g} of the mean for {', '.join(rule.observables)}")
    lines = [f"adaptive: {state.judged} of {rule.rounds} rounds judged (max {rule.max_points} points per case, "
             f"{goal}, O'Brien-Fleming spending, alpha {rule.alpha:g})"]
    for r in state.rounds:
        counts = pd.Series([c["decision"] for c in r["cases"].values()]).value_counts()
        lines.append(f"  round {r['round']}: " + ", ".join(f"{n} {d}" for d, n in counts.items()))
        if "claims" in r:
            open_ = sorted(cid for cid, c in r["claims"].items() if c["verdict"] not in DECIDED)
            lines.append(f"    claims at {100 * r['coverage']:.6g}% coverage: {len(r['claims']) - len(open_)} of "
                         f"{len(r['claims'])} decided" + (f"; open: {', '.join(open_)}" if open_ else ""))
    if finished(state, rule) and state.rounds:
        lines.append("  every case has stopped")
    return lines
