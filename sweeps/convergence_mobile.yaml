# The mobile stretch measured: how small the region of integrated grains can be. The dun2022 defaults
# (frozen below 20 <d> and beyond 25 <d> along x, a 5 <d> frozen shell) against every grain active at
# the same stiffness and time step, and against a narrower and a shallower mobile stretch, paired on
# the dun2022 beds and impact points at V_in = 1, 5, 7 m/s, dry and at w = 0.03:
#   campaign converge sweeps/convergence_mobile.yaml -j 2
# The reference is all_active: the defaults' numerics with nothing frozen, so each pair differs only in
# which grains are integrated.
extends: dun2022.yaml
name: convergence_mobile
description: the dun2022 defaults against every grain active and against narrower or shallower mobile stretches, paired

bed:                           # the beds as dun2022 made them when this study ran (2026-12-18)
  drop_time_factor: 2.0
  settle_timestep_fraction: 0.1

impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 3

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: all_active
  rungs:
    - name: all_active
      settings: {shortcuts.frozen_depth_diameters: null, shortcuts.frozen_distance_diameters: null, shortcuts.frozen_shell_diameters: null}
    - {name: default}
    - {name: distance15, settings: {shortcuts.frozen_distance_diameters: 15}}
    - {name: depth15, settings: {shortcuts.frozen_depth_diameters: 15}}
    - {name: both15, settings: {shortcuts.frozen_distance_diameters: 15, shortcuts.frozen_depth_diameters: 15}}

# measured before grains slept (shortcuts.sleep_after_impact_s); kept off so its runs stay the ones measured
shortcuts:
  sleep_after_impact_s: null
  bury_sleepers_diameters: null   # it buries sleepers: none here
  wet_sleep_after_impact_s: null   # the wet beds' own look needs a look to refine
  wet_sleep_speed_m_s: null
