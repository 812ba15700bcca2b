# Bed preparation measured: the dun2022 beds as they were made before (a free drop of 2 free-fall
# times of the loose packing's top, every preparation stage at dt = t_c/10) against a drop of 1
# free-fall time (drop1), a preparation at dt = t_c/5 (dt5) and both (cheap),
# on the same 5 bed seeds (the same loose packings) and, for the impacts, the same impact points:
#   campaign converge sweeps/convergence_beds.yaml -j 2
# tables/convergence_beds.md pairs the beds by seed and moisture: porosity, coordination number,
# surface roughness and depth, and the preparation's CPU time. The drop is chaotic, so two rungs'
# beds are different packings of the same grains; their impacts pair only by impact point, and their
# differences carry the bed-to-bed spread (runs/dun2022: s_bed about s_point for N_ej).
extends: dun2022.yaml
name: convergence_beds
description: bed preparation (drop length, preparation time step) against the beds made before, paired by seed

impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 5

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: drop2_dt10
  rungs:
    - {name: drop2_dt10, settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.1}}
    - {name: drop1, settings: {bed.drop_time_factor: 1.0, bed.settle_timestep_fraction: 0.1, impact.incident_velocity_m_s: [5]}}
    - {name: dt5, settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.2, impact.incident_velocity_m_s: [5]}}
    - {name: cheap, settings: {bed.drop_time_factor: 1.0, bed.settle_timestep_fraction: 0.2}}
