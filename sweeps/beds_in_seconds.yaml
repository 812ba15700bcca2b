# Beds in seconds (issue 30): the base bed's cooling drag on the grains in contact or moving up only
# (bed.cooling_drag: in_contact_or_rising) and a drop of one free-fall time (bed.drop_time_factor: 1.0), against
# the dun2022 beds as they were (drag on every grain, a drop of two free-fall times), PAIRED by seed: bed
# r is the same seeded loose packing both ways and repeat r the same impact point, so packings and
# splash numbers are compared pair by pair. Dry, V_in 1, 4, 7 m/s, the 5 dun2022 bed seeds with 2 points
# each (repeats 10, as dun2022): the current side's beds and impacts have dun2022's ids, so a finished
# dun2022 workspace supplies them (copy or hard-link beds/<id> and impacts/<id>).
#   campaign run sweeps/beds_in_seconds.yaml -j 2
#   python -m studies.bed_cooling runs/beds_in_seconds
# Result: docs/notebook/2026-12-24-beds-in-seconds.md.
extends: dun2022.yaml
name: beds_in_seconds
description: in-contact cooling drag and a 1.0 free-fall drop against the current beds, paired by seed, dry, V_in 1, 4, 7 m/s

bed:
  cooling_drag: in_contact_or_rising
  drop_time_factor: 1.0

impact:
  incident_velocity_m_s: [1, 4, 7]

liquid:
  moisture: [0]

extra_cases:
  - {bed.cooling_drag: all, bed.drop_time_factor: 2.0, impact.incident_velocity_m_s: 1}
  - {bed.cooling_drag: all, bed.drop_time_factor: 2.0, impact.incident_velocity_m_s: 4}
  - {bed.cooling_drag: all, bed.drop_time_factor: 2.0, impact.incident_velocity_m_s: 7}
