# Whether a sleeper's spin matters: a grain that falls asleep (shortcuts.sleep_after_impact_s) is no longer
# integrated, so before shortcuts.sleepers_spin existed it kept the angular velocity it had, and its surface
# slid under every awake grain it touched for the rest of the impact. Four rungs on the same beds and impact
# points (dun2022 otherwise): every grain integrated to t_end (the faithful one), sleepers that keep their
# spin (every impact made before the setting), sleepers stopped (the default now), and those with later looks.
extends: dun2022.yaml
name: convergence_spin
description: sleepers' spin stopped or kept, paired with every grain integrated to t_end

impact:
  repeats: 4

liquid:
  moisture: [0, 0.03]

convergence:
  faithful: awake
  rungs:
    - name: awake
      settings: {shortcuts.sleep_after_impact_s: null, shortcuts.wet_sleep_after_impact_s: null,
                 shortcuts.wet_sleep_speed_m_s: null, shortcuts.bury_sleepers_diameters: null}
    - {name: spin_kept, settings: {shortcuts.sleepers_spin: kept}}
    - {name: spin_stopped}
    # the later looks, measured again with the spin stopped (they were not taken while sleepers spun)
    - {name: later_looks, settings: {shortcuts.sleep_again_every_s: 0.01}}
