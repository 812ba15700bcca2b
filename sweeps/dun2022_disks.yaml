# The paper's own regime: Dun et al. ran PFC 2D, whose grains are disks of unit thickness, with a linear
# contact law, k_n = E min(R_i,R_j)/(R_i+R_j) per unit thickness (their eq. 9). The same 280-impact
# campaign as sweeps/dun2022.yaml (every setting not given here is that file's), as LIGGGHTS
# `dimension 2` disks under that law (numerics.contact_law: linear_paper, through hooke/stiffness):
# masses, energies and forces per metre of thickness; a liquid bridge is about 1% of a disk's weight
# (Bond number ~0.012, recorded in each statepoint) instead of ~79 for spheres.
#
# Stiffness: 1e-3 of the paper's k_n (E 7e7 Pa: k_n 3.5e7 N/m for the mean pair against 3.5e10), the
# stiffest rung the disks' paired ladder ran on every impact (sweeps/convergence_disks.yaml;
# docs/notebook/2026-12-24-disks-contact-law.md). It is NOT shown converged: 1e-4 lowers e_r by 6.3 +-
# 4.7% against 1e-3 (12 pairs on 2 impact points), and at 7 m/s 1e-2 raises e_r on one of the two points
# by 9.6% again (0.620, 0.712, 0.780 at 1e-4, 1e-3, 1e-2; the other point within 2%): on that point e_r
# rose at each tenfold stiffening, and where it stops is not known. The overlap policy (the
# monolayer's 10% of <d>) is not enough on disks. Two mean disks at 7 m/s overlap 0.038 <d> at 1e-3
# (`campaign run sweeps/dun2022_disks.yaml --dry-run`); 1e-2 costs 2.8-3.0x its CPU
# per impact at 7 m/s.
# The paper's own k_n needs dt ~1.6e-8 s, 10x shorter than 1e-2's (by that ratio, not run: ~8 and ~24 CPU
# minutes per dry and wet impact with these cost cuts). One k_n stands for every
# pair (one atom type): over a settled bed's 8718 contacts it is 12% stiffer than each pair's own on
# average (at most 62%), and the pairs' restitution is 0.863-0.936 for the set 0.9
# (python -m studies.contact_pairs). The regime first run under this name was LIGGGHTS hooke at
# E = 70 GPa: sweeps/dun2022_disks_hooke.yaml.
extends: dun2022.yaml
name: dun2022_disks
description: the paper's 280-impact campaign as 2D disks under its linear contact law at 1e-3 of its k_n (3.5e7 N/m)

bed:
  # dropped and cooled at 1e-4 of the paper's k_n, relaxed from there to the impact's spring
  settle_youngs_modulus_pa: 7.0e6
  # a dry disk bed relaxed to a stiffer spring does not come below 1e-5 m/s in reasonable time: under the
  # drag a disk rolls down the surface's gentle slopes (no rolling resistance in 2D) at its terminal speed.
  # The relaxation ends below 3e-4 m/s, the wet beds' threshold (a disk that slow moves 0.06 <d> in 0.05 s)
  relax_velocity_m_s: 3.0e-4

numerics:
  contact_law: linear_paper
  stiffness_policy: reduced
  reduced_youngs_modulus_pa: 7.0e7   # 1e-3 of the paper's E = 70 GPa, so 1e-3 of its k_n

shortcuts:
  geometry: disks
  # Sleeping grains as sweeps/dun2022.yaml (the look at 10 ms, below 1e-3 m/s; inherited), and the wet beds
  # take the same look: the monolayer's sooner wet look (5 ms, 3e-3 m/s) rests on its bridges' viscous
  # damping, which on disks is 0.009 disk weights per m/s (a bridge 1% of a disk's weight), so a wet disk bed
  # rings as a dry one. Cost and effect on disks: docs/notebook/2026-12-24-disks-ladder.md.
  wet_sleep_after_impact_s: null   # null: sleep_after_impact_s
  wet_sleep_speed_m_s: null        # null: sleep_speed_m_s
