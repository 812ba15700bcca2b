# The base bed's own spring (bed.settle_characteristic_velocity_m_s): the loose packing dropped and
# cooled with the Hertz-equivalent hooke spring at 1 m/s, above every landing speed of the drop (a free
# fall from the loose packing's top: 0.69 m/s), instead of the impact's 7 m/s; the time step of the
# drop and the cooling grows by 7^(1/5) = 1.48x. The relaxation then brings the bed to the impact's
# spring. A new drop is a new packing of the same grains, so the impacts pair only by seed and point;
# the packing measures pair by seed. This study costs the bed chains of 2 seeds; whether the results
# moved is a whole campaign's question (studies.campaign_shift on `make sweep` against the campaign
# before):
#   campaign converge sweeps/convergence_settle.yaml --workspace runs/convergence_relax -j 2
# Result (2026-12-18, README "Base bed spring"): rejected. The base beds cost 108 and 98 CPU s against
# 120 and 125 (the drop is cheaper, the cooling waited longer), the dry relaxation of seed 1 70 s against
# 45, and the packing is denser (porosity -2.6% and -1.2%, coordination +0.9% and +0.7%).
extends: dun2022.yaml
name: convergence_settle
description: the base bed dropped with the impact's spring (7 m/s) or its own (1 m/s), 2 bed seeds
impact:
  incident_velocity_m_s: [5]
  repeats: 2
liquid:
  moisture: [0, 0.03]
convergence:
  faithful: spring7
  rungs:
    - {name: spring7, settings: {bed.settle_characteristic_velocity_m_s: null}}
    - {name: spring1, settings: {bed.settle_characteristic_velocity_m_s: 1.0}}
