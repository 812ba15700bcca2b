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
# Measured (docs/notebook/2026-12-24-cohesion-variants.md): its wet beds did not come to rest below
# bed.wet_relax_velocity_m_s (3e-4 m/s) within 0.078 s of relaxation (vmax 2.6-3.0e-3 m/s, 170 CPU s
# per bed), where the Bond scan's easo wet beds rest in 3.4 CPU s: run it with a CPU budget
# for wet beds of up to 2 s of relaxation each, or raise wet_relax_velocity_m_s and measure what it moves.
