"""Finished impacts carried between workspaces (`campaign converge --import`): the imported row stands
for the run of its id only, a local run wins over it, the imported runs are not run again, and CPU
seconds are compared only between runs of one machine."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import yaml

from analysis.convergence import convergence_table
from analysis.tables import run_row
from campaign.archive import LOCAL, read_imports, with_imports, without_imported
from campaign.cli import main
from campaign.converge import make_study
from campaign.errors import UsageError
from campaign.spec import load_sweep, parse_sweep

from ..conftest import SWEEPS

STUDY = SWEEPS / "convergence_faithful.yaml"


def _ladder(sweep_dict: dict) -> dict:
    """The smoke scene (2 and 4 m/s, dry and w = 0.03, one repeat) as a two-rung study: 8 impacts."""
    sweep_dict["convergence"] = {"faithful": "fine", "rungs": [
        {"name": "fine", "settings": {"numerics.timestep_fraction": 0.05}},
        {"name": "coarse", "settings": {"numerics.timestep_fraction": 0.1}}]}
    return sweep_dict


@pytest.fixture
def small_plan(sweep_dict):
    return make_study(parse_sweep(_ladder(sweep_dict))).merged_plan()


def _finished_row(run, e_r: float = 0.6, cpu_s: float = 10.0) -> dict:
    """A row of one finished impact as analysis/tables.run_row makes it from the run's folder."""
    statepoint = {"id": run.id, "case_id": run.case_id, "repeat": run.repeat, "bed_id": run.bed.id,
                  "point": run.point, "shortcuts": {"geometry": "monolayer"}}
    splash = {"e_r": e_r, "n_ej": 3, "v_ej_launch": 0.2, "energy_ratio": 5.0, "rebounded": True,
              "analysis": run.point["analysis"]}
    return run_row(statepoint, splash, {"cpu_time_s": cpu_s, "wall_time_s": cpu_s + 1, "boot_id": "boot-a"})


def _written(tmp_path, rows: list[dict], name: str = "runs.csv"):
    path = tmp_path / name
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def _dry(plan, speed: float = 2.0):
    return next(r for r in plan.impacts if r.moisture == 0 and r.incident_velocity == speed)


def _refused(paths, plan) -> str:
    with pytest.raises(UsageError) as refused:
        read_imports(paths, plan)
    return str(refused.value)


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


def test_a_missing_or_foreign_file_is_refused_with_its_name(tmp_path, small_plan):
    with pytest.raises(UsageError, match=r"--import .*nope.csv: no such file"):
        read_imports([tmp_path / "nope.csv"], small_plan)
    foreign = tmp_path / "foreign.csv"
    foreign.write_text("run_id,e_r\nabc,0.5\n")
    with pytest.raises(UsageError, match="lacks the column.*cpu_time_s, wall_time_s, incident_velocity, moisture"):
        read_imports([foreign], small_plan)


def test_rows_are_labelled_with_where_they_came_from(tmp_path, small_plan):
    one, two, three = (_finished_row(r) for r in small_plan.impacts[:3])
    first = _written(tmp_path, [{**one, "source": LOCAL}], "first.csv")
    second = _written(tmp_path, [{k: v for k, v in two.items() if k != "ran_on"}], "second.csv")
    third = _written(tmp_path, [{**three, "source": "older.csv", "ran_on": "boot-x"}], "third.csv")
    rows = read_imports([first, second, third], small_plan).set_index("run_id")
    assert rows.loc[one["run_id"], "source"] == str(first)  # a local row gets its file
    assert rows.loc[two["run_id"], "source"] == str(second) and rows.loc[two["run_id"], "ran_on"] == "unrecorded"
    carried = rows.loc[three["run_id"]]
    assert carried.source == "older.csv" and carried.ran_on == "boot-x"  # an earlier import keeps its origin


def test_a_row_claiming_another_speed_under_a_real_id_is_refused(tmp_path, small_plan):
    run = _dry(small_plan)
    path = _written(tmp_path, [_finished_row(r) for r in small_plan.impacts[:2]]
                    + [{**_finished_row(run), "incident_velocity": 9.0, "impact.incident_velocity_m_s": 9.0}])
    message = _refused([path], small_plan)
    assert (f"--import {path}, line 4, column incident_velocity: 9.0, but run {run.id} of this study has "
            "incident_velocity 2.0") in message
    assert f"--import {path}, line 4, column impact.incident_velocity_m_s: 9.0, but" in message


def test_a_wet_row_under_a_dry_id_is_refused(tmp_path, small_plan):
    run = _dry(small_plan)
    wet = next(r for r in small_plan.impacts if r.moisture > 0)
    forged = {**_finished_row(wet), "run_id": run.id, "case_id": run.case_id, "bed_id": run.bed.id}
    message = _refused([_written(tmp_path, [forged])], small_plan)
    assert f"line 2, column moisture: 0.03, but run {run.id} of this study has moisture 0.0" in message
    assert "line 2, column liquid.moisture: 0.03" in message
    # the dry point has no liquid properties: the row's must be empty
    assert f"line 2, column liquid.surface_tension_n_m: 0.025, but run {run.id} of this study has no " \
           "liquid.surface_tension_n_m (empty)" in message


def test_a_row_of_the_other_rung_under_this_id_is_refused(tmp_path, small_plan):
    fine, coarse = (next(r for r in small_plan.impacts if r.point["numerics"]["timestep_fraction"] == f)
                    for f in (0.05, 0.1))
    message = _refused([_written(tmp_path, [{**_finished_row(coarse), "run_id": fine.id}])], small_plan)
    assert f"line 2, column numerics.timestep_fraction: 0.1, but run {fine.id} of this study has " \
           "numerics.timestep_fraction 0.05" in message


def test_an_empty_speed_is_refused(tmp_path, small_plan):
    path = _written(tmp_path, [{**_finished_row(_dry(small_plan)), "incident_velocity": math.nan}])
    assert f"--import {path}, line 2, column incident_velocity: empty, but run" in _refused([path], small_plan)


@pytest.mark.parametrize("cpu_s, shown", [(math.inf, "inf"), (0.0, "0.0"), (-3.0, "-3.0"), ("fast", "'fast'")])
def test_a_cost_that_is_not_a_finite_positive_number_is_refused(tmp_path, small_plan, cpu_s, shown):
    rows = [_finished_row(r) for r in small_plan.impacts[:2]]
    rows[1]["cpu_time_s"] = cpu_s
    path = _written(tmp_path, rows)
    message = _refused([path], small_plan)
    assert f"--import {path}, line 3, column cpu_time_s: {shown}, but a cost is a finite number of seconds > 0" \
        in message
    assert "line 2" not in message  # the good row is not blamed for the text in its column


@pytest.mark.parametrize("e_r, shown", [(math.inf, "inf"), ("high", "'high'")])
def test_an_observable_that_is_not_a_finite_number_is_refused(tmp_path, small_plan, e_r, shown):
    path = _written(tmp_path, [_finished_row(small_plan.impacts[0], e_r=e_r)])
    assert f"--import {path}, line 2, column e_r: {shown}, but an observable is a finite number or empty" \
        in _refused([path], small_plan)


def test_a_row_without_any_observable_is_refused(tmp_path, small_plan):
    bare = {k: v for k, v in _finished_row(small_plan.impacts[0]).items()
            if k not in ("e_r", "n_ej", "v_ej_launch", "energy_ratio", "rebounded")}
    path = _written(tmp_path, [_finished_row(small_plan.impacts[1]), bare])
    assert f"--import {path}, line 3, columns e_r, n_ej, v_ej_launch and " in _refused([path], small_plan)
    assert "no observable, but an imported row stands for a finished run" in _refused([path], small_plan)


def test_two_results_for_one_run_in_one_file_are_refused(tmp_path, small_plan):
    run = small_plan.impacts[0]
    path = _written(tmp_path, [_finished_row(run), _finished_row(small_plan.impacts[1]), _finished_row(run, e_r=0.7)])
    assert (f"--import {path}, line 4, column e_r: 0.7, but --import {path}, line 2 has 0.6 for the same run "
            f"{run.id}") in _refused([path], small_plan)


def test_two_results_for_one_run_in_two_files_are_refused(tmp_path, small_plan):
    run = small_plan.impacts[0]
    first = _written(tmp_path, [_finished_row(run)], "first.csv")
    second = _written(tmp_path, [_finished_row(run, e_r=0.7, cpu_s=20.0)], "second.csv")
    message = _refused([first, second], small_plan)
    assert f"--import {second}, line 2, column e_r (and 2 more columns): 0.7, but --import {first}, line 2" in message


def test_identical_rows_of_one_run_are_taken_once(tmp_path, small_plan):
    run = small_plan.impacts[0]
    # other repeats and analysis definitions than the plan's change not what the run computed
    row = {**_finished_row(run), "impact.repeats": 5, "analysis.crater_depth_diameters": 0.5}
    # the second file holds the row as a later study wrote it back: another source, and the
    # membership's columns of a rung that shares the run
    again = {**row, "source": "first.csv", "rung": "coarse", "pair_key": "x"}
    first = _written(tmp_path, [row, row], "first.csv")
    second = _written(tmp_path, [again], "second.csv")
    rows = read_imports([first, second], small_plan)
    assert list(rows.run_id) == [run.id] and rows.source.iloc[0] == str(first)


def test_a_row_not_in_the_study_is_ignored_unchecked(tmp_path, small_plan):
    stranger = {**_finished_row(small_plan.impacts[0]), "run_id": "0123456789abcdef", "incident_velocity": 9.0,
                "cpu_time_s": math.inf, "e_r": math.nan, "n_ej": math.nan, "v_ej_launch": math.nan,
                "energy_ratio": math.nan, "rebounded": math.nan}
    path = _written(tmp_path, [stranger, stranger | {"cpu_time_s": 3.0}, _finished_row(small_plan.impacts[1])])
    rows = read_imports([path], small_plan)
    assert set(rows.run_id) == {"0123456789abcdef", small_plan.impacts[1].id}  # counted, then left out


def test_a_bad_row_stops_converge_before_anything_runs_and_every_problem_is_counted(tmp_path, sweep_dict, capsys):
    sweep = tmp_path / "ladder.yaml"
    sweep.write_text(yaml.safe_dump(_ladder(sweep_dict)))
    plan = make_study(parse_sweep(_ladder(sweep_dict))).merged_plan()
    path = _written(tmp_path, [{**_finished_row(r), "cpu_time_s": math.inf, "wall_time_s": -1.0}
                               for r in plan.impacts])  # 16 problems
    ws = tmp_path / "ws"
    code = main(["converge", str(sweep), "--workspace", str(ws), "--import", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and f"campaign: --import {path}, line 2, column cpu_time_s: inf, but a cost" in err
    assert err.count("campaign: --import") == 10 and "campaign: ... and 6 more problems" in err
    assert not (ws / "impacts").exists() and not (ws / "beds").exists()


def test_the_rows_written_back_carry_the_plan_s_settings(tmp_path, sweep_dict, capsys):
    sweep = tmp_path / "ladder.yaml"
    sweep.write_text(yaml.safe_dump(_ladder(sweep_dict)))
    plan = make_study(parse_sweep(_ladder(sweep_dict))).merged_plan()
    rows = [_finished_row(r) for r in plan.impacts]
    for row in rows:  # a float a hair off (within the tolerance), and an older file without a newer setting
        row["incident_velocity"] *= 1 + 1e-12
        del row["shortcuts.geometry"]
    path = _written(tmp_path, rows)
    ws = tmp_path / "ws"
    code = main(["converge", str(sweep), "--workspace", str(ws), "--no-run", "--import", str(path)])
    assert code == 0, capsys.readouterr().err
    back = pd.read_csv(ws / "tables" / "convergence_runs.csv").drop_duplicates("run_id").set_index("run_id")
    for run in plan.impacts:
        assert back.loc[run.id, "incident_velocity"] == run.incident_velocity  # to the bit
        assert back.loc[run.id, "shortcuts.geometry"] == run.point["shortcuts"]["geometry"]
        assert back.loc[run.id, "case_id"] == run.case_id and back.loc[run.id, "bed_id"] == run.bed.id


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
    study = make_study(load_sweep(STUDY))
    rows = read_imports([archive], study.merged_plan())  # and every row agrees with the plan's run
    members = study.membership()
    assert set(rows.run_id) <= set(members.run_id)
    faithful = set(members[members.rung == "faithful"].run_id)
    assert len(set(rows.run_id) & faithful) >= 4
    assert (rows[rows.run_id.isin(faithful)].cpu_time_s > 1000).all()  # 70 GPa, every grain, t_c/10
