# How fast may a grain be and still fall asleep (shortcuts.sleep_speed_m_s), and how early may it
# (shortcuts.sleep_after_impact_s)? A grain slower than 1e-2 m/s cannot rise 1 <d> on its own (that
# needs sqrt(2 g <d>) = 0.07 m/s), so it can only be ejected by a later blow. The dun2022 beds and impact
# points at V_in = 1, 5, 7 m/s, dry and at w = 0.03, 10 points: every grain integrated to t_end (awake,
# the reference), the dun2022 default (one look 10 ms after the impact, 1e-3 m/s), one look at 10, 5 or
# 2.5 ms with 3e-3 or 1e-2 m/s, and a look at 5 ms with 1e-2 m/s repeated every 10 ms (for the dry bed,
# which still rings). Run in a copy of the dun2022 workspace, so its beds and default impacts are reused:
#   cp -al runs/dun2022 runs/convergence_sleep_speed
#   campaign converge sweeps/convergence_sleep_speed.yaml --workspace runs/convergence_sleep_speed -j 2
# Result (2026-12-18, docs/notebook/speed_against_error.md "Wet beds' own look"): on the wet bed a look at 5 ms below 3e-3 m/s costs
# 0.71x of the 10 ms look (3.51 against 4.91 CPU s per impact) with every splash number within its
# interval (e_r and N_ej identical in every pair, V_ej at launch in 27 of 30); dry beds ring, and every earlier or faster
# look moves their N_ej or V_ej by 1-4%. Taken for wet beds only (shortcuts.wet_sleep_after_impact_s,
# shortcuts.wet_sleep_speed_m_s in dun2022.yaml); this study's rungs set the shared fields, so its runs
# stay the ones measured.
extends: dun2022.yaml
name: convergence_sleep_speed
description: how fast and how early a grain may fall asleep, paired with every grain integrated to t_end

shortcuts:
  wet_sleep_after_impact_s: null
  wet_sleep_speed_m_s: null

impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 10

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: awake
  rungs:
    - {name: awake, settings: {shortcuts.sleep_after_impact_s: null, shortcuts.bury_sleepers_diameters: null}}
    - {name: default}
    - {name: s10_v3, settings: {shortcuts.sleep_speed_m_s: 0.003}}
    - {name: s10_v10, settings: {shortcuts.sleep_speed_m_s: 0.01}}
    - {name: s5_v3, settings: {shortcuts.sleep_after_impact_s: 0.005, shortcuts.sleep_speed_m_s: 0.003}}
    - {name: s5_v10, settings: {shortcuts.sleep_after_impact_s: 0.005, shortcuts.sleep_speed_m_s: 0.01}}
    - {name: s2_v10, settings: {shortcuts.sleep_after_impact_s: 0.0025, shortcuts.sleep_speed_m_s: 0.01}}
    - name: s5_v10_again
      settings: {shortcuts.sleep_after_impact_s: 0.005, shortcuts.sleep_speed_m_s: 0.01,
                 shortcuts.sleep_again_every_s: 0.01}
