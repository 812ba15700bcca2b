"""What became of the two-way "not reproduced" rows (studies/verdict_changes.py), on constructed tables."""

import pandas as pd

from analysis.claims import CONTRADICTED, NOT_REPRODUCED, NOT_SHOWN, REPRODUCED
from studies import verdict_changes as vc
from studies.reproduction import md_table

TWO_WAY = pd.DataFrame([
    {"id": "a_rises", "test": "paired difference", "monolayer_verdict": NOT_REPRODUCED, "disks_verdict": REPRODUCED},
    {"id": "b_flat", "test": "fitted change", "monolayer_verdict": NOT_REPRODUCED, "disks_verdict": NOT_REPRODUCED},
    {"id": "spread_falls_with_v_x", "test": "sd slope", "monolayer_verdict": NOT_REPRODUCED, "disks_verdict": ""},
])


def claims(rows):
    base = {"paper": "> 0", "n": 10, "points_needed": "", "min_detectable_effect": "", "why": ""}
    return pd.DataFrame([{**base, **r} for r in rows])


MONO = claims([
    {"id": "a_rises", "test": "paired difference", "verdict": NOT_SHOWN, "ci95_low": -1.0, "ci95_high": 2.0,
     "points_needed": 84, "min_detectable_effect": 1.2},
    {"id": "a_rises_log", "test": "log ratio", "verdict": REPRODUCED, "ci95_low": 0.1, "ci95_high": 0.3},
    {"id": "b_flat", "test": "fitted change, margin", "verdict": CONTRADICTED, "ci95_low": 0.5, "ci95_high": 0.7},
    {"id": "spread_falls_with_v_x", "test": "sd slope", "verdict": NOT_SHOWN, "ci95_low": -1, "ci95_high": 1},
    {"id": "spread_cv_falls_with_v_x", "test": "cv slope", "verdict": REPRODUCED, "ci95_low": -2, "ci95_high": -1},
])
DISKS = claims([{"id": "b_flat", "test": "fitted change", "verdict": REPRODUCED, "ci95_low": 0.0, "ci95_high": 0.1}])


def test_each_not_reproduced_cell_gets_its_new_verdict_and_reason():
    rows = vc.changes_table(TWO_WAY, {"monolayer": MONO, "disks": DISKS})
    by = {(r[0], r[1]): r for r in rows}
    assert set(by) == {("a_rises", "monolayer"), ("b_flat", "monolayer"), ("b_flat", "disks"),
                       ("spread_falls_with_v_x", "monolayer")}  # a_rises on disks was reproduced: not listed
    undecided = by[("a_rises", "monolayer")]
    assert undecided[3] == NOT_SHOWN and "undecided at n=10" in undecided[4] and "84 impact points" in undecided[4]
    assert undecided[5] == f"a_rises_log: {REPRODUCED}"
    against = by[("b_flat", "monolayer")]
    assert against[3] == CONTRADICTED and "excludes" in against[4] and "the test is now" in against[4]
    assert by[("b_flat", "disks")][3] == REPRODUCED and "the test is now" not in by[("b_flat", "disks")][4]
    assert by[("spread_falls_with_v_x", "monolayer")][5] == f"spread_cv_falls_with_v_x: {REPRODUCED}"


def test_a_missing_regime_or_row_is_said_not_hidden():
    rows = vc.changes_table(TWO_WAY, {"monolayer": claims([]).reindex(columns=list(MONO)), "disks": None})
    assert {r[3] for r in rows} == {"absent"}
    text = "\n".join(vc.changes_section({"monolayer": MONO, "disks": DISKS}, md_table, TWO_WAY,
                                         same_campaign=("monolayer", "disks")))
    assert "Of its 4 such cells" in text and "| a_rises | monolayer |" in text
    mono_only = "\n".join(vc.changes_section({"monolayer": MONO, "disks": DISKS}, md_table, TWO_WAY))
    assert "Of its 3 such cells" in mono_only and "Left out: disks" in mono_only


def test_the_committed_two_way_verdicts_are_read():
    two_way = vc.read_two_way()
    assert two_way is not None and len(two_way) == 29
    assert (two_way.monolayer_verdict == NOT_REPRODUCED).sum() == 22


def test_counts_block_counts_every_verdict():
    block = vc.counts_block({"monolayer": MONO, "disks": None})
    assert block.splitlines()[0] == "- monolayer: 2 reproduced, 1 contradicted, 2 not shown, 0 not testable here of 5 rows"
    assert "disks: no claims table" in block
