# Does any cohesion strength reproduce what the physical one does not? The dun2022 monolayer (every
# setting not given here is sweeps/dun2022.yaml's) at V_in = 1, 5 and 7 m/s on dry and w = 0.03 beds,
# with the surface tension scaled so that a bridge at contact pulls target_bond_number grain weights:
# from the paper's 2D disks (~0.012) through 1 and 10 to the spheres' physical ~79. Every Bond number
# wets the same dry packings and hits the same impact points, so each is compared paired with the dry
# bed and with the others.
extends: dun2022.yaml
name: bond_scan
description: cohesion strength scan (Bond 0.012 to 79) at V_in 1, 5, 7 m/s, w = 0 and 0.03

impact:
  incident_velocity_m_s: [1, 5, 7]

liquid:
  moisture: [0, 0.03]
  cohesion: bond_number
  target_bond_number: [0.012, 0.1, 1, 10, 79]

# sleeping grains were measured at the paper's surface tension only; off for the scaled cohesion
shortcuts:
  sleep_after_impact_s: null
  bury_sleepers_diameters: null   # it buries sleepers: none here
  wet_sleep_after_impact_s: null   # the wet beds' own look needs a look to refine
  wet_sleep_speed_m_s: null
