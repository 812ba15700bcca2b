"""The reproduction report (studies/reproduction.py) on small constructed workspaces whose numbers are known."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from PIL import Image

from analysis.claims import CONTRADICTED, NOT_REPRODUCED, NOT_SHOWN, NOT_TESTABLE, REPRODUCED, claims_table
from analysis.experiments import experiments_table
from analysis.tables import summary_table
from studies import reproduction as rep

HISTORY = pd.DataFrame({"started_utc": ["2026-12-01T10:00:00Z", "2026-12-01T11:00:00Z", "2026-12-02T09:00:00Z"],
                        "wall_s": [120.0, 3480.0, 600.0], "tool_s": [5.0, 40.0, 8.0],
                        "impacts_done": [3, 250, 27], "impacts_failed": [0, 1, 0], "beds_failed": [0, 0, 0],
                        "jobs": [2, 2, 1], "host": ["box", "box", "other"]})


def campaign_runs(seed: int = 1, wet_n_ej_shift: float = -3.0) -> pd.DataFrame:
    """V_in 1, 3, 5; w 0 and 0.03; 4 repeats; N_ej falls with moisture by wet_n_ej_shift."""
    rng = np.random.default_rng(seed)
    rows = []
    for v in (1.0, 3.0, 5.0):
        for w in (0.0, 0.03):
            for rep_ in range(4):
                rows.append({"case_id": f"c{v}{w}", "run_id": f"r{v}{w}{rep_}", "incident_velocity": v,
                             "moisture": w, "repeat": rep_, "bed_id": f"b{w}{rep_}",
                             "e_r": 0.5 + 0.01 * v + rng.normal(0, 0.01), "rebounded": 1.0,
                             "n_ej": 2.0 * v + (wet_n_ej_shift if w else 0.0) + rng.normal(0, 0.5) + 5,
                             "v_ej": 0.3 + rng.normal(0, 0.01), "v_ej_launch": 0.3 + rng.normal(0, 0.01),
                             "energy_ratio": 2.0 + rng.normal(0, 0.1), "cpu_time_s": 10.0,
                             "bond_number": 79.0 if w else 0.0})
    return pd.DataFrame(rows)


def write_workspace(root, runs: pd.DataFrame | None, history: pd.DataFrame | None = None,
                    claims: pd.DataFrame | None = None, png: bool = True):
    """A reported workspace: tables as CSV only (read_table falls back to them), history and one PNG."""
    tables = root / "tables"
    tables.mkdir(parents=True)
    if runs is not None:
        runs.to_csv(tables / "runs.csv", index=False)
        summary_table(runs).to_csv(tables / "summary.csv", index=False)
        (claims if claims is not None else claims_table(runs)).to_csv(tables / "claims.csv", index=False)
        experiments_table(runs).to_csv(tables / "experiments.csv", index=False)
    if history is not None:
        history.to_csv(root / "history.csv", index=False)
    if png:
        (root / "figures").mkdir()
        Image.new("RGBA", (40, 20), (255, 0, 0, 255)).save(root / "figures" / "fig08_restitution.png")
    return root


def claims_frame(verdicts: dict[str, str]) -> pd.DataFrame:
    return pd.DataFrame([{"id": cid, "section": "3.3", "statement": f"statement {cid}", "observable": "x",
                          "test": "t", "paper": "p", "measured": 1.0, "ci95_low": 0.5, "ci95_high": 1.5, "n": 5,
                          "verdict": v, "why": "because"} for cid, v in verdicts.items()])


# --------------------------------------------------------------------------- claims side by side


def test_which_regime_both_one_neither_untestable():
    assert rep.which_regime({"monolayer": REPRODUCED, "disks": REPRODUCED}) == "both"
    assert rep.which_regime({"monolayer": NOT_REPRODUCED, "disks": REPRODUCED}) == "disks"
    assert rep.which_regime({"monolayer": REPRODUCED, "disks": NOT_TESTABLE}) == "monolayer"
    assert rep.which_regime({"monolayer": NOT_REPRODUCED, "disks": NOT_TESTABLE}) == "neither"
    assert rep.which_regime({"monolayer": NOT_REPRODUCED, "disks": NOT_REPRODUCED}) == "neither"
    assert rep.which_regime({"monolayer": NOT_TESTABLE, "disks": None}) == "not testable"


def test_side_by_side_union_of_ids_and_verdicts():
    mono = claims_frame({"a": REPRODUCED, "b": NOT_REPRODUCED, "c": NOT_REPRODUCED, "d": NOT_TESTABLE,
                         "only_mono": REPRODUCED})
    disks = claims_frame({"a": REPRODUCED, "b": REPRODUCED, "c": NOT_TESTABLE, "d": NOT_TESTABLE})
    table = rep.side_by_side({"monolayer": mono, "disks": disks}).set_index("id")
    which = table["which regime reproduces it"].to_dict()
    assert which == {"a": "both", "b": "disks", "c": "neither", "d": "not testable", "only_mono": "monolayer"}
    assert table.loc["only_mono", "disks"] == "absent"
    assert table.loc["a", "monolayer"] == "1.00 [0.500, 1.50] n=5, **reproduced**"
    assert "(because)" in table.loc["d", "disks"]  # a claim not testable says why


def test_verdict_counts_per_regime():
    mono = claims_frame({"a": REPRODUCED, "b": REPRODUCED, "c": NOT_TESTABLE})
    lines = rep.verdict_counts({"monolayer": mono, "disks": None})
    assert "| reproduced | 2 | 0 |" in lines
    assert "| not testable here | 1 | 0 |" in lines
    assert "| total | 3 | 0 |" in lines


# --------------------------------------------------------------------------- cost


def test_wall_time_from_history(tmp_path):
    cost = rep.history_cost(HISTORY)
    assert cost["total_wall_s"] == pytest.approx(4200.0)
    assert cost["invocations"] == 3
    assert cost["single_wall_s"] == pytest.approx(3480.0) and cost["single_impacts"] == 250
    assert cost["single_host"] == "box" and cost["hosts"] == "box, other"
    ws = rep.load_workspace(rep.MONOLAYER, write_workspace(tmp_path / "mono", campaign_runs(), HISTORY))
    row = rep.cost_row(ws)
    assert row[2] == "24"  # impacts finished
    assert row[4].startswith("4200 s (1.17 h) over 3")
    assert row[5].startswith("3480 s (0.967 h), 250 impacts, -j 2 on box")
    assert row[7].startswith("240 s")  # 24 impacts x 10 CPU s


def test_history_missing_says_not_recorded(tmp_path):
    ws = rep.load_workspace(rep.DISKS, write_workspace(tmp_path / "disks", campaign_runs()))
    assert ws.history is None
    assert rep.cost_row(ws)[4:7] == ["not recorded"] * 3


# --------------------------------------------------------------------------- intervals


def test_interval_with_fewer_than_three_values_is_na():
    assert rep.interval_cell(0.5, math.nan, math.nan, 2) == "0.500, n/a (n=2)"
    assert rep.interval_cell(0.5, 0.4, 0.6, 2.0) == "0.500, n/a (n=2)"  # even if an interval was written
    assert rep.interval_cell(math.nan, math.nan, math.nan, 0) == "n/a (n=0)"
    assert rep.interval_cell(0.5123, 0.41, 0.6, 3) == "0.512 [0.410, 0.600] n=3"


def test_results_table_shows_na_for_two_impacts():
    runs = campaign_runs()
    runs = runs[~((runs.incident_velocity == 1.0) & (runs.moisture == 0.0) & (runs.repeat >= 2))]
    lines = rep.results_table(summary_table(runs))
    row = next(ln for ln in lines if ln.startswith("| 1 | 0 |"))
    assert row.count("n/a (n=2)") == 4
    assert "[" not in row
    other = next(ln for ln in lines if ln.startswith("| 3 | 0 |"))
    assert "n=4" in other and "[" in other


def test_sig_three_digits():
    assert [rep.sig(x) for x in (0.012345, 79.15, 1234.5, 9.996, 2.5e-8, math.nan)] == \
        ["0.0123", "79.2", "1230", "10.0", "2.50e-08", "n/a"]


# --------------------------------------------------------------------------- Bond scan


def bond_runs() -> pd.DataFrame:
    """V_in 1 and 5, 4 repeats; dry rows carry no Bond number. At Bond 10, V_in 5 the wet-minus-dry
    N_ej differences are -2, -4, -3, -5; at Bond 1 they alternate +1, -1 (no effect)."""
    rows = []
    dry_n = {1.0: [3, 4, 5, 6], 5.0: [10, 12, 11, 14]}
    shift = {1.0: {1.0: [1, -1, 1, -1], 5.0: [1, -1, 1, -1]}, 10.0: {1.0: [-1, -2, -1, -2], 5.0: [-2, -4, -3, -5]}}
    for v in (1.0, 5.0):
        for r in range(4):
            base = {"incident_velocity": v, "repeat": r, "e_r": 0.5, "v_ej_launch": 0.3, "energy_ratio": 2.0}
            rows.append({**base, "moisture": 0.0, rep.BOND_COLUMN: math.nan, "n_ej": dry_n[v][r]})
            for bond in (1.0, 10.0):
                rows.append({**base, "moisture": 0.03, rep.BOND_COLUMN: bond, "n_ej": dry_n[v][r] + shift[bond][v][r],
                             "e_r": 0.5 - 0.01 * bond * (r + 1) / 4})
    return pd.DataFrame(rows)


def test_bond_paired_difference_by_hand():
    diffs = rep.bond_differences(bond_runs())
    assert sorted(diffs.bond.unique()) == [1.0, 10.0]
    row = diffs[(diffs.bond == 10.0) & (diffs.incident_velocity == 5.0)].iloc[0]
    # d = -2, -4, -3, -5: mean -3.5, sd sqrt(5/3) = 1.29099, t(0.975, 3) = 3.182446, half = 3.182446 * 1.29099 / 2
    assert row.n_ej_mean == pytest.approx(-3.5)
    assert row.n_ej_low == pytest.approx(-3.5 - 2.054260, abs=1e-5)
    assert row.n_ej_high == pytest.approx(-3.5 + 2.054260, abs=1e-5)
    assert row.n_ej_n == 4
    assert row.energy_ratio_mean == pytest.approx(0.0)
    # e_r: -0.01 * 10 * (r + 1) / 4 for r = 0..3 = -0.025, -0.05, -0.075, -0.1 -> mean -0.0625
    assert row.e_r_mean == pytest.approx(-0.0625)


def test_bond_claims_and_sentences():
    per_bond = rep.bond_claims(bond_runs())
    verdicts = {b: dict(zip(t.id, t.verdict)) for b, t in per_bond.items()}
    assert verdicts[10.0]["n_ej_falls_with_w"] == REPRODUCED
    assert verdicts[1.0]["n_ej_falls_with_w"] == NOT_SHOWN  # +1, -1, +1, -1: undecided, not against
    assert "e_r_rises_with_v" not in verdicts[1.0]  # a dry claim: not judged per Bond number
    sentence = rep.bond_sentence("n_ej_falls_with_w", "N_ej falls",
                                 {b: verdicts[b]["n_ej_falls_with_w"] for b in per_bond})
    assert sentence == "`n_ej_falls_with_w` (N_ej falls): reproduced at Bond 10; not shown at 1."
    none = rep.bond_sentence("x", "s", {1.0: CONTRADICTED, 10.0: NOT_TESTABLE, 79.0: NOT_SHOWN})
    assert none == "`x` (s): no Bond number reproduces it (contradicted at 1; not shown at 79; not testable at 10)."
    older = rep.bond_sentence("x", "s", {1.0: NOT_REPRODUCED})  # a claims.csv of the two-way verdicts
    assert older == "`x` (s): no Bond number reproduces it (not reproduced at 1)."


def test_an_undecided_cell_says_what_would_decide_it():
    row = pd.Series({"measured": 0.1, "ci95_low": -0.1, "ci95_high": 0.3, "n": 70, "n_points": 10.0,
                     "verdict": NOT_SHOWN, "why": "", "min_detectable_effect": 0.28, "points_needed": 41.0})
    assert rep.claim_cell(row, "-").endswith("**not shown** (detectable 0.28, 41 points to decide)")
    assert "detectable" not in rep.claim_cell(row.drop(["min_detectable_effect", "points_needed"]), "-")
    assert "detectable" not in rep.claim_cell(pd.Series({**row.to_dict(), "verdict": REPRODUCED}), "-")
    assert rep.which_regime({"monolayer": NOT_SHOWN, "disks": CONTRADICTED}) == "neither"


# --------------------------------------------------------------------------- missing things, figures, the page


def test_missing_workspaces_give_lines_not_errors(tmp_path):
    out = tmp_path / "docs" / "reproduction.md"
    (tmp_path / "half").mkdir()  # a disks workspace that was started but never reported
    rep.write_report({"monolayer": tmp_path / "nowhere", "disks": tmp_path / "half",
                      "bond_scan": tmp_path / "nowhere2"}, out, generated="today")
    text = out.read_text()
    assert "monolayer: not run: `make sweep`" in text
    assert "bond_scan: not run: `campaign run sweeps/bond_scan.yaml -j 2`" in text
    assert "disks: no tables/summary.csv" in text and "`campaign report sweeps/dun2022_disks.yaml`" in text


def test_downscale_png(tmp_path):
    wide, narrow = tmp_path / "wide.png", tmp_path / "narrow.png"
    Image.new("RGBA", (1800, 600), (0, 0, 255, 128)).save(wide)
    Image.new("RGB", (400, 300), "white").save(narrow)
    size = rep.downscale_png(wide, tmp_path / "out" / "w.png")
    with Image.open(tmp_path / "out" / "w.png") as img:
        assert img.size == (900, 300)
    assert size == (tmp_path / "out" / "w.png").stat().st_size
    rep.downscale_png(narrow, tmp_path / "out" / "n.png")
    with Image.open(tmp_path / "out" / "n.png") as img:
        assert img.size == (400, 300)


def test_figure_budget_leaves_out_and_says_so(tmp_path):
    ws = {"monolayer": rep.load_workspace(rep.MONOLAYER, write_workspace(tmp_path / "m", campaign_runs()))}
    copies = rep.copy_figures(ws, tmp_path / "figs", budget=10)
    shown = [c for c in copies if c.key == "e_r"]
    assert shown[0].path is None and "budget" in shown[0].reason
    assert not list((tmp_path / "figs").glob("*.png"))


def test_whole_page_from_three_workspaces(tmp_path):
    mono = write_workspace(tmp_path / "mono", campaign_runs(1, -3.0), HISTORY)
    disks = write_workspace(tmp_path / "disks", campaign_runs(2, 0.0))
    bond = write_workspace(tmp_path / "bond", bond_runs(), png=False)
    out = tmp_path / "docs" / "reproduction.md"
    stale = tmp_path / "docs" / "figures" / "reproduction" / "disks_fig04_grains_speed.png"
    stale.parent.mkdir(parents=True)
    stale.write_bytes(b"old")
    rep.main(["--monolayer", str(mono), "--disks", str(disks), "--bond-scan", str(bond), "--out", str(out)])
    text = out.read_text()
    heads = ["# Reproduction", "## Cost", "## Key results", "## The paper's claims", "## Bond-number scan",
             "## Against experiments", "## Figures"]
    positions = [text.index(h) for h in heads]
    assert positions == sorted(positions)
    assert "](figures/reproduction/monolayer_fig08_restitution.png)" in text
    assert (out.parent / "figures" / "reproduction" / "disks_fig08_restitution.png").is_file()
    assert not stale.exists()
    assert "| n_ej_falls_with_w |" in text and "reproduced at Bond 10" in text
    assert "as tabulated in public splash-model code" in text  # the experiments' label column
    total = sum(p.stat().st_size for p in (out.parent / "figures" / "reproduction").glob("*.png"))
    assert total < rep.MAX_TOTAL_BYTES


def test_a_workspace_last_run_as_another_sweep_says_so(tmp_path):
    """The disks workspace holds the dry half (sweeps/dun2022_disks_dry.yaml): the page must say it."""
    root = tmp_path / "disks"
    root.mkdir()
    (root / "sweep.json").write_text(json.dumps({"name": "dun2022_disks_dry", "description": "the dry half"}))
    ws = rep.load_workspace(rep.DISKS, root)
    assert ws.ran_as == ("dun2022_disks_dry", "the dry half")
    (root / "sweep.json").write_text(json.dumps({"name": "dun2022_disks", "description": "all"}))
    assert rep.load_workspace(rep.DISKS, root).ran_as is None


def test_cohesion_variants_side_by_side_per_bond_and_without_one(tmp_path):
    scan = bond_runs()
    physical = scan[scan[rep.BOND_COLUMN].isna() | (scan[rep.BOND_COLUMN] == 10.0)].drop(columns=[rep.BOND_COLUMN])
    variants = [rep.Workspace(rep.variant_regime("inviscid", tmp_path), tmp_path, {"runs": scan}),
                rep.Workspace(rep.variant_regime("washino_paper", tmp_path), tmp_path, {"runs": physical}),
                rep.Workspace(rep.variant_regime("constant_ca", tmp_path / "none"), tmp_path / "none")]
    text = "\n".join(rep.variants_section(variants))
    header = next(line for line in text.splitlines() if line.startswith("| id |"))
    assert header.count("inviscid, Bond") == 2 and "washino_paper, physical surface tension" in header
    row = next(line for line in text.splitlines() if line.startswith("| n_ej_falls_with_w |"))
    assert row.count("**reproduced**") == 2 and row.count("**not shown**") == 1  # Bond 1 undecided
    assert "constant_ca: not run" in text and "sweeps/bond_scan_constant_ca.yaml" in text
    assert rep.variants_section([]) == []
