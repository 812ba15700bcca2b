# The reduced screen of sweeps/screen_dun2022.yaml that fits this machine: only the wet-only choices,
# which all relax one dry base bed (the same one in every parameter set), so no set drops a bed of its
# own. The full screen's dry drops at other <d> and e took 4-8 CPU-minutes each and one did not settle
# below 1e-4 m/s in 2 s (docs/notebook/2026-12-24-screen.md). What this one cannot say: anything about
# <d>, e or the wet drop (bed.wet_preparation), which shape the bed.
# `campaign screen sweeps/screen_dun2022_wet.yaml -j 2`.
extends: dun2022.yaml
name: screen_dun2022_wet
description: Morris + fractional-factorial screen of the wet-only unstated choices on the cheap rung
grains:
  count: 1000                  # as sweeps/screen_dun2022.yaml: a fifth of the paper's bed
bed:
  length_diameters: 40
  count: 1
  settle_velocity_m_s: 1.0e-4
impact:
  incident_velocity_m_s: [2, 5]
  repeats: 2
  target_window_diameters: 10
liquid:
  moisture: [0, 0.03]
screen:
  trajectories: 2              # Morris r: 2 (k + 1) = 4 sets for the one range
  levels: 4
  bootstrap: 200
  observables: [e_r, n_ej, v_ej]
  parameters:
    liquid.min_separation_ratio:
      range: [1.001, 1.1]
      source: "LIGGGHTS' minSeparationDistanceRatio 1.01 (its examples, the schema default), a tenth and ten times the gap"
    liquid.bridge_volume:
      levels: [moisture, paper]
      source: "the paper's V = 0.4/3 pi (R1^3 + R2^3) (Section 2.3) against w's liquid shared among 4 bridges (the schema default)"
    liquid.model:
      levels: [easo, washino]
      source: "the two capillary laws LIGGGHTS 3.8.0 has (bridge on contact, or on approach within S_c)"
  targets:
    - {name: dry_e_r, observable: e_r, moisture: 0, low: 0.5, high: 0.6, precision: 0.05}
    - {name: dry_v_ej, observable: v_ej, moisture: 0, low: 0.3, high: 0.3, precision: 0.05}
    - {name: dry_n_ej_slope, observable: n_ej, statistic: slope, moisture: 0, low: 0, precision: 1.0}
    - {name: wet_n_ej_change, observable: n_ej, statistic: wet_change, moisture: 0.03, high: 0, precision: 0.1}
