"""studies/bed_cooling.py pairs each seed's (and impact point's) new bed with the current one."""

from __future__ import annotations

import pandas as pd

from studies.bed_cooling import _paired, splash_table


def _runs(shift: float) -> pd.DataFrame:
    """Ten impact pairs at one V_in: the new beds' e_r is the current one's plus `shift`, with noise."""
    noise = [0.01, -0.02, 0.015, -0.01, 0.0, 0.02, -0.015, 0.005, -0.005, 0.01]
    rows = []
    for r, n in enumerate(noise):
        base = 0.5 + 0.1 * (r % 3)
        rows.append({"method": "all/2", "incident_velocity": 4.0, "repeat": r, "e_r": base})
        rows.append({"method": "in_contact_or_rising/1", "incident_velocity": 4.0, "repeat": r, "e_r": base + shift + n})
    return pd.DataFrame(rows)


def test_a_shift_is_found_by_pairs_and_none_is_not():
    ref, new, diff = _paired(_runs(0.1), ["incident_velocity", "repeat"], "e_r", "in_contact_or_rising/1", "all/2")
    assert diff.n == 10 and diff.low > 0.05 and abs(new.value - ref.value - diff.value) < 1e-12
    _, _, none = _paired(_runs(0.0), ["incident_velocity", "repeat"], "e_r", "in_contact_or_rising/1", "all/2")
    assert none.low < 0 < none.high


def test_the_table_says_whether_the_interval_excludes_zero():
    shifted = [line for line in splash_table(_runs(0.1).assign(n_ej=1.0, v_ej=1.0, crater_area_m2=1.0,
                                                                crater_excavated_area_m2=1.0), "all/2").splitlines()
               if "| e_r | 4.0 |" in line]
    same = [line for line in splash_table(_runs(0.0).assign(n_ej=1.0, v_ej=1.0, crater_area_m2=1.0,
                                                             crater_excavated_area_m2=1.0), "all/2").splitlines()
            if "| e_r | 4.0 |" in line]
    assert shifted[0].endswith("| yes |") and same[0].endswith("| no |")
