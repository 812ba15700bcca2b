"""The adaptive stopping rule's error rate and the points it uses, by simulation on constructed normal
outcome streams (docs/notebook/2026-12-24-adaptive-points.md): `python scripts/sequential_error_rate.py`.

`--claims N`: the same for `stop_on: verdicts`, through the real claims table: N constructed campaigns
(V_in 1, 4, 7 m/s, w 0 and 0.03) in which moisture does nothing to N_ej, each read round by round at its
look's coverage until `n_ej_falls_with_w` is decided; any decision is an error."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import sequential as seq  # noqa: E402
from tests.analysis.test_sequential import naive_error_rate  # noqa: E402


def claim_error_rate(streams: int, max_points: int = 20, rounds: int = 4) -> tuple[float, float]:
    """The fraction of null campaigns the verdict rule decides, with its 95% normal half-width."""
    import pandas as pd

    from campaign.adaptive import read_claims
    from campaign.spec import AdaptiveRule

    rule = AdaptiveRule(max_points=max_points, rounds=rounds, stop_on="verdicts", claims=["n_ej_falls_with_w"])
    step = seq.SequentialRule(max_points, rounds)
    rng = np.random.default_rng(20220052)
    wrong = 0
    for _ in range(streams):
        point = rng.normal(0, 3, max_points)  # the impact point moves dry and wet alike
        rows = [{"case_id": f"{v}-{w}", "run_id": f"{v}-{w}-{p}", "incident_velocity": v, "moisture": w,
                 "repeat": p, "n_ej": 10 + 2 * v + point[p] + rng.normal(0, 2)}
                for p in range(max_points) for v in (1.0, 4.0, 7.0) for w in (0.0, 0.03)]
        runs = pd.DataFrame(rows)
        for k in range(1, rounds + 1):
            seen = runs[runs.repeat < step.points_after(k)]
            verdict = read_claims(rule, seen, k)["claims"]["n_ej_falls_with_w"]["verdict"]
            if verdict in ("reproduced", "contradicted"):
                wrong += 1
                break
    p = wrong / streams
    return p, 1.96 * float(np.sqrt(p * (1 - p) / streams))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--claims", type=int, default=0, help="null campaigns for the verdict rule (0: skip)")
    args = parser.parse_args()
    if args.claims:
        for most, rounds in ((20, 4), (40, 8)):
            p, half = claim_error_rate(args.claims, most, rounds)
            print(f"stop_on verdicts, max_points {most} rounds {rounds}: null campaigns decided {p:.4f} +- {half:.4f} "
                  f"(n={args.claims})")
        return
    for most, rounds in ((40, 4), (80, 8)):
        rule = seq.SequentialRule(max_points=most, rounds=rounds)
        p, half = seq.simulated_error_rate(rule, streams=4000)
        print(f"max_points {most} rounds {rounds}: null error rate {p:.4f} +- {half:.4f} (n=4000); "
              f"naive looks {naive_error_rate(rule, streams=4000):.4f} (n=4000)")
        for effect in (0.3, 0.5, 1.0):
            rng = np.random.default_rng(5)
            looks = [seq.run_stream(rng.normal(effect, 1, most), rule) for _ in range(2000)]
            used = np.array([lk.n for lk in looks])
            decided = np.mean([lk.decision == seq.STOP_DECIDED for lk in looks])
            print(f"  effect {effect} sd: decided {decided:.3f}, mean points {used.mean():.1f} of {most} (n=2000 streams)")


if __name__ == "__main__":
    main()
