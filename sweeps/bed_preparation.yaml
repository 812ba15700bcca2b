# Does a deposited bed (bed.preparation: deposit) give the splash of a dropped one? The two are
# different packings of the same seeded grains, so impacts pair by nothing but the impact point and
# only many beds and points decide: 10 bed seeds per method, dry, V_in = 1, 4, 7 m/s, 2 seeded impact
# points per bed (repeats 20 on 10 beds; repeat r is the same point on both methods). 120 impacts.
#   campaign run sweeps/bed_preparation.yaml -j 2
#   python -m studies.bed_preparation runs/bed_preparation
# The study compares the methods unpaired (means over beds and points, 95% intervals) and their beds'
# packing (tables/beds.csv). Result: docs/notebook/2026-12-24-bed-preparation.md.
extends: dun2022.yaml
name: bed_preparation
description: deposited against dropped beds, 10 seeds each, dry, V_in 1, 4, 7 m/s, 2 points per bed

bed:
  count: 10
  preparation: deposit

impact:
  incident_velocity_m_s: [1, 4, 7]
  repeats: 20

liquid:
  moisture: [0]

extra_cases:
  - {bed.preparation: drop, impact.incident_velocity_m_s: 1}
  - {bed.preparation: drop, impact.incident_velocity_m_s: 4}
  - {bed.preparation: drop, impact.incident_velocity_m_s: 7}
