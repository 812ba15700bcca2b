"""The adaptive stopping rule's error rate and the points it uses, by simulation on constructed normal
outcome streams (docs/notebook/2026-12-24-adaptive-points.md): `python scripts/sequential_error_rate.py`."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import sequential as seq  # noqa: E402
from tests.analysis.test_sequential import naive_error_rate  # noqa: E402


def main() -> None:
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
