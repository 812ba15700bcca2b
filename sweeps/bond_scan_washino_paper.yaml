# The paper's bridge (its eq. 9 and Section 2.3): it forms on approach within the rupture distance S_c
# (washino; easo forms only after contact) and holds V = 0.4/3 pi (R1^3 + R2^3) whatever w
# (bridge_volume: paper), at the paper's surface tension (cohesion: physical). On bond_scan.yaml's first
# 5 impact points at V_in 1, 5, 7 m/s, so its dry impacts are the Bond scan's and every wet run pairs
# with its dry run on every axis. Sized to the CPU budget of issue 28.
extends: bond_scan.yaml
name: bond_scan_washino_paper
description: washino bridges of the paper's volume at the physical surface tension, V_in 1, 5, 7 m/s, w = 0 and 0.03

impact:
  repeats: 5

liquid:
  model: washino
  bridge_volume: paper
  cohesion: physical
  target_bond_number: null
# washino's pull jumps at contact (9.8 uN touching, 19.5 uN just apart for two mean grains): a contact
# whose separating load lies between the two oscillates across contact forever (+-3 nm, up to 1e-3 m/s)
# and loses its tangential spring at every opening, so about 1 contact in 5 holds no friction and tens
# to hundreds of grains keep creeping (docs/notebook/2026-12-24-washino.md). The bed's rest is judged by
# each grain's mean speed over a check (the oscillation moves nothing), at a rest speed the creep passes.
bed:
  wet_rest_measure: mean_speed
  wet_relax_velocity_m_s: 5.0e-3
