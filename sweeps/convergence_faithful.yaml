# The faithful rung measured: the paper's E = 70 GPa (hard_particles yes), every grain active,
# dt = t_c/10, the flight integrated by LIGGGHTS, against the dun2022 defaults on the same impacts of
# one soft-settled bed (dry, V_in = 5 m/s), all rungs in one invocation so their costs are a ratio
# taken at the same load. A faithful impact costs about half an hour of one core, so this runs
# 2 impact points (about 40 minutes on 2 cores):
#   campaign converge sweeps/convergence_faithful.yaml -j 2
# Two pairs give the speed-up as a measured ratio; they cannot give an error interval (n = 2 is shown
# as such). The errors of the defaults come from sweeps/convergence.yaml and convergence_quick.yaml.
extends: convergence.yaml
name: convergence_faithful
description: the faithful rung (70 GPa, all active, t_c/10) against the dun2022 defaults (default) and them with every frozen grain kept (default_kept), 2 paired dry impacts at 5 m/s

impact:
  incident_velocity_m_s: [5]
  repeats: 2

liquid:
  moisture: [0]

convergence:
  faithful: faithful
  rungs:
    - {name: faithful, settings: {numerics.stiffness_policy: paper}}
    - {name: overlap05, settings: {numerics.max_overlap_fraction: 0.05}}
    - name: default_kept
      settings:
        numerics.max_overlap_fraction: 0.1
        numerics.timestep_fraction: 0.2
        numerics.neighbor_skin_diameters: 1.0
        shortcuts.frozen_depth_diameters: 20
        shortcuts.frozen_distance_diameters: 25
        shortcuts.flight: closed_form
    - name: default
      settings:
        numerics.max_overlap_fraction: 0.1
        numerics.timestep_fraction: 0.2
        numerics.neighbor_skin_diameters: 1.0
        shortcuts.frozen_depth_diameters: 20
        shortcuts.frozen_distance_diameters: 25
        shortcuts.frozen_shell_diameters: 5
        shortcuts.flight: closed_form
