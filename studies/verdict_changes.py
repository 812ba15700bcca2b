"""What became of the two-way scorecard's "not reproduced" rows, for docs/reproduction.md.

Until 2026-12-22 a claim whose interval merely held zero was "not reproduced", and several statements were
read by a test that did not fit their data (raw P differences, a count for a fraction, a depth that was 0
where no crater passed a threshold). A reader of the older page, or of a paper that cited it, needs to see
for each such row what the verdict is now and why, not only the new table. The older verdicts are kept as
data (docs/results/claims_two_way_2026-12-16.csv, taken from the page generated that day) and every
sentence here is generated from them and the current claims tables: nothing is typed.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from analysis.claims import CONTRADICTED, NOT_REPRODUCED, NOT_SHOWN, NOT_TESTABLE, REPRODUCED

ROOT = Path(__file__).resolve().parent.parent
TWO_WAY = ROOT / "docs" / "results" / "claims_two_way_2026-12-16.csv"
"""The verdicts of the two-way scorecard (docs/reproduction.md of 2026-12-16), one row per claim id."""

OTHER_READINGS = {
    "pulled_back_by_bridges": ("returned_fraction_rises_with_w", "rose_pulled_back_fraction_rises_with_w"),
    "crater_depth_rises_with_w": ("crater_depth_given_rises_with_w", "largest_fall_rises_with_w"),
    "p_low_v_rises_with_w": ("e_end_low_v_falls_with_w_log", "e_end_low_v_falls_with_w_sign"),
    "p_high_v_falls_with_w": ("e_end_high_v_rises_with_w_log", "e_end_high_v_rises_with_w_sign"),
}
"""Rows that read the same sentence another way, beyond those whose id extends the old one
(p_low_v_rises_with_w_log, spread_cv_... are found by their ids)."""


def read_two_way(path: Path = TWO_WAY) -> pd.DataFrame | None:
    """The older verdicts, or None where the file is absent (a page generated elsewhere)."""
    return pd.read_csv(path, dtype=str, keep_default_na=False) if Path(path).is_file() else None


def other_readings(cid: str, ids: list[str]) -> list[str]:
    """The ids of the current rows that re-read claim `cid`: extensions of its id, then the named ones."""
    spread = cid.replace("spread_falls_with_v_", "spread_cv_falls_with_v_") if cid.startswith("spread_") else None
    found = [i for i in ids if i != cid and (i.startswith(cid + "_") or i == spread)]
    return found + [i for i in OTHER_READINGS.get(cid, ()) if i in ids and i not in found]


def why(old: pd.Series, new: pd.Series | None, regime: str) -> str:
    """One generated sentence: the new verdict's reason, read from the row's interval and columns."""
    if new is None:
        return "no such row in this regime's claims table"
    changed = f"the test is now '{new.test}' (was '{old.test}'); " if str(new.test) != str(old.test) else ""
    verdict = str(new.verdict)
    if verdict == NOT_SHOWN:
        need = new.get("points_needed")
        tail = f"; about {int(float(need))} impact points would decide it" if pd.notna(need) and need != "" else ""
        mde = new.get("min_detectable_effect")
        detect = f", the smallest effect detectable at this n is {float(mde):.3g}" if pd.notna(mde) and mde != "" else ""
        return (f"{changed}its interval [{float(new.ci95_low):.3g}, {float(new.ci95_high):.3g}] neither lies within "
                f"nor excludes the paper's {new.paper}: undecided at n={new.n}{detect}{tail}")
    if verdict == CONTRADICTED:
        return f"{changed}its interval [{float(new.ci95_low):.3g}, {float(new.ci95_high):.3g}] excludes the paper's " \
               f"{new.paper}"
    if verdict == REPRODUCED:
        return f"{changed}its interval [{float(new.ci95_low):.3g}, {float(new.ci95_high):.3g}] lies where the paper says"
    if verdict == NOT_TESTABLE:
        return f"{changed}not testable here: {new.get('why', '')}"
    return f"{changed}verdict {verdict}"


def changes_table(two_way: pd.DataFrame, claims: dict[str, pd.DataFrame | None]) -> list[list[str]]:
    """One row per (claim, regime) that was "not reproduced": old verdict, new verdict, why, and the
    verdicts of the rows that re-read the same sentence."""
    rows = []
    for _, old in two_way.iterrows():
        for regime, table in claims.items():
            if table is None or old.get(f"{regime}_verdict") != NOT_REPRODUCED:
                continue
            by_id = {str(r.id): r for _, r in table.iterrows()}
            new = by_id.get(old.id)
            others = ", ".join(f"{i}: {by_id[i].verdict}" for i in other_readings(old.id, list(by_id)))
            rows.append([old.id, regime, NOT_REPRODUCED, "absent" if new is None else str(new.verdict),
                         why(old, new, regime), others or "none"])
    return rows


SAME_CAMPAIGN = ("monolayer",)
"""The regimes whose campaign is the one the two-way scorecard judged. The disks of 2026-12-16 ran
LIGGGHTS' hooke at 70 GPa (k_n 2.0e6 N/m); the disks regime now runs the paper's linear law, so its
cells would compare two campaigns, not two readings of one."""


def changes_section(claims: dict[str, pd.DataFrame | None], md_table, two_way: pd.DataFrame | None = None,
                    same_campaign: tuple[str, ...] = SAME_CAMPAIGN) -> list[str]:
    """The section of the page (`md_table`: the page's table renderer); a line saying why it is empty
    where the older verdicts or tables lack, and which regimes are left out because they changed."""
    two_way = read_two_way() if two_way is None else two_way
    lines = ["## What became of the two-way \"not reproduced\"", ""]
    if two_way is None:
        return lines + [f"The older verdicts ({TWO_WAY.relative_to(ROOT)}) are not in this checkout.", ""]
    left_out = [k for k in claims if k not in same_campaign]
    if left_out:
        lines += [f"Left out: {', '.join(left_out)} (its campaign is not the one judged on 2026-12-16; the disks "
                  "then ran LIGGGHTS' hooke at 70 GPa, now the paper's linear law).", ""]
    rows = changes_table(two_way, {k: v for k, v in claims.items() if k in same_campaign})
    if not rows:
        return lines + ["No regime here has a claims table with a row that the two-way scorecard called "
                        "not reproduced.", ""]
    tally = pd.Series([r[3] for r in rows]).value_counts()
    lines += [f"The scorecard of 2026-12-16 had two verdicts, so an interval that only held zero read "
              f"\"not reproduced\". Of its {len(rows)} such cells (claim and regime), now: "
              + ", ".join(f"{v} {n}" for v, n in tally.items()) + ". Each row: the current verdict of the same "
              "claim id, why (from its interval and the columns of claims.csv), and the verdicts of the rows "
              "that read the same sentence another way.", ""]
    return lines + md_table(["id", "regime", "2026-12-16", "now", "why", "other readings"], rows) + [""]


def counts_block(claims: dict[str, pd.DataFrame | None]) -> str:
    """The scorecard counts of docs/guide/reproduction.md: a generated block (`make reproduction` splices
    it), one line per regime, from the same claims tables as the page."""
    order = (REPRODUCED, CONTRADICTED, NOT_SHOWN, NOT_TESTABLE)
    lines = []
    for regime, table in claims.items():
        if table is None:
            lines.append(f"- {regime}: no claims table (campaign not run here)")
            continue
        counts = table.verdict.value_counts()
        lines.append(f"- {regime}: " + ", ".join(f"{int(counts.get(v, 0))} {v}" for v in order)
                     + f" of {len(table)} rows")
    return "\n".join(lines) + "\n"
