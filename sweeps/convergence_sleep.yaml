# Grains at rest fall asleep once the splash is over (shortcuts.sleep_after_impact_s): is the splash
# the same? The same impacts (the dun2022 t_c/10 beds of sweeps/convergence_beds.yaml, the same impact
# points) with every grain integrated to t_end, and with the grains at rest frozen 5 or 10 ms after the
# impact (one look; docs/notebook/speed_against_error.md also gives the ladder of the earlier, repeated looks):
#   campaign converge sweeps/convergence_sleep.yaml --workspace runs/convergence_beds -j 2
# The workspace is that of convergence_beds.yaml, so its beds and its default impacts are reused.
extends: convergence_beds.yaml
name: convergence_sleep
description: sleeping grains at rest after the splash, paired with all grains integrated to t_end

impact:
  repeats: 10

convergence:
  faithful: awake
  rungs:
    - {name: awake, settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.1}}
    - name: sleep
      settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.1,
                 shortcuts.sleep_after_impact_s: [0.005, 0.01, 0.02]}
    # later looks (sleepers never wake): for a dry bed, which still rings at 10 ms
    - name: sleep_again
      settings: {bed.drop_time_factor: 2.0, bed.settle_timestep_fraction: 0.1,
                 shortcuts.sleep_after_impact_s: 0.01, shortcuts.sleep_again_every_s: [0.005, 0.01]}
