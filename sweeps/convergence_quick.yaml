# The head of the convergence ladder at one point, in about a quarter of an hour on 2 cores: the
# dun2022 default rung against the stiffer, all-active rungs it was chosen against, on the same 5
# impact points of one soft-settled bed (dry, V_in = 5 m/s). It checks the defaults on a new machine
# or a new binary; the study that chose them is sweeps/convergence.yaml (hours).
#   campaign converge sweeps/convergence_quick.yaml -j 2
extends: convergence.yaml
name: convergence_quick
description: the dun2022 default rung against 5% and 10% overlap, paired on 5 dry impacts at 5 m/s

impact:
  incident_velocity_m_s: [5]
  repeats: 5

liquid:
  moisture: [0]

convergence:
  faithful: overlap05              # the faithful rung (70 GPa) costs ~25 min per impact: not in the quick check
  rungs:
    - {name: overlap05, settings: {numerics.max_overlap_fraction: 0.05}}
    - {name: overlap10, settings: {numerics.max_overlap_fraction: 0.1}}
    - name: fast
      settings:
        numerics.max_overlap_fraction: [0.2, 0.1]
        numerics.timestep_fraction: 0.2
        numerics.neighbor_skin_diameters: 1.0
        shortcuts.frozen_depth_diameters: 20
        shortcuts.frozen_distance_diameters: 25
        shortcuts.flight: closed_form
