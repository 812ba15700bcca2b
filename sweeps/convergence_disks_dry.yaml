# The disks' stiffness ladder on more impact points, dry: kn1e-2 against kn1e-3 at V_in = 1, 4, 7 m/s on
# 8 seeded impact points of the ladder's one bed (sweeps/convergence_disks.yaml: the same packing,
# relaxed to each rung; the first 2 points are that study's, the same ids), and kn1e-4 on the same points
# for the whole ladder. Dry only: a wet disk's e_r equals the dry one to 3 digits (a bridge is 1% of a
# disk's weight), so the pairs go to dry impacts.
#   campaign converge sweeps/convergence_disks_dry.yaml -j 2
# Sized by the spread of that study's pairs (docs/notebook/2026-12-24-disks-ladder.md): a 5% change of
# e_r needs about 30 points (a point spread of 9% of the mean); 8 are what this session's CPU allowed.
# Result: kn1e-2 against kn1e-3 e_r -0.2 +- 1.6%, N_ej +0.8 +- 5.0%, V_ej at launch -3.0 +- 7.3% (24 pairs
# on 8 points): the ladder has converged at 1e-3 for those three; the point spread of e_r turned out 3.1%.
extends: convergence_disks.yaml
name: convergence_disks_dry
description: the disks' stiffness ladder (1e-4, 1e-3, 1e-2 of the paper's k_n), dry, 8 impact points, V_in 1, 4, 7 m/s

impact:
  repeats: 8

liquid:
  moisture: [0]

convergence:
  faithful: kn1e-3
  rungs:
    - {name: kn1e-3, settings: {numerics.reduced_youngs_modulus_pa: 7.0e7, bed.relax_velocity_m_s: 3.0e-4}}
    - {name: kn1e-4, settings: {numerics.reduced_youngs_modulus_pa: 7.0e6}}
    - {name: kn1e-2, compare_to: kn1e-3,
       settings: {numerics.reduced_youngs_modulus_pa: 7.0e8, bed.relax_velocity_m_s: 3.0e-4}}
    # the disks regime's sleeping grains (sweeps/dun2022_disks.yaml: the look at 10 ms, below 1e-3 m/s) on
    # the same points at V_in 1 and 7 m/s: the campaign's own impacts (sweeps/dun2022_disks_reduced.yaml,
    # the same ids), their cost and effect against every grain integrated
    - {name: kn1e-3-sleep, like: kn1e-3, compare_to: kn1e-3,
       settings: {shortcuts.sleep_after_impact_s: 0.01, impact.incident_velocity_m_s: [1, 7]}}
