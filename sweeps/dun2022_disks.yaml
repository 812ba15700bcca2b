# The paper's own regime: Dun et al. ran PFC 2D, whose grains are disks of unit thickness, with a linear
# contact law, k_n = E min(R_i,R_j)/(R_i+R_j) per unit thickness (their eq. 9). The same 280-impact
# campaign as sweeps/dun2022.yaml (every setting not given here is that file's), as LIGGGHTS
# `dimension 2` disks under that law (numerics.contact_law: linear_paper, through hooke/stiffness):
# masses, energies and forces per metre of thickness; a liquid bridge is about 1% of a disk's weight
# (Bond number ~0.012, recorded in each statepoint) instead of ~79 for spheres.
#
# Stiffness: 1e-3 of the paper's k_n (E 7e7 Pa: k_n 3.5e7 N/m for the mean pair against 3.5e10). The disks'
# ladder HAS CONVERGED at this rung for e_r, N_ej and V_ej at launch (sweeps/convergence_disks_dry.yaml,
# 24 dry pairs on 8 impact points, V_in 1, 4, 7 m/s; docs/notebook/2026-12-24-disks-ladder.md): 1e-2 of
# the paper's k_n against 1e-3 gives e_r -0.2 +- 1.6%, N_ej +0.8 +- 5.0%, V_ej at launch -3.0 +- 7.3%
# (over the 8 points: +-2.6%, +-7.5%, +-8.5%), P, E_end and the excavated area within their intervals;
# the contact forces under the crater are not decided. 1e-4 is rejected (N_ej -13.0 +- 10.2%). One point
# of 8 still moves (its e_r 0.712 at 1e-3, 0.780 at 1e-2 at 7 m/s). Two mean disks at 7 m/s overlap
# 0.038 <d> (`campaign run sweeps/dun2022_disks.yaml --dry-run`); 1e-2 costs 2.9x its CPU per dry impact.
# The paper's own k_n needs dt ~1.6e-8 s, 10x shorter than 1e-2's (by that ratio, not run: ~8 and ~24 CPU
# minutes per dry and wet impact with these cost cuts). One k_n stands for every
# pair (one atom type): over a settled bed's 8718 contacts it is 12% stiffer than each pair's own on
# average (at most 62%), and the pairs' restitution is 0.863-0.936 for the set 0.9
# (python -m studies.contact_pairs). The regime first run under this name was LIGGGHTS hooke at
# E = 70 GPa: sweeps/dun2022_disks_hooke.yaml.
extends: dun2022.yaml
name: dun2022_disks
description: the paper's 280-impact campaign as 2D disks under its linear contact law at 1e-3 of its k_n (3.5e7 N/m; the ladder converged there for e_r, N_ej, V_ej)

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
  # rings as a dry one. Measured on disks (16 dry pairs on 8 points at V_in 1 and 7 m/s, the ladder's rung
  # kn1e-3-sleep): 1.8x cheaper per dry impact; e_r identical, N_ej -0.8 +- 2.0%, V_ej at launch +1.7 +-
  # 3.5%, E_end +0.3 +- 0.4%, excavated area -4.5 +- 5.0%; the dry contact forces are not kept (compression
  # under the crater +609 +- 850%: the bed still rings at 10 ms). Wet: 4 pairs, identical in 3, one impact's
  # 2 late ejecta lost. docs/notebook/2026-12-24-disks-ladder.md.
  wet_sleep_after_impact_s: null   # null: sleep_after_impact_s
  wet_sleep_speed_m_s: null        # null: sleep_speed_m_s
