# The paper's own regime: Dun et al. ran PFC 2D, whose grains are disks of unit thickness. The same
# 280-impact campaign as sweeps/dun2022.yaml (every setting not given here is that file's), as
# LIGGGHTS `dimension 2` disks: masses, energies and forces per metre of thickness. With disk masses
# (1.30e-4 kg for a 0.25 mm grain, 6000x a sphere's) the paper's E = 70 GPa is soft enough: two mean
# disks at 7 m/s overlap about 16% of <d>, so the physical E is run, and a liquid bridge is about 1%
# of a disk's weight (Bond number ~0.012, recorded in each statepoint) instead of ~79 for spheres.
extends: dun2022.yaml
name: dun2022_disks
description: the paper's 280-impact campaign as 2D disks of unit thickness at the paper's E = 70 GPa

bed:
  # settled directly at the paper's E (no soft settle): a disk bed at 70 GPa has a time step no shorter
  # than the monolayer's soft beds. (Relaxed beds once lost atoms and wet ones never settled: in 2D,
  # write_data/read_data multiplied every disk's mass by 3/(4r); templates/bed.in.j2 now resets it.)
  settle_youngs_modulus_pa: null

numerics:
  stiffness_policy: paper

shortcuts:
  geometry: disks
  sleep_after_impact_s: null   # sleeping grains were measured on the monolayer only
  wet_sleep_after_impact_s: null   # the wet beds' own look needs a look to refine
  wet_sleep_speed_m_s: null
