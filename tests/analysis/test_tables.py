"""analysis.tables on a hand-made workspace: the columns of every table, which runs and beds count as
finished, the case statistics against scipy, and the Parquet/CSV round trip."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from analysis import tables as T


def _write(path: Path, data) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data))


def _statepoint(run_id, case_id, v_in, w, repeat, wet_capillary=True):
    return {"id": run_id, "case_id": case_id, "repeat": repeat, "bed_id": f"bed{repeat}",
            "point": {"impact": {"incident_velocity_m_s": v_in, "repeats": 3},
                      "liquid": {"moisture": w, "model": "easo"} if w else {"moisture": w},
                      "grains": {"diameter_mean_m": 2.5e-4}},
            "numerics": {"timestep_s": 1e-7},
            "shortcuts": {"geometry": "monolayer"},
            "capillary": {"bond_number": 2.5, "model": "easo"} if (w and wet_capillary) else None,
            "derived": {"target_x_m": 0.01, "launch": {"vx_m_s": 1.0}}}


def _splash(n_ej, e_r, ke_in=2.0):
    return {"n_ej": n_ej, "e_r": e_r, "v_ej": 0.3, "energy_ratio": 5.0, "rebounded": e_r == e_r,
            "analysis": {"ejection_height_diameters": 1.0}, "ke_in_j": ke_in,
            "kinetic_energy_j": [[0.0, ke_in], [0.001, 0.5]],
            "ejecta": [{"id": 7, "ejection_speed_m_s": 0.4}, {"id": 9, "ejection_speed_m_s": 0.2}],
            "surface_before": {"x_m": [0.0]}}


def _run(root: Path, run_id, case_id, v_in, w, repeat, n_ej, e_r, state="done", **status):
    d = root / run_id
    _write(d / "statepoint.json", _statepoint(run_id, case_id, v_in, w, repeat))
    _write(d / "splash.json", _splash(n_ej, e_r))
    _write(d / "status.json", {"state": state, "wall_time_s": 10.0 + repeat, "cpu_time_s": 9.0,
                               "peak_memory_mb": 50.0, "cost": {"tool_s": 0.5}, **status})
    return d


@pytest.fixture
def runs(tmp_path):
    dirs = [_run(tmp_path, "r3", "wet", 2.0, 0.02, 0, 4, 0.5),
            _run(tmp_path, "r1", "dry", 2.0, 0.0, 1, 9, 0.6),
            _run(tmp_path, "r2", "dry", 2.0, 0.0, 0, 7, 0.4),
            _run(tmp_path, "r0", "fast", 1.0, 0.0, 0, 3, float("nan")),
            _run(tmp_path, "rf", "dry", 2.0, 0.0, 2, 99, 0.9, state="failed")]
    torn = tmp_path / "rt"  # done, but its splash.json is missing
    _write(torn / "statepoint.json", _statepoint("rt", "dry", 2.0, 0.0, 3))
    _write(torn / "status.json", {"state": "done"})
    nosp = tmp_path / "rn"  # done, but no statepoint
    _write(nosp / "splash.json", _splash(1, 0.1))
    _write(nosp / "status.json", {"state": "done"})
    return dirs + [torn, nosp]


def test_run_row_keys_settings_and_costs(runs):
    sp = json.loads((runs[0] / "statepoint.json").read_text())
    row = T.run_row(sp, _splash(4, 0.5), {"wall_time_s": 3.0, "cost": {"tool_s": 0.25}})
    assert list(row)[:6] == T.KEY_COLUMNS
    assert (row["case_id"], row["run_id"], row["incident_velocity"], row["moisture"], row["repeat"], row["bed_id"]) == (
        "wet", "r3", 2.0, 0.02, 0, "bed0")
    assert row["n_ej"] == 4 and "ejecta" not in row and "kinetic_energy_j" not in row and "analysis" not in row
    assert row["impact.incident_velocity_m_s"] == 2.0 and row["liquid.model"] == "easo"
    assert row["grains.diameter_mean_m"] == 2.5e-4
    assert row["analysis.ejection_height_diameters"] == 1.0
    assert row["derived.timestep_s"] == 1e-7
    assert row["shortcut.geometry"] == "monolayer"
    assert row["capillary.bond_number"] == 2.5 and row["capillary.model"] == "easo"
    assert row["bond_number"] == 2.5
    assert row["target_x_m"] == 0.01
    assert row["wall_time_s"] == 3.0 and row["cpu_time_s"] is None and row["peak_memory_mb"] is None
    assert row["cost.tool_s"] == 0.25
    dry = T.run_row(_statepoint("d", "dry", 1.0, 0.0, 0), _splash(1, 0.2))
    assert dry["bond_number"] == 0.0 and not any(k.startswith("capillary.") for k in dry)
    assert dry["wall_time_s"] is None
    bare = T.run_row({k: v for k, v in _statepoint("b", "dry", 1.0, 0.0, 0).items()
                      if k not in ("numerics", "shortcuts", "capillary", "derived")}, {"n_ej": 1})
    assert bare["target_x_m"] is None and bare["bond_number"] == 0.0
    assert not any(k.startswith(("derived.", "shortcut.", "analysis.")) for k in bare)


def test_finished_runs_are_the_done_and_readable_ones(runs):
    got = list(T.finished_runs(runs))
    assert sorted(sp["id"] for sp, _ in got) == ["r0", "r1", "r2", "r3"]
    assert all(len(t) == 2 for t in got)
    with_status = list(T.finished_runs(runs, with_status=True))
    assert all(len(t) == 3 and t[2]["state"] == "done" for t in with_status)


def test_runs_table_sorted_by_speed_moisture_case_repeat(runs):
    frame = T.runs_table(runs)
    assert list(frame.run_id) == ["r0", "r2", "r1", "r3"]
    assert list(frame.index) == [0, 1, 2, 3]
    assert list(frame.columns[:6]) == T.KEY_COLUMNS
    assert list(frame.wall_time_s) == [10.0, 10.0, 11.0, 10.0]
    empty = T.runs_table([])
    assert empty.empty and list(empty.columns) == T.KEY_COLUMNS + T.OBSERVABLES


def test_ejecta_rows_carry_their_run(runs):
    frame = T.ejecta_rows(runs)
    assert len(frame) == 8
    r3 = frame[frame.run_id == "r3"]
    assert list(r3.id) == [7, 9] and list(r3.ejection_speed_m_s) == [0.4, 0.2]
    assert set(r3.case_id) == {"wet"} and set(r3.incident_velocity) == {2.0} and set(r3.moisture) == {0.02}
    assert set(r3.repeat) == {0}
    assert T.ejecta_rows([]).empty


def test_energy_rows_over_time(runs):
    frame = T.energy_rows(runs)
    r3 = frame[frame.run_id == "r3"]
    assert list(r3.time_s) == [0.0, 0.001] and list(r3.kinetic_energy_j) == [2.0, 0.5]
    assert list(r3.ke_over_ke_in) == [1.0, 0.25]
    assert set(r3.case_id) == {"wet"} and set(r3.incident_velocity) == {2.0} and set(r3.moisture) == {0.02}
    assert set(r3.repeat) == {0}
    d = runs[0].parent / "rz"
    _write(d / "statepoint.json", _statepoint("rz", "z", 1.0, 0.0, 0))
    _write(d / "splash.json", _splash(1, 0.1, ke_in=0.0))
    _write(d / "status.json", {"state": "done"})
    zero = T.energy_rows([d])
    assert zero.ke_over_ke_in.isna().all() and len(zero) == 2


def test_beds_table(tmp_path):
    def bed(name, state, **sp):
        _write(tmp_path / name / "status.json", {"state": state, "wall_time_s": 5.0, "cpu_time_s": 4.0,
                                                  "peak_memory_mb": 9.0, "packing": {"solid_fraction": 0.8}})
        _write(tmp_path / name / "statepoint.json", {"id": name, "point": {"liquid": {"moisture": 0.01}}, **sp})
        return tmp_path / name

    dirs = [bed("b1", "done", bed_index=2, parent_bed_id="b0", numerics={"youngs_modulus_pa": 5e6}),
            bed("b2", "running"), bed("b3", "done")]
    (tmp_path / "b4").mkdir()
    _write(tmp_path / "b4" / "status.json", {"state": "done"})  # no statepoint
    frame = T.beds_table(dirs + [tmp_path / "b4"])
    assert list(frame.bed_id) == ["b1", "b3"]
    b1 = frame.iloc[0]
    assert (b1.bed_index, b1.parent_bed_id, b1.moisture, b1.youngs_modulus_pa) == (2, "b0", 0.01, 5e6)
    assert (b1.wall_time_s, b1.cpu_time_s, b1.peak_memory_mb) == (5.0, 4.0, 9.0)
    assert b1["packing.solid_fraction"] == 0.8
    b3 = frame.iloc[1]
    assert b3.bed_index is None or math.isnan(b3.bed_index)
    assert b3.youngs_modulus_pa is None or math.isnan(b3.youngs_modulus_pa)


def _case_frame():
    """Three cases at V_in 2 (two wet ones that differ in model, one dry with NaN liquid settings), one at 1."""
    rows = []
    for case, v, w, model, values in (("d", 2.0, 0.02, "washino", [3.0, 5.0, 8.0]),
                                      ("a", 2.0, 0.02, "easo", [4.0, 6.0, 11.0]),
                                      ("b", 2.0, 0.0, np.nan, [1.0, 2.0, np.inf, -np.inf, "n/a"]),
                                      ("c", 1.0, 0.0, np.nan, [5.0, 7.0])):
        for k, value in enumerate(values):
            rows.append({"case_id": case, "run_id": f"{case}{k}", "incident_velocity": v, "moisture": w,
                         "repeat": k, "liquid.model": model, "n_ej": value, "e_r": 0.5})
    return pd.DataFrame(rows)


def test_summary_statistics_per_case():
    s = T.summary_table(_case_frame())
    assert list(s.incident_velocity) == [1.0, 2.0, 2.0, 2.0] and list(s.moisture) == [0.0, 0.0, 0.02, 0.02]
    assert s["liquid.model"].fillna("-").tolist() == ["-", "-", "easo", "washino"]
    assert list(s.impacts) == [2, 5, 3, 3]
    a = s.iloc[2]
    vals = np.array([4.0, 6.0, 11.0])
    assert a.n_ej_mean == pytest.approx(7.0) and a.n_ej_count == 3
    assert a.n_ej_std == pytest.approx(vals.std(ddof=1))
    assert a.n_ej_sem == pytest.approx(vals.std(ddof=1) / math.sqrt(3))
    lo, hi = stats.t.interval(0.95, 2, loc=7.0, scale=vals.std(ddof=1) / math.sqrt(3))
    assert (a.n_ej_ci95_low, a.n_ej_ci95_high) == pytest.approx((lo, hi))
    b = s.iloc[1]  # +-inf and a word are no values: two left, too few for an interval
    assert b.n_ej_count == 2 and b.n_ej_mean == pytest.approx(1.5)
    assert math.isnan(b.n_ej_ci95_low) and math.isnan(b.n_ej_ci95_high)
    assert b.e_r_count == 5 and b.e_r_std == 0.0


def test_empty_summary_has_the_case_columns():
    s = T.summary_table(pd.DataFrame())
    assert s.empty and list(s.columns) == ["incident_velocity", "moisture"]


def test_tables_written_and_read_back(tmp_path, runs):
    out = tmp_path / "ws" / "tables"
    tables = T.write_tables(runs, out, bed_dirs=[])
    assert set(tables) == {"runs", "ejecta", "summary", "energy", "beds"}
    for name in tables:
        assert (out / f"{name}.csv").exists() and (out / f"{name}.parquet").exists()
    back = T.read_table(out, "runs")
    assert list(back.run_id) == ["r0", "r2", "r1", "r3"] and list(back.columns) == list(tables["runs"].columns)
    csv = pd.read_csv(out / "summary.csv")
    assert list(csv.columns) == list(tables["summary"].columns)
    assert len(T.read_table(out, "ejecta")) == 8
    (out / "runs.parquet").write_bytes(b"not parquet")
    assert list(T.read_table(out, "runs").run_id) == ["r0", "r2", "r1", "r3"]  # from the CSV
    assert T.read_table(out, "nothing") is None
    assert T.write_tables(runs, tmp_path / "no_beds")["beds"].empty


# ------------------------------------------------- tests written against the survivors of the second run


def test_a_finished_run_after_an_unfinished_one_is_read(tmp_path):
    dirs = [_run(tmp_path, "a", "dry", 1.0, 0.0, 0, 1, 0.5, state="running"),
            _run(tmp_path, "b", "dry", 1.0, 0.0, 1, 2, 0.5),
            _run(tmp_path, "c", "dry", 1.0, 0.0, 2, 3, 0.5, state="failed"),
            _run(tmp_path, "d", "dry", 1.0, 0.0, 3, 4, 0.5)]
    assert [sp["id"] for sp, _ in T.finished_runs(dirs)] == ["b", "d"]
    assert list(T.runs_table(dirs).run_id) == ["b", "d"]


def test_records_without_the_optional_blocks_add_no_empty_columns(tmp_path):
    """A splash.json without analysis, ejecta or kinetic energy, and a statepoint without numerics or
    shortcuts, give a row without such columns and no ejecta or energy rows (not a crash)."""
    sp = {k: v for k, v in _statepoint("b", "dry", 1.0, 0.0, 0).items() if k not in ("numerics", "shortcuts")}
    row = T.run_row(sp, {"n_ej": 1})
    assert not {"analysis", "derived", "shortcut"} & set(row)
    d = tmp_path / "b"
    _write(d / "statepoint.json", sp)
    _write(d / "splash.json", {"n_ej": 1, "ke_in_j": 1.0})
    _write(d / "status.json", {"state": "done"})
    assert T.ejecta_rows([d]).empty and T.energy_rows([d]).empty
    assert list(T.runs_table([d]).run_id) == ["b"]


def test_tables_are_written_again_into_the_same_folder(tmp_path, runs):
    """`campaign report` rewrites the tables of a campaign it reported on before."""
    out = tmp_path / "tables"
    T.write_tables(runs, out)
    again = T.write_tables(runs[:2], out)
    assert len(again["runs"]) == 2 and len(T.read_table(out, "runs")) == 2


def test_the_parquet_file_holds_the_table(tmp_path):
    frame = pd.DataFrame({"run_id": ["0042", "a1"], "n_ej": [3, 4], "v_ej": [0.25, math.nan],
                          "rebounded": [True, False]})
    T.write_frame(frame, tmp_path, "t")
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "t.parquet"), frame)


def test_reading_a_table_prefers_parquet_which_keeps_the_types(tmp_path):
    """Run ids are hex strings and may be all digits: from the Parquet file "0042" stays "0042" (the CSV
    would read it back as the number 42)."""
    frame = pd.DataFrame({"run_id": ["0042", "0043"], "n_ej": [3, 4]})
    T.write_frame(frame, tmp_path, "t")
    pd.testing.assert_frame_equal(T.read_table(tmp_path, "t"), frame)
    assert pd.read_csv(tmp_path / "t.csv").run_id.tolist() == [42, 43]
