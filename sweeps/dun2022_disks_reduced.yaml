# The disks regime (sweeps/dun2022_disks.yaml: the paper's linear law at 1e-3 of its k_n, sleeping grains)
# on the matrix one session's CPU allowed: V_in 1, 3, 5, 7 m/s, dry and w = 0.03, 8 seeded impact points
# on the disks' one bed (the ladder's: sweeps/convergence_disks_dry.yaml runs the same points every grain
# integrated, which measures the sleeping grains' effect on disks at V_in 1 and 7 m/s). `campaign report`
# writes its tables/claims.csv; more impact points, on more beds, are what its undecided verdicts need
# (each row's points_needed).
#   campaign run sweeps/dun2022_disks_reduced.yaml -j 2
extends: dun2022_disks.yaml
name: dun2022_disks_reduced
description: the disks regime (linear law, 1e-3 of the paper's k_n) on 64 impacts, V_in 1, 3, 5, 7 m/s, w 0 and 0.03, 8 points

bed:
  count: 1

impact:
  incident_velocity_m_s: [1, 3, 5, 7]
  repeats: 8

liquid:
  moisture: [0, 0.03]
