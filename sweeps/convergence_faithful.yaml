# The faithful rung measured: the paper's E = 70 GPa (hard_particles yes), every grain active,
# dt = t_c/10, the flight integrated by LIGGGHTS, against the dun2022 defaults on the same impacts of
# one soft-settled bed (V_in = 1, 5 and 7 m/s, dry and w = 0.03, at the same 5 seeded impact points:
# the 5 impacts per point the issue asks for), all rungs in one invocation so their costs are a ratio
# taken at the same load. A dry faithful impact costs about 30-50 minutes of one core, so the 30
# faithful impacts are several sessions: the finished ones are kept in
# docs/results/convergence_faithful_runs.csv, and a later session (another machine) imports them and
# runs only the rest (campaign/archive.py), impact point by impact point (repeat 0 of every V_in and w
# first):
#   make faithful
# which is
#   campaign converge sweeps/convergence_faithful.yaml --rungs 'faithful,dun2022' \
#     --import docs/results/convergence_faithful_runs.csv -j 2
#   cp runs/convergence_faithful/tables/convergence_runs.csv docs/results/convergence_faithful_runs.csv
# More repeats keep the finished runs (a run's id leaves impact.repeats out). Pairs on one impact point
# share its surface: the tables also give the interval over points. The errors of the defaults at other
# points come from sweeps/convergence.yaml and convergence_quick.yaml. The wet faithful bed is the
# faithful dry bed wetted at 70 GPa.
extends: convergence.yaml
name: convergence_faithful
description: the faithful rung (70 GPa, all active, t_c/10) against the dun2022 defaults of 2026-12-16 (default) and of 2026-12-22 (dun2022) and them with every frozen grain kept (default_kept), 5 paired impacts at each of 1, 5 and 7 m/s, dry and at w = 0.03

impact:
  incident_velocity_m_s: [1, 5, 7]
  repeats: 5

liquid:
  moisture: [0, 0.03]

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
      like: default_kept
      settings:
        shortcuts.frozen_shell_diameters: 5
    # The dun2022 defaults of 2026-12-22: those of 2026-12-16 above, with the grains at rest asleep 10 ms
    # after the impact and the relaxation from the soft base bed at t_c/5 (the drop is shared by every
    # rung). Run against the faithful rung alone: make faithful
    - name: dun2022
      like: default
      settings:
        bed.relax_timestep_fraction: 0.2
        shortcuts.sleep_after_impact_s: 0.01
        shortcuts.sleep_speed_m_s: 1.0e-3
        # the sleepers of these runs kept their spin (they ran before shortcuts.sleepers_spin existed); the
        # archived runs (docs/results/convergence_faithful_runs.csv) are these
        shortcuts.sleepers_spin: kept
