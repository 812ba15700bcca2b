# Whether taking the buried sleepers out of an impact (shortcuts.bury_sleepers_diameters) changes any
# splash number, paired with every sleeper kept: the same beds and impact points, the dun2022 settings
# otherwise. The sleepers it deletes are at least this many <d> below every grain that still moves, so
# nothing should change but the rounding of sums in another order; what it saves is LIGGGHTS' per-grain
# work on every step of the sleeping phase, which is most of a wet impact's second half.
extends: dun2022.yaml
name: convergence_bury
description: sleepers buried deep under the awake grains taken out of the impact, paired with all kept

impact:
  repeats: 4

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: default
  rungs:
    - {name: default}
    - {name: bury3, settings: {shortcuts.bury_sleepers_diameters: 3}}
