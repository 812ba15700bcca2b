"""The eight wrong answers issue 11 planted by hand, each put back into a copy of the code: which test fails.

Each bug is a one-line edit of the source, applied to a temporary copy of the project (the checkout is
never touched), and the binary-free tests are run against that copy. A bug that no test catches is a
hole in the suite; the script exits 1 if there is one. The same idea at scale is `make mutation`.

    python scripts/planted_bugs.py
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COPIED = ("campaign", "analysis", "tests", "templates", "sweeps", "liggghts_inputs", "studies", "benchmarks",
          "pyproject.toml")
BUGS = [
    ("pulled-back free flight 2 vz/g made vz/g", "analysis/observables/ejecta.py",
     "free_flight = 2.0 * vz[li] / G_M_S2", "free_flight = 1.0 * vz[li] / G_M_S2"),
    ("departure tolerance 0.01 made 0.1", "analysis/observables/incident.py",
     "DEPARTURE_TOLERANCE = 0.01", "DEPARTURE_TOLERANCE = 0.1"),
    ("energy ratio's factor 2 dropped", "analysis/observables/energy.py",
     "ke_in = 0.5 * m_in * ctx.v_in_m_s**2", "ke_in = m_in * ctx.v_in_m_s**2"),
    ("'moving up' of a height crossing dropped", "analysis/observables/incident.py",
     "surface.at(track.x.to_numpy()) > height_m) & (vz > 0)", "surface.at(track.x.to_numpy()) > height_m)"),
    ("diameters truncated at 1 sigma, not the set value", "campaign/bedgen.py",
     "d = truncated_normal(rng, count, mean_m, std_m, sigma)", "d = truncated_normal(rng, count, mean_m, std_m, 1.0)"),
    ("95% t-quantile taken at 0.95", "analysis/stats.py",
     "return float(stats.t.ppf(0.975, n - 1))", "return float(stats.t.ppf(0.95, n - 1))"),
    ("sign of the covariance term in a fit's standard error", "analysis/transport.py",
     '- 2 * (b / a**3) * fit["cov"]', '+ 2 * (b / a**3) * fit["cov"]'),
    ("schema's restitution_coefficient <= 1 made <= 10", "campaign/spec.py",
     "restitution_coefficient: axis(Num, gt=0, le=1)", "restitution_coefficient: axis(Num, gt=0, le=10)"),
]


def first_failure(copy: Path) -> tuple[int, str]:
    """pytest's exit code and the first failing test (in pytest's file order)."""
    shutil.rmtree(copy / ".hypothesis", ignore_errors=True)  # an example saved under one bug replays under the next
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "--hypothesis-seed=0",
                          "-m", "not liggghts and not slurm", "tests"],
                         cwd=copy, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(copy)})
    failed = [ln.removeprefix("FAILED ") for ln in run.stdout.splitlines() if ln.startswith("FAILED")]
    return run.returncode, failed[0] if failed else ""


def main() -> int:
    holes = 0
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "project"
        copy.mkdir()
        for name in COPIED:
            src = ROOT / name
            (shutil.copytree if src.is_dir() else shutil.copy2)(src, copy / name)
        for title, path, old, new in BUGS:
            target = copy / path
            original = target.read_text()
            if original.count(old) != 1:
                print(f"{title}: the line to change is not in {path} (the code moved; update this script)")
                holes += 1
                continue
            target.write_text(original.replace(old, new))
            code, test = first_failure(copy)
            target.write_text(original)
            caught = code == 1 and test
            holes += not caught
            print(f"{'caught' if caught else 'MISSED'}: {title} ({path})" + (f"\n    by {test}" if caught else ""))
    return 1 if holes else 0


if __name__ == "__main__":
    sys.exit(main())
