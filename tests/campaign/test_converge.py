"""The convergence study: rungs from the sweep, pairs by bed and impact point, paired statistics."""

from __future__ import annotations

import copy
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from analysis.convergence import convergence_table, markdown_table, paired_difference
from analysis.convergence_summary import speedup_text
from analysis.stats import t_quantile_95
from campaign.converge import make_study, pair_key
from campaign.spec import SpecError, expand_rungs, load_sweep, parse_sweep

from ..conftest import ROOT, SWEEPS, smoke_ladder_file


def ladder(sweep_dict: dict, rungs: list[dict], faithful: str = "ref") -> dict:
    data = copy.deepcopy(sweep_dict)
    data["convergence"] = {"faithful": faithful, "rungs": rungs}
    return data


def test_list_settings_make_one_rung_per_combination(sweep_dict):
    sweep = parse_sweep(ladder(sweep_dict, [
        {"name": "ref"},
        {"name": "cut", "settings": {"numerics.timestep_fraction": [0.05, 0.2],
                                     "shortcuts.frozen_depth_diameters": [5, 10], "shortcuts.flight": "closed_form"}},
    ]))
    rungs = expand_rungs(sweep)
    names = [r[0] for r in rungs]
    assert names[0] == "ref" and len(names) == 5
    assert "cut[timestep_fraction=0.2,frozen_depth_diameters=5]" in names
    assert all(r[2]["shortcuts.flight"] == "closed_form" for r in rungs[1:])


@pytest.mark.parametrize("rung, message", [
    ({"name": "x", "settings": {"material.friction_coefficient": 0.5}}, "numerical settings only"),
    ({"name": "x", "settings": {"numerics.no_such": 1}}, "unknown setting"),
    ({"name": "x", "settings": {"numerics.timestep_fraction": -1}}, "convergence.rungs.x.numerics.timestep_fraction"),
    ({"name": "x", "compare_to": "nobody"}, "'nobody' is not a rung name"),
    ({"name": "ref"}, "used twice"),
    ({"name": "x", "like": "nobody"}, "convergence.rungs.1.like: 'nobody' is not an earlier rung's name"),
])
def test_bad_rungs_are_refused_naming_the_field(sweep_dict, rung, message):
    with pytest.raises(SpecError) as err:
        parse_sweep(ladder(sweep_dict, [{"name": "ref"}, rung]))
    assert message in str(err.value)


def test_a_rung_like_an_earlier_one_starts_from_its_settings(sweep_dict):
    sweep = parse_sweep(ladder(sweep_dict, [
        {"name": "ref"},
        {"name": "cut", "settings": {"numerics.timestep_fraction": 0.2, "shortcuts.flight": "closed_form"}},
        {"name": "cut_dt", "like": "cut", "settings": {"numerics.timestep_fraction": [0.05, 0.1]}},
        {"name": "cut_deep", "like": "cut", "settings": {"shortcuts.frozen_depth_diameters": 20}},
    ]))
    rungs = {name: settings for name, _, settings in expand_rungs(sweep)}
    assert rungs["cut_deep"] == {"numerics.timestep_fraction": 0.2, "shortcuts.flight": "closed_form",
                                 "shortcuts.frozen_depth_diameters": 20}
    assert rungs["cut_dt[timestep_fraction=0.05]"] == {"numerics.timestep_fraction": 0.05,
                                                        "shortcuts.flight": "closed_form"}
    assert rungs["cut"] == {"numerics.timestep_fraction": 0.2, "shortcuts.flight": "closed_form"}
    with pytest.raises(SpecError, match=r"rungs.0.like: 'cut' is not an earlier rung's name \(earlier rungs: none\)"):
        parse_sweep(ladder(sweep_dict, [{"name": "ref", "like": "cut"}, {"name": "cut"}]))


def test_faithful_must_be_a_rung(sweep_dict):
    with pytest.raises(SpecError, match="convergence.faithful: 'nope' is not a rung name"):
        parse_sweep(ladder(sweep_dict, [{"name": "ref"}, {"name": "b"}], faithful="nope"))


def test_rungs_share_beds_and_impact_points_and_pair_by_them(sweep_dict):
    sweep_dict["bed"]["settle_youngs_modulus_pa"] = 5.0e6
    sweep = parse_sweep(ladder(sweep_dict, [
        {"name": "ref", "settings": {"numerics.stiffness_policy": "max_overlap", "impact.repeats": 1}},
        {"name": "soft"},
        {"name": "fast", "settings": {"numerics.timestep_fraction": 0.2, "shortcuts.flight": "closed_form"}},
    ]))
    study = make_study(sweep)
    members = study.membership()
    ref, soft, fast = (members[members.rung == r] for r in ("ref", "soft", "fast"))
    assert len(ref) == 4 and len(soft) == len(fast) == 4 * sweep.impact.repeats
    # the time step and the flight change no bed: fast and soft run on the same beds
    assert set(fast.bed_id) == set(soft.bed_id)
    # every rung's beds are relaxed from one soft-settled base bed per seed
    roots = set()
    for rung in study.rungs:
        for run in rung.plan.impacts:
            bed = run.bed
            while bed.parent is not None:
                bed = bed.parent
            roots.add(bed.id)
    assert len(roots) == 1
    # pairs: the same physical point and repeat in every rung; the reference is the faithful rung
    assert set(ref.pair_key) <= set(soft.pair_key) == set(fast.pair_key)
    assert (members.reference == "ref").all()
    merged = study.merged_plan()
    assert len(merged.impacts) == len({r.id for r in merged.impacts})
    assert [r.repeat for r in merged.impacts] == sorted(r.repeat for r in merged.impacts)


def test_the_shipped_study_pairs_every_rung_with_the_faithful_one():
    study = make_study(load_sweep(SWEEPS / "convergence.yaml"))
    members = study.membership()
    faithful = set(members[members.rung == "faithful"].pair_key)
    assert len(faithful) == 30  # V_in 1, 5, 7 x w 0, 0.03 x 5 impact points
    for rung, rows in members.groupby("rung"):
        assert faithful <= set(rows.pair_key) or rows.reference.iloc[0] != "faithful", rung


def test_pair_key_ignores_numerics_and_keeps_the_physical_point():
    study = make_study(load_sweep(SWEEPS / "convergence.yaml"))
    faithful = study.rungs[0].plan.impacts[0]
    soft = next(r for r in study.rungs[4].plan.impacts if r.repeat == faithful.repeat
                and r.point["impact"] == {**faithful.point["impact"], "repeats": r.point["impact"]["repeats"]}
                and r.moisture == faithful.moisture)
    assert pair_key(faithful) == pair_key(soft) and faithful.id != soft.id


def test_paired_difference_is_a_t_interval_and_none_below_three_pairs():
    diff = np.array([1.0, 2.0, 3.0, 4.0])
    out = paired_difference(diff)
    half = t_quantile_95(4) * np.std(diff, ddof=1) / 2
    assert out["n_pairs"] == 4 and out["diff_mean"] == 2.5 and out["diff_sd"] == pytest.approx(np.std(diff, ddof=1))
    assert out["diff_half_width"] == pytest.approx(half) and out["diff_ci95_low"] == pytest.approx(2.5 - half)
    two = paired_difference(np.array([1.0, 2.0, np.nan]))
    assert two["n_pairs"] == 2 and math.isnan(two["diff_half_width"])


def _rows():
    """Two rungs on six pairs: 'b' is 'a' + 0.1 with noise; 'a' costs ten times more."""
    rng = np.random.default_rng(5)
    base = rng.normal(0.6, 0.1, 6)
    common = {"incident_velocity": [1, 1, 1, 5, 5, 5], "moisture": 0.0, "pair_key": [f"k{i}" for i in range(6)]}
    a = pd.DataFrame({**common, "rung": "a", "reference": "a", "e_r": base, "cpu_time_s": 10.0, "wall_time_s": 11.0})
    b = pd.DataFrame({**common, "rung": "b", "reference": "a", "e_r": base + 0.1 + rng.normal(0, 0.01, 6),
                      "cpu_time_s": 1.0, "wall_time_s": 1.5})
    return pd.concat([a, b], ignore_index=True), base


def test_convergence_table_pairs_by_key_and_gives_cost_ratios():
    rows, base = _rows()
    table = convergence_table(rows, observables=["e_r"])
    pooled = table[(table.rung == "b") & (table.group == "all")].iloc[0]
    diff = rows[rows.rung == "b"].e_r.to_numpy() - base
    assert pooled.n_pairs == 6 and pooled.diff_mean == pytest.approx(diff.mean())
    assert pooled.speedup_cpu == pytest.approx(10.0) and pooled.cpu_s_per_impact == 1.0
    assert pooled.reference_mean == pytest.approx(base.mean())
    assert not pooled.zero_in_ci and not pooled.within_tolerance
    per_speed = table[(table.rung == "b") & table.group.str.startswith("V_in=") & ~table.group.str.contains("w=")]
    assert sorted(per_speed.incident_velocity) == [1.0, 5.0] and (per_speed.n_pairs == 3).all()
    per_case = table[(table.rung == "b") & table.group.str.contains(" w=")]
    assert list(per_case.group) == ["V_in=1 w=0", "V_in=5 w=0"] and (per_case.n_pairs == 3).all()
    itself = table[(table.rung == "a") & (table.group == "all")].iloc[0]
    assert itself.diff_mean == 0 and itself.speedup_cpu == 1.0


def test_convergence_table_drops_pairs_where_the_observable_is_undefined():
    rows, _ = _rows()
    rows.loc[(rows.rung == "b") & (rows.pair_key == "k0"), "e_r"] = np.nan  # trapped in one rung only
    pooled = convergence_table(rows, observables=["e_r"]).query("rung == 'b' and group == 'all'").iloc[0]
    assert pooled.n_pairs == 5


def test_markdown_table_marks_what_misses_the_tolerance():
    rows, _ = _rows()
    md = markdown_table(convergence_table(rows, observables=["e_r"]), {"b": "x=1"}, ["a", "b"])
    lines = md.strip().splitlines()
    assert lines[0].startswith("| rung | vs |") and len(lines) == 4
    assert lines[2].startswith("| a | a |") and "ref 0.588 (n=6)" in lines[2]
    assert "**" in lines[3] and "10x" in lines[3]


def test_rung_patterns_split_at_commas_outside_brackets():
    from campaign.converge import split_rung_patterns

    assert split_rung_patterns("overlap05,fast[max_overlap_fraction=0.1,timestep_fraction=0.2],cut_*") == \
        ["overlap05", "fast[max_overlap_fraction=0.1,timestep_fraction=0.2]", "cut_*"]
    assert split_rung_patterns("faithful") == ["faithful"] and split_rung_patterns("a,,b") == ["a", "b"]
    study = make_study(load_sweep(SWEEPS / "convergence.yaml"))
    chosen = study.selected(split_rung_patterns("overlap05,fast[max_overlap_fraction=0.1,timestep_fraction=0.2]"))
    assert [r.name for r in chosen.rungs] == ["overlap05", "fast[max_overlap_fraction=0.1,timestep_fraction=0.2]"]


def test_reference_replaces_the_faithful_rung_but_not_an_own_compare_to(tmp_path, capsys):
    import dataclasses

    from campaign.cli import main

    study = make_study(load_sweep(SWEEPS / "convergence.yaml"))
    moved = dataclasses.replace(study, faithful="overlap05").membership().drop_duplicates("rung")
    refs = dict(zip(moved.rung, moved.reference))
    assert refs["fast[max_overlap_fraction=0.1,timestep_fraction=0.2]"] == "overlap05"
    assert refs["cut_dt[timestep_fraction=0.2]"] == "overlap20"  # its own compare_to stays
    code = main(["converge", str(SWEEPS / "convergence.yaml"), "--workspace", str(tmp_path / "ws"),
                 "--no-run", "--reference", "overlap5"])
    assert code == 2 and "--reference overlap5 is not a rung" in capsys.readouterr().err


def test_beds_pair_by_seed_and_moisture_and_compare_their_packing():
    """A cheaper bed preparation is judged on its packing, bed seed by bed seed, per moisture."""
    from analysis.convergence import PACKING_OBSERVABLES

    rng = np.random.default_rng(11)
    keys = [f"s{i}-w{w}" for w in (0.0, 0.03) for i in range(4)]
    moisture = [w for w in (0.0, 0.03) for _ in range(4)]
    porosity = rng.normal(0.17, 0.002, 8)
    common = {"pair_key": keys, "moisture": moisture, "packing.coordination": 3.4,
              "packing.surface_roughness_diameters": 0.55, "packing.depth_diameters": 49.0}
    ref = pd.DataFrame({**common, "rung": "old", "reference": "old", "packing.porosity": porosity,
                        "cpu_time_s": 250.0, "wall_time_s": 260.0})
    cheap = pd.DataFrame({**common, "rung": "cheap", "reference": "old", "packing.porosity": porosity + 0.01,
                          "cpu_time_s": 100.0, "wall_time_s": 110.0})
    table = convergence_table(pd.concat([ref, cheap], ignore_index=True), PACKING_OBSERVABLES, by=("moisture",))
    mine = table[table.rung == "cheap"]
    pooled = mine[(mine.group == "all") & (mine.observable == "packing.porosity")].iloc[0]
    assert pooled.n_pairs == 8 and pooled.diff_mean == pytest.approx(0.01)
    assert pooled.speedup_cpu == pytest.approx(2.5) and not pooled.zero_in_ci
    per_w = mine[(mine.group != "all") & (mine.observable == "packing.porosity")]
    assert list(per_w.group) == ["w=0", "w=0.03"] and (per_w.n_pairs == 4).all()
    assert per_w.incident_velocity.isna().all() and list(per_w.moisture) == [0.0, 0.03]
    same = mine[(mine.group == "all") & (mine.observable == "packing.depth_diameters")].iloc[0]
    assert same.diff_mean == 0 and same.within_tolerance


def test_a_group_of_the_table_renders_on_its_own():
    rows, _ = _rows()
    table = convergence_table(rows, observables=["e_r"])
    md = markdown_table(table, {}, ["a", "b"], group="V_in=5 w=0")
    assert "(n=3)" in md and "(n=6)" not in md and len(md.strip().splitlines()) == 4


def test_pairs_on_one_impact_point_count_once_in_the_interval_over_points():
    """Three speeds on each of three points: the point's surface moves all its pairs alike, so the
    per-pair interval is narrow and the interval over the three point means is the honest one."""
    rng = np.random.default_rng(3)
    offsets = np.repeat([0.3, -0.2, 0.1], 3) + rng.normal(0, 0.001, 9)
    base = rng.normal(0.6, 0.1, 9)
    common = {"incident_velocity": [1, 5, 7] * 3, "moisture": 0.0, "pair_key": [f"k{i}" for i in range(9)],
              "point_key": np.repeat(["p0", "p1", "p2"], 3), "cpu_time_s": 1.0, "wall_time_s": 1.0}
    rows = pd.concat([pd.DataFrame({**common, "rung": "a", "reference": "a", "e_r": base}),
                      pd.DataFrame({**common, "rung": "b", "reference": "a", "e_r": base + offsets})])
    pooled = convergence_table(rows, observables=["e_r"]).query("rung == 'b' and group == 'all'").iloc[0]
    means = np.array([offsets[i:i + 3].mean() for i in (0, 3, 6)])
    assert pooled.n_pairs == 9 and pooled.n_points == 3
    assert pooled.point_half_width == pytest.approx(t_quantile_95(3) * means.std(ddof=1) / math.sqrt(3))
    assert pooled.point_half_width > pooled.diff_half_width
    md = markdown_table(convergence_table(rows, observables=["e_r"]), {}, ["a", "b"])
    assert "(n=9; 3 points: ±" in md


def test_each_moisture_and_each_speed_also_gets_its_own_group():
    """A shortcut may act on wet beds only: the pooled interval hides that, each moisture's shows it."""
    rng = np.random.default_rng(11)
    base = rng.normal(0.6, 0.1, 12)
    w = np.repeat([0.0, 0.03], 6)
    common = {"incident_velocity": [1, 5, 7] * 4, "moisture": w, "pair_key": [f"k{i}" for i in range(12)],
              "cpu_time_s": 1.0, "wall_time_s": 1.0}
    shift = np.where(w > 0, 0.0, 0.06) + rng.normal(0, 0.001, 12)  # only the dry pairs move
    rows = pd.concat([pd.DataFrame({**common, "rung": "a", "reference": "a", "e_r": base}),
                      pd.DataFrame({**common, "rung": "b", "reference": "a", "e_r": base + shift})])
    table = convergence_table(rows, observables=["e_r"]).query("rung == 'b'").set_index("group")
    assert list(table.index) == ["all", "V_in=1", "V_in=5", "V_in=7", "w=0", "w=0.03",
                                 "V_in=1 w=0", "V_in=1 w=0.03", "V_in=5 w=0", "V_in=5 w=0.03",
                                 "V_in=7 w=0", "V_in=7 w=0.03"]
    assert table.loc["w=0.03"].n_pairs == 6 and table.loc["w=0.03"].zero_in_ci
    assert table.loc["w=0"].diff_mean == pytest.approx(shift[:6].mean()) and not table.loc["w=0"].zero_in_ci
    assert math.isnan(table.loc["w=0"].incident_velocity) and table.loc["V_in=5"].n_pairs == 4
    assert math.isnan(table.loc["V_in=5"].moisture)


def test_the_cost_axis_labels_decades_only_over_more_than_two_decades(tmp_path):
    from analysis.convergence_plot import cost_tick_subs, plot_convergence

    assert cost_tick_subs(pd.Series([5.1, 1934.0])) == (1.0,)  # the defaults against the faithful rung
    assert cost_tick_subs(pd.Series([20.0, 150.0, np.nan, 0.0])) == (1.0, 2.0, 5.0)
    assert cost_tick_subs(pd.Series([], dtype=float)) == (1.0, 2.0, 5.0)
    rows, _ = _rows()
    out = plot_convergence(convergence_table(rows, observables=["e_r", "n_ej"]), tmp_path / "c.png")
    assert out is not None and out.stat().st_size > 1000


def test_pairs_for_half_width_is_the_smallest_n_whose_t_interval_is_narrow_enough():
    from analysis.convergence import pairs_for_half_width

    n = pairs_for_half_width(1.0, 0.5)
    assert n == 18  # t_{0.975,17} / sqrt(18) = 0.497; t_{0.975,16} / sqrt(17) = 0.514
    assert t_quantile_95(18) / math.sqrt(18) <= 0.5 < t_quantile_95(17) / math.sqrt(17)
    big = pairs_for_half_width(3.0, 0.1)  # past the doubling: bisection gives the exact smallest n
    assert t_quantile_95(big) * 3.0 / math.sqrt(big) <= 0.1 < t_quantile_95(big - 1) * 3.0 / math.sqrt(big - 1)
    assert pairs_for_half_width(0.0, 0.1) == 3 and pairs_for_half_width(0.01, 1.0) == 3
    assert math.isnan(pairs_for_half_width(math.nan, 0.1)) and math.isnan(pairs_for_half_width(1.0, 0.0))
    assert math.isnan(pairs_for_half_width(1000.0, 1.0))  # beyond any study: no number


def test_verdict_tells_a_bias_from_an_interval_too_wide():
    from analysis.convergence import verdict

    def stats(mean, half):
        return {"diff_half_width": half, "diff_ci95_low": mean - half, "diff_ci95_high": mean + half}

    assert verdict(stats(0.01, 0.05), 1.0) == "within"
    assert verdict(stats(0.01, 0.2), 1.0) == "too wide"
    assert verdict(stats(0.3, 0.2), 1.0) == "biased" and verdict(stats(-0.3, 0.05), 1.0) == "biased"
    assert verdict(stats(0.0, math.nan), 1.0) == "no interval" and verdict(stats(0.0, 0.1), math.nan) == "no interval"


def test_a_too_wide_cell_says_how_many_pairs_would_settle_it():
    rng = np.random.default_rng(3)
    base = rng.normal(1.0, 0.05, 6)
    common = {"incident_velocity": 5, "moisture": 0.0, "pair_key": [f"k{i}" for i in range(6)]}
    a = pd.DataFrame({**common, "rung": "a", "reference": "a", "n_ej": base, "cpu_time_s": 10.0, "wall_time_s": 10.0})
    noise = np.array([0.3, -0.3, 0.2, -0.2, 0.1, -0.1])  # mean 0, spread 0.24: too wide at n = 6
    b = a.assign(rung="b", n_ej=base + noise, cpu_time_s=1.0)
    table = convergence_table(pd.concat([a, b], ignore_index=True), observables=["n_ej"])
    row = table.query("rung == 'b' and group == 'all'").iloc[0]
    assert row.verdict == "too wide" and not row.within_tolerance
    sd = float(np.std(noise, ddof=1))
    expected = next(n for n in range(3, 1000) if t_quantile_95(n) * sd / math.sqrt(n) <= 0.1 * base.mean())
    assert row.pairs_for_tolerance == expected
    md = markdown_table(table, {}, ["a", "b"])
    assert f"~{expected} pairs for ± 10%" in md


def test_an_empty_panel_says_why_and_every_panel_shares_the_cost_axis(tmp_path):
    from analysis.convergence_plot import cost_limits, undefined_note

    low, high = cost_limits(pd.Series([6.0, np.nan, 0.0, 3000.0]))
    assert low < 6.0 and high > 3000.0 and cost_limits(pd.Series([np.nan])) is None
    rows, _ = _rows()
    rows["crater_area_m2"] = 0.0  # a wet bed with no thresholded crater in any pair
    table = convergence_table(rows, observables=["e_r", "crater_area_m2"])
    crater = table.query("observable == 'crater_area_m2' and group == 'all'")
    assert crater.rel_diff.isna().all()
    assert undefined_note(crater) == "reference mean 0 in all 6 pairs:\nno relative difference"
    assert undefined_note(crater.iloc[0:0]) == "no pair defines it"


# -------------------- folded in from tests/test_converge_binary.py (before the tests mirrored the packages)
# `campaign converge` on the real binary, end to end on the smoke scene: two time-step rungs on the same
# bed and impact points give the convergence tables, the Markdown table and the figure, paired by impact.


@pytest.mark.liggghts
def test_a_two_rung_ladder_runs_pairs_and_draws(tmp_path):
    path = smoke_ladder_file(tmp_path)
    ws = tmp_path / "ws"
    run = subprocess.run([sys.executable, "-m", "campaign.cli", "converge", str(path), "--workspace", str(ws),
                          "-j", "2"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    table = pd.read_csv(ws / "tables" / "convergence.csv")
    row = table[(table.rung == "coarse") & (table.observable == "e_r") & (table.group == "all")].iloc[0]
    assert row.reference == "fine" and row.n_pairs == 3
    assert row.diff_ci95_low <= row.diff_mean <= row.diff_ci95_high
    assert row.cpu_s_per_impact > 0 and row.reference_cpu_s_per_impact > 0 and row.bed_cpu_s > 0  # costs recorded
    own = table[(table.rung == "fine") & (table.observable == "e_r") & (table.group == "all")].iloc[0]
    assert own.diff_mean == 0
    assert (ws / "figures" / "convergence.png").stat().st_size > 10_000
    md = (ws / "tables" / "convergence.md").read_text()
    assert "| coarse |" in md and md.rstrip().endswith("the interval excludes zero.")  # the marks explained
    assert set(table.verdict) <= {"within", "too wide", "biased", "no interval"}
    summary = (ws / "tables" / "convergence_summary.md").read_text()  # the README's short table
    assert "| all | fine (reference, n = 3" not in summary and "| pooled | fine (reference, n = 3" in summary
    assert "| pooled | coarse | " in summary and f"| {speedup_text(row.speedup_cpu)} |" in summary
    # a second call with --no-run rebuilds the same table without running anything
    again = subprocess.run([sys.executable, "-m", "campaign.cli", "converge", str(path), "--workspace", str(ws),
                            "--no-run"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    pd.testing.assert_frame_equal(pd.read_csv(ws / "tables" / "convergence.csv"), table)
    # another workspace (another machine) imports the finished impacts: it runs only what they lack
    runs = pd.read_csv(ws / "tables" / "convergence_runs.csv")
    assert len(runs) == 6 and set(runs.source) == {"workspace"} and runs.ran_on.nunique() == 1
    fine_only = tmp_path / "fine.csv"
    runs[runs.rung == "fine"].to_csv(fine_only, index=False)
    other = tmp_path / "other"
    moved = subprocess.run([sys.executable, "-m", "campaign.cli", "converge", str(path), "--workspace", str(other),
                            "-j", "2", "--import", str(fine_only)], cwd=ROOT, capture_output=True, text=True,
                           timeout=600)
    assert moved.returncode == 0, moved.stderr
    assert "3 finished impacts imported" in moved.stderr and "running 2 of 2 rungs, 3 impacts" in moved.stderr
    assert sorted(p.parent.name for p in (other / "impacts").glob("*/status.json")) == \
        sorted(runs[runs.rung == "coarse"].run_id)  # the fine rung's impacts were not run again
    table_moved = pd.read_csv(other / "tables" / "convergence.csv")
    same = ["rung", "observable", "group", "n_pairs", "diff_mean", "diff_half_width", "reference_mean"]
    pd.testing.assert_frame_equal(table_moved[same], table[same])
    # `campaign report` of the study keeps every rung in its tables and tests the paper on the faithful one
    report = subprocess.run([sys.executable, "-m", "campaign.cli", "report", str(path), "--workspace", str(ws),
                             "--tables-only"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert report.returncode == 0, report.stderr
    assert len(pd.read_csv(ws / "tables" / "runs.csv")) == 6 and "faithful rung 'fine' alone" in report.stderr
    claims = pd.read_csv(ws / "tables" / "claims.csv")
    assert claims.n.max() == 3  # the 3 fine impacts, not the 6 of both rungs
