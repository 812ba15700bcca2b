# The wet ladder where the faithful rung cannot be afforded: at w = 0.03 a faithful impact (70 GPa,
# every grain active, dt = t_c/10) would cost about twice a dry one's 1192 CPU s, and its bed must be
# relaxed and wetted at 70 GPa. This runs the two stiffest affordable rungs, overlap05 (E at 5%
# overlap) and overlap10 (10%), both with every grain active at dt = t_c/10, and the dun2022 defaults,
# on the same wet bed (convergence_faithful's soft-settled packing, relaxed to each E and wetted) and
# the same 2 impact points at each of V_in = 1, 5 and 7 m/s:
#   campaign converge sweeps/convergence_wet.yaml -j 2
# If overlap10 agrees with overlap05 within their intervals, the wet ladder has converged before the
# faithful rung, as the dry one did (where overlap05 agreed with the faithful rung within every interval).
extends: convergence_faithful.yaml
name: convergence_wet
description: the wet (w = 0.03) ladder's two stiffest affordable rungs against the dun2022 defaults, 2 paired impacts at each of 1, 5 and 7 m/s

liquid:
  moisture: [0.03]

convergence:
  faithful: overlap05
  rungs:
    - {name: overlap05, settings: {numerics.max_overlap_fraction: 0.05}}
    - {name: overlap10, settings: {numerics.max_overlap_fraction: 0.1}}
    - name: default
      settings:
        numerics.max_overlap_fraction: 0.1
        numerics.timestep_fraction: 0.2
        numerics.neighbor_skin_diameters: 1.0
        shortcuts.frozen_depth_diameters: 20
        shortcuts.frozen_distance_diameters: 25
        shortcuts.frozen_shell_diameters: 5
        shortcuts.flight: closed_form
