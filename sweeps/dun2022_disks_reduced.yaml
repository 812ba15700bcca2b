# The disks regime (sweeps/dun2022_disks.yaml: the paper's linear law at 1e-4 of its k_n) on a matrix
# sized to one session's CPU: V_in 1, 3, 5, 7 m/s, dry and w = 0.03, 5 seeded impact points on one bed
# (the ladder's: sweeps/convergence_disks.yaml, whose 1e-4 rung impacts are these at V_in 1 and 7 m/s,
# points 0 and 1). `campaign report` writes its tables/claims.csv.
#   campaign run sweeps/dun2022_disks_reduced.yaml -j 2
extends: dun2022_disks.yaml
name: dun2022_disks_reduced
description: the disks regime (linear law, 1e-4 of the paper's k_n) on 40 impacts, V_in 1-7 m/s, w 0 and 0.03

bed:
  count: 1

impact:
  incident_velocity_m_s: [1, 3, 5, 7]
  repeats: 5

liquid:
  moisture: [0, 0.03]
