# The frozen shell measured: the dun2022 defaults with every frozen grain kept against the same impacts
# with the frozen grains beyond a 5 <d> shell left out (shortcuts.frozen_shell_diameters), paired on
# the dun2022 beds and impact points at V_in = 1, 5, 7 m/s, dry and at w = 0.03:
#   campaign converge sweeps/convergence_trim.yaml -j 2
# Frozen grains touch only mobile ones, so those beyond the shell touch nothing: the pairs should agree
# to the chaos of a granular impact (a changed summation order), and cost less.
extends: dun2022.yaml
name: convergence_trim
description: dun2022 defaults, every frozen grain kept against a 5 <d> frozen shell, paired

impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 3

liquid:
  moisture: [0, 0.03]

shortcuts:
  frozen_shell_diameters: null
  sleep_after_impact_s: null   # measured before grains slept: kept off so its runs stay the ones measured
  bury_sleepers_diameters: null   # it buries sleepers: none here
  wet_sleep_after_impact_s: null   # the wet beds' own look needs a look to refine
  wet_sleep_speed_m_s: null

convergence:
  faithful: all_kept
  rungs:
    - {name: all_kept}
    - {name: shell5, settings: {shortcuts.frozen_shell_diameters: 5}}
