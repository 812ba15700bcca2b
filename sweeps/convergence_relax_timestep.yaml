# Can a relaxation take a larger time step (bed.relax_timestep_fraction)? Every dun2022 preparation stage
# runs at dt = t_c/10. The whole preparation at t_c/5 was refused (sweeps/convergence_beds_points.yaml:
# e_r +21% on 35 points): the chaotic drop at the larger step makes other beds. A relaxation starts from
# a bed at rest, and its grains move by less than an overlap, so at t_c/5 it should rest in the same
# packing at half the steps. Rungs: the dun2022 default (the reference) and every relaxation (to the
# impact's stiffness, and the wetting) at t_c/5, on the same base beds (one drop per seed, shared) and the
# same impact points: V_in = 1..7 m/s, dry and w = 0.03, 10 points. Run in a copy of the dun2022
# workspace, so its beds and default impacts are reused:
#   cp -al runs/dun2022 runs/convergence_relax_timestep
#   campaign converge sweeps/convergence_relax_timestep.yaml --workspace runs/convergence_relax_timestep -j 2
extends: dun2022.yaml
name: convergence_relax_timestep
description: relaxations at dt = t_c/5, paired with the dun2022 relaxations at t_c/10 on the same drops

impact:
  incident_velocity_m_s: [1, 2, 3, 4, 5, 6, 7]
  repeats: 10

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: default
  rungs:
    - {name: default}
    - {name: relax_dt5, settings: {bed.relax_timestep_fraction: 0.2}}
