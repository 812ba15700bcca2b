# Whether holding the grains at rest still during the base bed's cooling (bed.cooling_sleep_speed_m_s) changes
# the beds or the splash: the same drops (a base bed's drop is the same run with or without it), then the
# cooling with sleepers, every grain woken and cooled again, the relaxation to the impact's E and the wetting as
# before; paired impacts on the same impact points, the dun2022 settings otherwise.
extends: dun2022.yaml
name: convergence_bed_sleep
description: sleepers in the base bed's cooling, paired with every grain integrated throughout

impact:
  repeats: 4

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: default
  rungs:
    - {name: default}
    - {name: bed_sleep, settings: {bed.cooling_sleep_speed_m_s: 1.0e-4}}
