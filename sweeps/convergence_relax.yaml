# The drag that relaxes a settled bed to the impact's stiffness and, wetted, under cohesion
# (bed.relax_cooling_time_s), measured on the dun2022 beds and impacts:
#   campaign converge sweeps/convergence_relax.yaml -j 2
# Each relaxation starts from the same soft-settled base bed (one drop per seed, shared by every rung),
# so the rungs' beds are the same packing, relaxed under a weaker or a stronger drag; the impacts pair
# by bed seed and impact point. A strong drag (0.5 ms) sheds the energy of the changed overlaps fast,
# but a grain that has lost its support then sinks at its terminal velocity g*tau (1.3e-3 m/s for a
# small grain: 40 ms of cooling on one bed, for one grain); a weak one lets it land sooner and
# lets the rest ring longer.
# Result (2026-12-18, README "Relaxation drag"): not cheaper, rejected. CPU s per bed chain (5 seeds):
# dry 198 / 237 / 193, wet (w = 0.03) 225 / 275 / 264 at 0.5 / 1 / 2 ms; the packings and the impacts
# stay the same. The study was stopped after 45 of its 120 new impacts, once the bed costs were in.
extends: dun2022.yaml
name: convergence_relax
description: the bed relaxation drag (0.5, 1 and 2 ms) on the dun2022 beds, paired by seed and impact point
impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 10
liquid:
  moisture: [0, 0.03]
# the beds of the dun2022 defaults of the day: the base beds dropped with the impact's spring
bed:
  settle_characteristic_velocity_m_s: null
convergence:
  faithful: relax0.5ms
  rungs:
    - {name: relax0.5ms, settings: {bed.relax_cooling_time_s: 5.0e-4}}
    - {name: relax1ms, settings: {bed.relax_cooling_time_s: 1.0e-3}}
    - {name: relax2ms, settings: {bed.relax_cooling_time_s: 2.0e-3}}
