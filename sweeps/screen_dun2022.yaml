# Which of the paper's unstated choices move its headline numbers (issue 31): a Morris screen of the
# continuous choices and a 2-level fractional factorial of the discrete ones, on the cheap rung of
# sweeps/dun2022.yaml (its numerics and shortcuts) with a smaller bed, few V_in and few points.
# `campaign screen sweeps/screen_dun2022.yaml -j 2` runs it; docs/guide/screen.md says what it writes.
#
# Choices the schema cannot express yet (not screened here):
# - a critical tangential dashpot (the paper's formulas): hooke allows gamma_t = gamma_n or none
#   (material.tangential_damping below) and k_t = k_n or 2/7 k_n (material.tangential_stiffness below).
# - when V_ej is read within one run (analysis.ejection_speed_definition: launch, all_left, t_end): an
#   analysis definition applied to the dumps, so two parameter sets differing in it are one run;
#   impact.t_end_s below is screened (0.05 s in the paper's method, 0.15 s in its captions).
# - the fraction of contacts that carry a bridge (only "one bridge per `coordination` contacts" and the
#   paper's fixed volume are expressible: liquid.bridge_volume below).
extends: dun2022.yaml
name: screen_dun2022
description: Morris + fractional-factorial screen of the paper's unstated choices on the cheap rung
grains:
  count: 1000                  # a fifth of the paper's bed: 40 <d> long, about 25 <d> deep
numerics:
  timestep_fraction: 0.1       # dun2022's 0.2 makes beds at e < 0.75 jitter (campaign/physics.py DAMPED_TIMESTEP_LIMIT):
                               # every set at 0.1, so the sets stay paired on one step rule
bed:
  relax_timestep_fraction: 0.1 # the same, for the beds relaxed to the impact's stiffness
  wet_rest_measure: mean_speed # washino's force jump traps contacts that never rest by speed (docs/guide/wet_rest.md):
  wet_relax_velocity_m_s: 5.0e-3   # every wet bed by mean speed at washino_paper's 5e-3 m/s, so the sets stay paired
  length_diameters: 40
  count: 1                     # one packing per parameter set: every set drops the same seeded grains
  settle_velocity_m_s: 1.0e-4  # looser than the paper's 1e-5 m/s, as sweeps/demo.yaml: a screen is coarse
impact:
  incident_velocity_m_s: [2, 5]   # two speeds: N_ej's slope against V_in
  repeats: 3                      # the same 3 seeded impact points in every parameter set
  target_window_diameters: 10
liquid:
  moisture: [0, 0.03]          # dry, and the paper's wettest
screen:
  trajectories: 2              # Morris r: 2 (k + 1) = 8 sets for the k = 3 ranges
  levels: 4                    # Morris p: steps of 2/3 of each range
  bootstrap: 200
  observables: [e_r, n_ej, v_ej]
  parameters:
    grains.diameter_mean_m:
      range: [1.5e-4, 3.5e-4]
      source: "the paper gives a distribution, not <d>; the span of sweeps/dun2022.yaml's truncated Gaussian (0.25 +- 2 x 0.05 mm)"
    material.restitution_coefficient:
      range: [0.5, 0.9]
      source: "the paper gives none; 0.9 is sweeps/dun2022.yaml's value, 0.5 the bottom of the paper's dry e_r band (a wide bracket)"
    liquid.min_separation_ratio:
      range: [1.001, 1.1]
      source: "LIGGGHTS' minSeparationDistanceRatio 1.01 (its examples, the schema default), a tenth and ten times the gap"
    liquid.bridge_volume:
      levels: [moisture, paper]
      source: "the paper's V = 0.4/3 pi (R1^3 + R2^3) (Section 2.3) against w's liquid shared among 4 bridges (the schema default)"
    liquid.model:
      levels: [easo, washino]
      source: "the two capillary laws LIGGGHTS 3.8.0 has (bridge on contact, or on approach within S_c)"
    material.tangential_stiffness:
      levels: [equal, two_sevenths]
      source: "the paper's k_t = k_n/(lambda nu) names an empirical lambda without a value; LIGGGHTS hooke's k_t = k_n against its ktToKnUser 2/7"
    material.tangential_damping:
      levels: [normal, "off"]
      source: "the paper's tangential dashpot is critical (its formulas), about 30 times hooke's gamma_t = gamma_n; hooke cannot be given a critical one, so hooke's own against none brackets it from below"
    impact.t_end_s:
      levels: [0.05, 0.15]
      source: "when V_ej and P are read: 0.05 s in the paper's method, 0.15 s in every figure caption"
    bed.wet_preparation:
      levels: [relax_dry, drop_wet]
      source: "the paper's 'stable under gravity and cohesive forces' read as the dry bed wetted, or as a wet drop"
  targets:
    - {name: dry_e_r, observable: e_r, moisture: 0, low: 0.5, high: 0.6, precision: 0.05}     # "0.5-0.6"
    - {name: dry_v_ej, observable: v_ej, moisture: 0, low: 0.3, high: 0.3, precision: 0.05}   # "about 0.3 m/s": one digit
    # The paper states no precision for the two below: N_ej grows with V_in (Fig. 10), counted in 1 grain
    # per m/s; "the total number decreases with the increasing surface moisture", counted in 10% of the dry N_ej.
    - {name: dry_n_ej_slope, observable: n_ej, statistic: slope, moisture: 0, low: 0, precision: 1.0}
    - {name: wet_n_ej_change, observable: n_ej, statistic: wet_change, moisture: 0.03, high: 0, precision: 0.1}
    # Its e_r change is "a slight decrease ... under the low moisture condition" (w = 0.01, not run here).
  # `campaign calibrate sweeps/screen_dun2022.yaml -j 2`: the two ranges expected to move the dry targets
  # (e sets the incident grain's rebound, <d> the Bond number and V_ej's scale (g<d>)^0.5), conditioned on
  # the targets above; every other setting at the base above (easo, the moisture mapping, hooke's own).
  calibrate:
    parameters: [grains.diameter_mean_m, material.restitution_coefficient]
    rounds: 2
    sets_per_round: 5
