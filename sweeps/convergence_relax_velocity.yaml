# When is a relaxed bed at rest (bed.relax_velocity_m_s)? The dun2022 beds settle from the drop to the
# paper's 1e-5 m/s at a soft E, and are then relaxed twice more to the same 1e-5 m/s: brought to the
# impact's stiffness, and wetted. Each relaxation's last stretch is one or a few grains creeping at
# 1e-5 to 1e-3 m/s (on seed 0, a 0.17 mm grain rolls at 1.3e-3 m/s for 18 ms), slower than an impact
# puts grains to sleep (1e-3 m/s dry, 3e-3 m/s wet). Rungs: the dun2022 default (1e-5 m/s, the
# reference) and relaxations that end below 3e-4 and 1e-3 m/s, on the same base beds (one drop per
# seed, shared) and the same impact points: V_in = 1..7 m/s, dry and w = 0.03, 10 points (the 1e-3 m/s
# rung ran at V_in = 1, 5, 7 only: --rungs). Run in a copy of the dun2022 workspace, so its beds and
# default impacts are reused:
#   cp -al runs/dun2022 runs/convergence_relax_velocity
#   campaign converge sweeps/convergence_relax_velocity.yaml --workspace runs/convergence_relax_velocity -j 2
extends: dun2022.yaml
name: convergence_relax_velocity
description: when a relaxed bed is at rest, paired with beds relaxed to the paper's 1e-5 m/s

impact:
  incident_velocity_m_s: [1, 2, 3, 4, 5, 6, 7]
  repeats: 10

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: default
  rungs:
    - {name: default}
    - {name: relax3e-4, settings: {bed.relax_velocity_m_s: 3.0e-4}}
    - {name: relax1e-3, settings: {bed.relax_velocity_m_s: 1.0e-3}}
    # only the wetting relaxation ends at 3e-4 m/s: the dry beds and dry impacts are the default's
    - {name: wet_relax3e-4, settings: {bed.wet_relax_velocity_m_s: 3.0e-4}}
