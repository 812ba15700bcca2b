# The disks regime as it was first run: Dun et al.'s PFC 2D disks of unit thickness (the 280 impacts of
# sweeps/dun2022.yaml as LIGGGHTS `dimension 2` disks) under LIGGGHTS' `hooke` at the paper's E = 70 GPa.
# That is the paper's E, not its stiffness: `hooke` derives its spring from the pair's mass at the
# characteristic velocity, and a disk weighs 6000x a sphere, so the mean pair gets k_n = 2.0e6 N/m
# (5.8e-5 of the paper's linear k_n = E min/sum = 3.5e10 N/m) and two mean disks at 7 m/s overlap
# 0.158 <d> (`campaign run sweeps/dun2022_disks_hooke.yaml --dry-run`). Kept so the runs made under that
# name (the same ids as the first sweeps/dun2022_disks.yaml) stay reachable; the disks regime is now
# sweeps/dun2022_disks.yaml, under the paper's linear law.
extends: dun2022.yaml
name: dun2022_disks_hooke
description: the paper's 280-impact campaign as 2D disks under LIGGGHTS hooke at E = 70 GPa (k_n 2.0e6 N/m, 5.8e-5 of the paper's)

bed:
  # settled directly at the impact's spring (no soft settle)
  settle_youngs_modulus_pa: null

numerics:
  stiffness_policy: paper

shortcuts:
  geometry: disks
  sleep_after_impact_s: null   # sleeping grains were measured on the monolayer only
  bury_sleepers_diameters: null   # it buries sleepers: none here
  wet_sleep_after_impact_s: null
  wet_sleep_speed_m_s: null
