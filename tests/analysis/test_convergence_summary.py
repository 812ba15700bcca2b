"""The headline table a README shows: its numbers are the study's, its marks follow the verdicts, and
the splice puts it between its markers and nowhere else."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis.convergence import convergence_table
from analysis.convergence_summary import headline_table, speedup_text
from scripts.splice_block import main as splice_main
from scripts.splice_block import splice


def _study(cut_cpu_s: float = 10.0):
    """Ten dry and ten wet pairs: 'cut' leaves e_r alone but for noise (within), N_ej by +30% dry only (biased),
    costs a tenth; dry tension is ~1e-9 N against ~1e-3 N wet; two wet pairs ran on another machine."""
    rng = np.random.default_rng(3)
    n = 20
    w = np.repeat([0.0, 0.03], 10)
    common = {"incident_velocity": [1, 5, 7, 1, 5, 7, 1, 5, 7, 1] * 2, "moisture": w,
              "pair_key": [f"k{i}" for i in range(n)], "point_key": [f"p{i % 4}" for i in range(n)]}
    e_r = rng.normal(0.5, 0.1, n)
    n_ej = rng.normal(20, 4, n)
    tension = np.where(w > 0, 1e-3, 1e-9) * rng.uniform(0.5, 1.5, n)
    ratio = np.where(w > 0, 5e4, 6.0) * rng.uniform(0.5, 1.5, n)  # P: heavy-tailed where grains come to rest
    ref = pd.DataFrame({**common, "rung": "faithful", "reference": "faithful", "e_r": e_r, "n_ej": n_ej,
                        "tension_near_crater_n": tension, "energy_ratio": ratio, "cpu_time_s": 100.0, "wall_time_s": 100.0,
                        "ran_on": "m1"})
    cut = pd.DataFrame({**common, "rung": "cut", "reference": "faithful",
                        "e_r": e_r + rng.normal(0, 0.01, n),
                        "n_ej": n_ej * np.where(w > 0, 1.0, 1.3) + rng.normal(0, 0.01, n),
                        "tension_near_crater_n": tension * 1.5, "energy_ratio": ratio, "cpu_time_s": cut_cpu_s, "wall_time_s": 10.0,
                        "ran_on": ["m1"] * 18 + ["m2"] * 2})
    return convergence_table(pd.concat([ref, cut], ignore_index=True),
                             observables=["e_r", "n_ej", "energy_ratio", "tension_near_crater_n"])


def _cells(md: str) -> dict[tuple[str, str], list[str]]:
    out = {}
    for line in md.splitlines():
        if line.startswith("| ") and not line.startswith("| w |"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            out[(cells[0], cells[1].split(" ")[0])] = cells
    return out


def test_the_headline_shows_the_studys_numbers_with_its_verdicts():
    table = _study()
    md = headline_table(table, ["faithful", "cut"])
    cells = _cells(md)
    assert set(cells) == {("0", "faithful"), ("0", "cut"), ("0.03", "faithful"), ("0.03", "cut"), ("pooled", "cut")}
    head = md.splitlines()[0]
    assert "| e_r | N_ej | V_ej launch |" in head and head.count("|") == 13
    dry = table.query("rung == 'cut' and group == 'w=0'").set_index("observable")
    e_r, n_ej = cells[("0", "cut")][4], cells[("0", "cut")][5]
    expected = f"{100 * dry.loc['e_r'].rel_diff:+.1f} ± {100 * dry.loc['e_r'].rel_half_width:.1f}%"
    assert e_r == "**" + expected.replace("-", "−") + "**"  # a true minus sign, as in the prose
    assert dry.loc["e_r"].verdict == "within"
    assert n_ej.startswith("+30.") and "**" not in n_ej and dry.loc["n_ej"].verdict == "biased"
    assert cells[("0.03", "cut")][5].startswith("**")  # wet N_ej unmoved: within
    assert cells[("0", "cut")][3] == "10x" and cells[("0.03", "cut")][3] == "10x"
    ref_dry = cells[("0", "faithful")]
    assert ref_dry[1] == "faithful (reference, n = 10 on 4 points)" and ref_dry[2] == "100"
    assert ref_dry[4] == f"{dry.loc['e_r'].reference_mean:.3g}"
    assert "8 of 10 pairs, 100 against 10 CPU s" in md  # the wet pairs that ran on one machine
    assert "within the criterion" in md and "10%" in md


@pytest.mark.parametrize("cut_cpu_s, shown", [(70.0, "1.4x"), (100 / 0.6, "0.60x"), (100 / 9.96, "10x"),
                                               (100 / 320.4, "320x"), (100 / 512.2, "512x")])
def test_a_speed_up_is_shown_honestly_below_ten_and_whole_from_ten(cut_cpu_s, shown):
    """A rung 1.43 times as fast is not "1x", nor is a slower one (0.6x): two significant figures below 10;
    from 10 on whole numbers, as the README's 320x and 512x."""
    cells = _cells(headline_table(_study(cut_cpu_s), ["faithful", "cut"]))
    assert cells[("0", "cut")][3] == shown and cells[("0.03", "cut")][3] == shown
    assert cells[("0", "faithful")][3] == "1"  # the reference itself


def test_speed_up_text():
    assert [speedup_text(x) for x in (1.43, 0.6, 1.0, 9.94, 9.96, 10.0, 10.4, 99.6, 410.0)] == \
        ["1.4x", "0.60x", "1.0x", "9.9x", "10x", "10x", "10x", "100x", "410x"]


def test_a_reference_mean_near_zero_is_not_turned_into_a_percentage():
    cells = _cells(headline_table(_study(), ["faithful", "cut"]))
    assert cells[("0", "faithful")][11] == "~0" and cells[("0", "cut")][11] == "(reference ~0)"
    assert cells[("0.03", "faithful")][11].endswith(" N")  # the wet tension is real
    assert cells[("0.03", "cut")][11].startswith("+50.0 ± ")
    # a wet P 1e4 times the dry one leaves the dry P a number: only a physical floor makes a mean ~0
    assert cells[("0", "faithful")][7] not in ("~0", "") and float(cells[("0", "faithful")][7]) > 1
    assert cells[("0", "cut")][7].startswith("**")


def test_fewer_pairs_than_the_group_say_how_many_and_below_three_no_interval():
    table = _study()
    sel = (table.rung == "cut") & (table.group == "w=0") & (table.observable == "e_r")
    table.loc[sel, "n_pairs"] = 2
    table.loc[sel, "rel_half_width"] = np.nan
    cells = _cells(headline_table(table, ["faithful", "cut"]))
    assert cells[("0", "cut")][4].endswith("% (n = 2, no interval)")
    assert "(n =" not in cells[("0", "cut")][5]


def test_one_moisture_gives_the_pooled_group_with_its_reference():
    table = _study()
    one = table[table.group.isin(["all", "V_in=1"])]
    cells = _cells(headline_table(one, ["faithful", "cut"]))
    assert set(cells) == {("pooled", "faithful"), ("pooled", "cut")}
    assert headline_table(pd.DataFrame(), ["faithful"]) == "(no pairs yet)\n"


def test_splice_replaces_only_between_the_markers():
    text = "intro\n<!-- begin t -->\nold\n<!-- end t -->\nafter\n"
    assert splice(text, "t", "new\n") == "intro\n<!-- begin t -->\nnew\n<!-- end t -->\nafter\n"
    with pytest.raises(ValueError, match="'<!-- begin u -->' must occur once, found 0"):
        splice(text, "u", "x")
    with pytest.raises(ValueError, match="found 2"):
        splice(text + "<!-- end t -->", "t", "x")
    with pytest.raises(ValueError, match="comes before"):
        splice("<!-- end t -->\n<!-- begin t -->\n", "t", "x")


def test_splice_command_leaves_the_file_alone_on_a_missing_marker(tmp_path, capsys):
    readme, block = tmp_path / "README.md", tmp_path / "b.md"
    readme.write_text("no markers\n")
    block.write_text("| a |\n")
    assert splice_main([str(readme), "t", str(block)]) == 1
    assert readme.read_text() == "no markers\n" and "begin t" in capsys.readouterr().err
    readme.write_text("<!-- begin t --><!-- end t -->")
    assert splice_main([str(readme), "t", str(block)]) == 0
    assert readme.read_text() == "<!-- begin t -->\n| a |\n<!-- end t -->"


def test_splice_command_with_wrong_arguments_says_how_to_call_it(capsys):
    assert splice_main(["README.md"]) == 2
    assert "usage: python scripts/splice_block.py TARGET NAME SOURCE" in capsys.readouterr().err
