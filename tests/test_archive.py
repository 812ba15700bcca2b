"""Finished impacts carried between workspaces (`campaign converge --import`): the imported row stands
for the run of its id only, a local run wins over it, the imported runs are not run again, and CPU
seconds are compared only between runs of one machine."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis.convergence import convergence_table
from campaign.archive import LOCAL, read_imports, with_imports, without_imported
from campaign.cli import main
from campaign.converge import make_study
from campaign.errors import UsageError
from campaign.spec import load_sweep

from .conftest import SWEEPS

STUDY = SWEEPS / "convergence_faithful.yaml"


def _archive_rows(study, rungs=("faithful", "dun2022"), cpu=None, ran_on="boot-a") -> pd.DataFrame:
    """Made-up finished rows for every impact of the named rungs: e_r differs by rung, deterministically."""
    members = study.membership()
    members = members[members.rung.isin(rungs)].reset_index(drop=True)
    rng = np.random.default_rng(3)
    cpu = cpu or {"faithful": 2000.0, "dun2022": 5.0}
    return members.assign(
        incident_velocity=[float(k.split('"incident_velocity_m_s": ')[1].split(",")[0]) for k in members.pair_key],
        moisture=[float(k.split('"moisture": ')[1].split(",")[0].rstrip("}")) for k in members.pair_key],
        e_r=[0.6 + (0.05 if r == "dun2022" else 0.0) + 0.01 * rng.normal() for r in members.rung],
        cpu_time_s=[cpu[r] for r in members.rung], wall_time_s=[cpu[r] + 1 for r in members.rung],
        ran_on=ran_on, source=LOCAL)


def test_a_missing_or_foreign_file_is_refused_with_its_name(tmp_path):
    with pytest.raises(UsageError, match=r"--import .*nope.csv: no such file"):
        read_imports([tmp_path / "nope.csv"])
    foreign = tmp_path / "foreign.csv"
    foreign.write_text("run_id,e_r\nabc,0.5\n")
    with pytest.raises(UsageError, match="lacks the column.*cpu_time_s, wall_time_s, incident_velocity, moisture"):
        read_imports([foreign])


def test_the_first_file_wins_and_rows_are_labelled_with_where_they_came_from(tmp_path):
    first, second = tmp_path / "first.csv", tmp_path / "second.csv"
    row = {"run_id": "r1", "cpu_time_s": 1.0, "wall_time_s": 1.0, "incident_velocity": 1.0, "moisture": 0.0}
    pd.DataFrame([{**row, "e_r": 0.1, "source": LOCAL}]).to_csv(first, index=False)
    pd.DataFrame([{**row, "e_r": 0.9, "source": "older.csv"}, {**row, "run_id": "r2", "e_r": 0.5}]).to_csv(
        second, index=False)
    rows = read_imports([first, second]).set_index("run_id")
    assert rows.loc["r1", "e_r"] == 0.1 and rows.loc["r1", "source"] == str(first)  # a local row gets its file
    assert rows.loc["r2", "source"] == str(second) and rows.loc["r2", "ran_on"] == "unrecorded"
    third = tmp_path / "third.csv"
    pd.DataFrame([{**row, "run_id": "r3", "source": "older.csv", "ran_on": "boot-x"}]).to_csv(third, index=False)
    carried = read_imports([third]).iloc[0]
    assert carried.source == "older.csv" and carried.ran_on == "boot-x"  # an earlier import keeps its origin


def test_a_local_run_wins_over_the_imported_row_of_its_id():
    local = pd.DataFrame({"run_id": ["a"], "e_r": [0.5], "cpu_time_s": [1.0]})
    imported = pd.DataFrame({"run_id": ["a", "b"], "e_r": [0.9, 0.7], "cpu_time_s": [2.0, 3.0],
                             "rung": ["x", "x"], "source": ["f.csv", "f.csv"]})
    rows = with_imports(local, imported).set_index("run_id")
    assert rows.loc["a", "e_r"] == 0.5 and rows.loc["a", "source"] == LOCAL
    assert rows.loc["b", "e_r"] == 0.7 and rows.loc["b", "source"] == "f.csv"
    assert "rung" not in rows  # the study's own membership names the rung, never the file


def test_imported_impacts_are_not_run_and_their_beds_not_prepared():
    study = make_study(load_sweep(STUDY)).selected(["faithful", "dun2022"])
    plan = study.merged_plan()
    faithful = {r.id for r in study.rungs[0].plan.impacts}
    todo = without_imported(plan, faithful)
    assert {r.id for r in todo.impacts} == {r.id for r in plan.impacts} - faithful
    kept = {b.id for b in todo.beds}
    for run in todo.impacts:  # every remaining impact still has its bed and the beds it is made from
        bed = run.bed
        while bed is not None:
            assert bed.id in kept
            bed = bed.parent
    only_faithful = {r.bed.id for r in study.rungs[0].plan.impacts} - {r.bed.id for r in study.rungs[1].plan.impacts}
    assert only_faithful and not (only_faithful & kept)  # the 70 GPa beds are not prepared again


def test_costs_are_ratios_of_one_machine_only_and_the_errors_use_every_pair():
    study = make_study(load_sweep(STUDY)).selected(["faithful", "dun2022"])
    here = _archive_rows(study)
    elsewhere = _archive_rows(study, cpu={"faithful": 4000.0, "dun2022": 5.0}, ran_on="boot-b")
    first = here.pair_key.isin(sorted(set(here.pair_key))[:4])
    # the first four pairs ran on machine a, the rest on machine b, except that their cheap
    # partners were rerun on machine a: those pairs give errors but no cost ratio
    rows = pd.concat([here[first], elsewhere[~first & (elsewhere.rung == "faithful")],
                      here[~first & (here.rung == "dun2022")]], ignore_index=True)
    pooled = convergence_table(rows, ["e_r"]).query("rung == 'dun2022' and group == 'all'").iloc[0]
    assert pooled.n_pairs == pooled.impacts_paired == len(set(here.pair_key))
    assert pooled.cost_pairs == 4 and pooled.speedup_cpu == pytest.approx(400.0)
    rows.loc[rows.rung == "dun2022", "ran_on"] = "boot-b"  # now the other pairs are of one machine
    pooled = convergence_table(rows, ["e_r"]).query("rung == 'dun2022' and group == 'all'").iloc[0]
    assert pooled.cost_pairs == pooled.n_pairs - 4 and pooled.speedup_cpu == pytest.approx(800.0)


def test_converge_no_run_tables_the_imported_impacts_and_writes_them_back(tmp_path, capsys):
    study = make_study(load_sweep(STUDY)).selected(["faithful", "dun2022"])
    archive = tmp_path / "archive.csv"
    rows = _archive_rows(study)
    rows.drop(columns=["rung", "reference", "pair_key", "point_key", "settings"]).assign(
        unrelated_run=False).to_csv(archive, index=False)
    pd.concat([pd.read_csv(archive), pd.DataFrame([{"run_id": "0000000000000000", "cpu_time_s": 1,
                                                    "wall_time_s": 1, "incident_velocity": 3,
                                                    "moisture": 0}])]).to_csv(archive, index=False)
    ws = tmp_path / "ws"
    code = main(["converge", str(STUDY), "--workspace", str(ws), "--no-run", "--import", str(archive)])
    err = capsys.readouterr().err
    assert code == 0, err
    assert f"{len(rows)} finished impacts imported from {archive} (1 not in this study, ignored;" in err
    table = pd.read_csv(ws / "tables" / "convergence.csv")
    pooled = table.query("rung == 'dun2022' and group == 'all' and observable == 'e_r'").iloc[0]
    assert pooled.n_pairs == len(rows) // 2 and pooled.speedup_cpu == pytest.approx(400.0)
    assert pooled.rel_diff == pytest.approx(0.05 / 0.6, abs=0.02)
    back = pd.read_csv(ws / "tables" / "convergence_runs.csv")
    assert len(back) == len(rows) and set(back.source) == {str(archive)}
    assert set(back.run_id) == set(rows.run_id) and set(back.rung) == {"faithful", "dun2022"}


def test_a_bad_import_stops_converge_before_anything_runs(tmp_path, capsys):
    ws = tmp_path / "ws"
    code = main(["converge", str(STUDY), "--workspace", str(ws), "--import", str(tmp_path / "none.csv")])
    assert code == 2 and "none.csv: no such file" in capsys.readouterr().err
    assert not (ws / "impacts").exists()


def test_the_committed_faithful_impacts_are_runs_of_the_shipped_study():
    """docs/results/convergence_faithful_runs.csv holds the faithful impacts of earlier sessions: a change
    that re-keys the study's runs (a default, a setting) would leave them unused, and rerun for hours."""
    archive = SWEEPS.parent / "docs" / "results" / "convergence_faithful_runs.csv"
    rows = read_imports([archive])
    members = make_study(load_sweep(STUDY)).membership()
    assert set(rows.run_id) <= set(members.run_id)
    faithful = set(members[members.rung == "faithful"].run_id)
    assert len(set(rows.run_id) & faithful) >= 4
    assert (rows[rows.run_id.isin(faithful)].cpu_time_s > 1000).all()  # 70 GPa, every grain, t_c/10
