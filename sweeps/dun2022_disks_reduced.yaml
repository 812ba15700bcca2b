# The disks regime (sweeps/dun2022_disks.yaml: the paper's linear law at 1e-3 of its k_n) on the matrix
# one session's CPU allowed: V_in 1, 4, 7 m/s, dry and w = 0.03, 2 seeded impact points on one bed, the
# impacts of the ladder's 1e-3 rung (sweeps/convergence_disks.yaml, the same ids). `campaign report`
# writes its tables/claims.csv; more impact points (impact.repeats) are what its verdicts need.
#   campaign run sweeps/dun2022_disks_reduced.yaml -j 2
extends: dun2022_disks.yaml
name: dun2022_disks_reduced
description: the disks regime (linear law, 1e-3 of the paper's k_n) on 12 impacts, V_in 1, 4, 7 m/s, w 0 and 0.03

bed:
  count: 1

impact:
  incident_velocity_m_s: [1, 4, 7]
  repeats: 2

liquid:
  moisture: [0, 0.03]
