"""The post-run checks that fail a blown-up or incomplete impact, each on a constructed dump that
breaks one rule."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from analysis.health import dump_problem, impact_problem

BUDGET, D = 1e-8, 2.5e-4


def dump(path: Path, snaps: list[tuple[int, pd.DataFrame]]) -> Path:
    lines = []
    for step, a in snaps:
        lines += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(a)),
                  "ITEM: BOX BOUNDS pp ff ff", "0 1", "-1 1", "0 1", "ITEM: ATOMS " + " ".join(a.columns)]
        lines += [" ".join(str(v) for v in row) for row in a.itertuples(index=False)]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def atoms(n=3, **override):
    a = pd.DataFrame({"id": range(1, n + 1), "mass": 1e-8, "x": 0.1, "y": 0.0, "z": 0.1,
                      "vx": 0.0, "vy": 0.0, "vz": 0.0}).astype(object)
    for k, v in override.items():
        a.loc[0, k] = v
    return a


def reason(tmp_path: Path, name: str, snaps, last=(10, 10), n=3) -> str | None:
    full = dump(tmp_path / name / "dump.full", snaps)
    got = impact_problem(full, n, {"dump.full": list(last)}, BUDGET, D)
    return None if got is None else got[0]


def test_health_checks_name_each_failure(tmp_path):
    assert reason(tmp_path, "ok", [(0, atoms()), (10, atoms(vx=1.0))]) is None
    assert reason(tmp_path, "short", [(0, atoms()), (10, atoms(vx=1.0))], last=(20, 10)) == "incomplete_dump"
    assert reason(tmp_path, "lost", [(0, atoms()), (10, atoms(2))]) == "lost_atoms"
    assert reason(tmp_path, "nan", [(0, atoms()), (10, atoms(vz="nan"))]) == "not_finite"
    assert reason(tmp_path, "y", [(0, atoms()), (10, atoms(y=1e-6))]) == "left_plane"
    assert reason(tmp_path, "hot", [(0, atoms()), (10, atoms(vx=2.0))]) == "energy_growth"
    assert impact_problem(tmp_path / "missing" / "dump.full", 3, {"dump.full": [10, 10]}, BUDGET, D)[0] == \
        "incomplete_dump"


def test_a_dump_cut_at_a_snapshot_boundary_or_missing_a_snapshot_is_incomplete(tmp_path):
    snaps = [(s, atoms()) for s in (5, 10, 20, 30)]  # started at 5 (closed-form flight), every 10 steps
    assert dump_problem(dump(tmp_path / "a", snaps), 30, 10) is None
    cut = dump(tmp_path / "b", snaps[:2])
    assert "ends at step 10, not at its planned last step 30" in dump_problem(cut, 30, 10)
    gap = dump(tmp_path / "c", [snaps[0], snaps[1], snaps[3]])
    assert "holds 3 snapshots, the run wrote 4" in dump_problem(gap, 30, 10)
    assert dump_problem(dump(tmp_path / "d", snaps), 30) is None  # no interval given: only the end is checked


def test_timesteps_are_read_from_the_headers_alone(tmp_path):
    """dump_timesteps reads the line after each 'ITEM: TIMESTEP' line; one at the file's end with no
    value after it is a bad timestep, and the words inside a line are not a header."""
    from analysis.dumps import DumpFormatError
    from analysis.health import dump_timesteps

    path = dump(tmp_path / "a", [(5, atoms()), (15, atoms())])
    assert dump_timesteps(path) == [5, 15]
    path.write_text(path.read_text() + "x ITEM: TIMESTEP\n7\n")
    assert dump_timesteps(path) == [5, 15]
    path.write_text(path.read_text() + "ITEM: TIMESTEP\n")
    with pytest.raises(DumpFormatError, match="bad timestep line"):
        dump_timesteps(path)
