# Is the cheap bed the same packing? The first 3 bed seeds of sweeps/dun2022.yaml (every setting not
# given here is that file's) dropped and cooled at the impact's own E (3.7e7 Pa) instead of LIGGGHTS'
# softest 5e6 Pa followed by the x10 relaxation. tables/beds.csv of both workspaces holds porosity,
# coordination, surface roughness and depth per bed; the 5 m/s dry impacts of repeats 0-2 hit the same
# points as dun2022's, so they pair too (studies/bed_check.py compares them).
extends: dun2022.yaml
name: bed_check
description: dun2022 beds settled at the impact's E, against the soft settle and relaxation

bed:
  count: 5                       # as dun2022: the bed seeds and impact points are the same
  settle_youngs_modulus_pa: null

impact:
  incident_velocity_m_s: [5]
  repeats: 3

liquid:
  moisture: [0]

# measured before grains slept (shortcuts.sleep_after_impact_s); kept off so its runs stay the ones measured
shortcuts:
  sleep_after_impact_s: null
  bury_sleepers_diameters: null   # it buries sleepers: none here
