# The disks' stiffness ladder under the paper's linear law (numerics.contact_law: linear_paper,
# k_n = E min(R_i,R_j)/(R_i+R_j) per metre of thickness through hooke/stiffness): the disks regime's
# scene (sweeps/dun2022_disks.yaml) at V_in = 1, 4, 7 m/s, dry and w = 0.03, on the same packing and the
# same seeded impact points at every rung:
#   campaign converge sweeps/convergence_disks.yaml -j 2
# Pairing: one bed, dropped and cooled at the softest rung (1e-4 of the paper's k_n: E 7e6 Pa, k_n 3.5e6
# N/m) and relaxed to each stiffer rung, and wetted from that. Each rung is compared with the next
# stiffer one; the reference is 1e-3 of the paper's k_n, run on every impact; 1e-2 (8-9.5x the
# softest rung's CPU per impact, measured) runs at 7 m/s only. The paper's own (k_n 3.5e10 N/m, dt ~1.6e-8 s at
# t_c/5, 10x shorter than 1e-2's: by that ratio ~8 and ~24 CPU minutes per dry and wet impact, not run)
# is out of this study's reach, so the ladder speaks only as far
# as its last two rungs agree within their paired intervals.
# Result and costs: docs/notebook/2026-12-24-disks-contact-law.md.
extends: dun2022_disks.yaml
name: convergence_disks
description: the disks' stiffness ladder of the paper's linear law (1e-4 and 1e-3 of its k_n), paired impacts

bed:
  count: 1                       # one packing (dun2022_disks' first); its seeded impact points are the pairs
  relax_velocity_m_s: null       # each rung says its own (the 1e-4 rung's dry bed is the dropped base bed)

numerics:
  reduced_youngs_modulus_pa: 7.0e6   # the softest rung's, so the sweep's own points are the 1e-4 rung's

impact:
  incident_velocity_m_s: [1, 4, 7]
  repeats: 2

liquid:
  moisture: [0, 0.03]

shortcuts:
  sleep_after_impact_s: null     # every grain integrated to t_end: the ladder reads no shortcut's error
  bury_sleepers_diameters: null   # it buries sleepers: none here

convergence:
  faithful: kn1e-3
  rungs:
    # a dry disk bed relaxed to a stiffer spring does not come below 1e-5 m/s in reasonable time: under the
    # drag a disk rolls down the surface's gentle slopes (no rolling resistance in 2D) at its terminal speed,
    # 8e-5 m/s after 0.04 s and rising (the first try, 80 CPU s). Its relaxation ends below 3e-4 m/s, the
    # wet beds' threshold (a disk that slow moves 0.06 <d> in an impact's 0.05 s); the 1e-4 rung's dry bed
    # is the dropped base bed, settled to 1e-5 m/s.
    - {name: kn1e-3, settings: {numerics.reduced_youngs_modulus_pa: 7.0e7, bed.relax_velocity_m_s: 3.0e-4}}
    - {name: kn1e-4, settings: {numerics.reduced_youngs_modulus_pa: 7.0e6}}
    # 1e-2 of the paper's k_n at 7 m/s only (the largest overlap; about 10x the 1e-4 rung's CPU per impact),
    # against 1e-3: run with --rungs kn1e-2
    - {name: kn1e-2, compare_to: kn1e-3,
       settings: {numerics.reduced_youngs_modulus_pa: 7.0e8, bed.relax_velocity_m_s: 3.0e-4,
                  impact.incident_velocity_m_s: 7}}
