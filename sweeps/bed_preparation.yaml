# Does a deposited bed (bed.preparation: deposit) give the splash of a dropped one? The two are
# different packings of the same seeded grains, so impacts pair by nothing but the impact point and
# only many beds and points decide: 10 bed seeds per method, dry, V_in = 1, 4, 7 m/s, one seeded impact
# point per bed (repeats 10 on 10 beds; repeat r is the same point on both methods and every V_in): 60
# impacts. Sized by its CPU: a bed chain (base bed and its relaxation to the impact's E) cost 181 CPU s
# dropped and 220 deposited (4 chains each, docs/notebook/2026-12-24-bed-preparation.md), an impact
# about 5; repeats: 20 adds more points per bed and keeps the finished impacts. Run so far on
# bed.count 4 with repeats 20 (the notebook says why and what it found).
#   campaign run sweeps/bed_preparation.yaml -j 2
#   python -m studies.bed_preparation runs/bed_preparation
# The study compares the methods unpaired (means over beds and points, 95% intervals) and their beds'
# packing (tables/beds.csv). Result: docs/notebook/2026-12-24-bed-preparation.md.
extends: dun2022.yaml
name: bed_preparation
description: deposited against dropped beds, 10 seeds each, dry, V_in 1, 4, 7 m/s, one point per bed

bed:
  count: 10
  preparation: deposit

impact:
  incident_velocity_m_s: [1, 4, 7]
  repeats: 10

liquid:
  moisture: [0]

extra_cases:
  - {bed.preparation: drop, impact.incident_velocity_m_s: 1}
  - {bed.preparation: drop, impact.incident_velocity_m_s: 4}
  - {bed.preparation: drop, impact.incident_velocity_m_s: 7}
