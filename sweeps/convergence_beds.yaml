# Bed preparation measured: the dun2022 beds (a free drop of 2 free-fall times of the loose
# packing's top, every preparation stage at dt = t_c/10) against the same preparation at dt = t_c/5
# (dt5), on the same 5 bed seeds (the same loose packings) and, for the
# impacts, the same impact points:
#   campaign converge sweeps/convergence_beds.yaml -j 2
# tables/convergence_beds.md pairs the beds by seed and moisture: porosity, coordination number,
# surface roughness and depth, and the preparation's CPU time. The drop is chaotic, so two rungs'
# beds are different packings of the same grains; their impacts pair only by impact point, and their
# differences carry the point-to-point spread; sweeps/convergence_beds_points.yaml hits 35 points per
# preparation to tell. Result (2026-12-18): the packing measures agree within 0.3% (roughness 2.7%),
# the impacts do not (e_r +21%, P -24% on 35 points): dt5 is rejected, dun2022 stays at t_c/10.
extends: dun2022.yaml
name: convergence_beds
description: bed preparation (drop length, preparation time step) against the beds made before, paired by seed

impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 5

liquid:
  moisture: [0, 0.03]

# A shorter drop (bed.drop_time_factor 1) was tried here first and is not a cut: on bed seeds 0 and
# 1 it cost 192 and 276 CPU s against 144 and 160 (same load, 2026-12-18), because a grain still in
# the air when the cooling drag starts sinks at its terminal velocity (0.0195 m/s, constant for
# 150 ms of cooling: 133 and 205 cooling chunks of 1 ms against 31 and 42); the packings were the
# same (porosity 0.1732 / 0.1721 against 0.1731 / 0.1720, coordination 3.55 / 3.55 against 3.55 / 3.56).
convergence:
  faithful: drop2_dt10
  rungs:
    - {name: drop2_dt10, settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.1}}
    - {name: dt5, settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.2}}

# measured before grains slept (shortcuts.sleep_after_impact_s); kept off so its runs stay the ones measured
shortcuts:
  sleep_after_impact_s: null
  bury_sleepers_diameters: null   # it buries sleepers: none here
  wet_sleep_after_impact_s: null   # the wet beds' own look needs a look to refine
  wet_sleep_speed_m_s: null
