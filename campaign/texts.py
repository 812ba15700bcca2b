"""What the CLI prints about tables: the summary per case and the splash functions, as plain text."""

from __future__ import annotations

import pandas as pd

from analysis.tables import OBSERVABLES


def summary_text(summary: pd.DataFrame) -> str:
    """One line per case: V_in, w, every setting that differs, then each observable as mean ± std."""
    if summary.empty:
        return "(no finished impacts)"
    cols = ["incident_velocity", "moisture", "impacts"]
    extra = [c for c in summary.columns if "." in c]
    view = summary[cols + extra].copy()
    for obs in OBSERVABLES:
        if f"{obs}_mean" in summary:
            view[obs] = [f"{m:.3g} ± {s:.2g}" if pd.notna(s) else f"{m:.3g}"
                         for m, s in zip(summary[f"{obs}_mean"], summary[f"{obs}_std"])]
    return view.to_string(index=False)


def splash_functions_text(functions: pd.DataFrame) -> str:
    """One line per moisture level (and other setting): N_ej, e_r and ejection-speed laws."""
    lines = []
    extra = [c for c in functions.columns if "." in c]
    for _, f in functions.iterrows():
        setting = "".join(f", {c} = {f[c]}" for c in extra if pd.notna(f[c]))
        lines.append(
            f"  w = {f.moisture:g}{setting}: N_ej = {f.n_ej_slope_per_m_s:.3g}(±{f.n_ej_slope_se:.2g}) "
            f"(V_in - {f.threshold_velocity_m_s:.3g}(±{f.threshold_velocity_se_m_s:.2g}) m/s); "
            f"e_r = {f.e_r_intercept:.3g} + {f.e_r_slope_per_m_s:.3g} V_in; "
            f"V_ej log-normal median {f.get('lognormal_median_m_s', float('nan')):.3g} m/s, "
            f"sigma {f.get('lognormal_sigma', float('nan')):.3g}; "
            f"exponential mean {f.get('exponential_mean_m_s', float('nan')):.3g} m/s "
            f"({int(f.get('n_ejecta', 0))} ejecta)")
    return "\n".join(lines)


def plan_frame(plan, every: bool = False) -> pd.DataFrame:
    """`campaign plan`: one row per impact, its ids, then the settings that vary across the plan (every
    setting with `every`, what `--format csv` prints), from campaign/find.py's frame."""
    from .find import SHOWN_AS, settings_frame, varying

    frame = settings_frame(plan)
    ids = ["case_id", "incident_velocity", "moisture", "repeat", "bed_id", "run_id"]
    settings = [c for c in frame.columns if "." in c and c not in SHOWN_AS] if every else varying(frame)
    return frame[ids + settings]
