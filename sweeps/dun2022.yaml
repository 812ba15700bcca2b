# Dun, Yue, Huang & Zhang (2022), Processes 10, 52: "Discrete element simulation on sand-bed collision
# considering surface moisture content". 7 incident speeds x 4 moisture levels x 10 repeats = 280 impacts.
# Every number is SI; the unit is in each name. Where the paper is silent, the choice is said here.
name: dun2022
description: the paper's 280-impact campaign (V_in 1..7 m/s, w 0..0.03, 10 repeats)
seed: 20220052

grains:
  count: 5000                  # "In total, 5000 grains are dropped into the box"
  # The paper's Fig. 3 is a Gaussian of diameters without numbers. Aeolian dune sand has a median
  # near 0.25 mm and is well sorted (geometric spread ~1.2-1.3), so <d> = 0.25 mm with sd 0.05 mm,
  # truncated at +-2 sd (0.15-0.35 mm) so no grain is unphysically small or large.
  diameter_mean_m: 2.5e-4
  diameter_std_m: 5.0e-5
  truncation_sigma: 2.0
  density_kg_m3: 2650          # paper: rho_p = 2650 kg/m3

material:
  youngs_modulus_pa: 7.0e10    # paper: E = 70 GPa
  poissons_ratio: 0.3          # paper
  friction_coefficient: 0.3    # paper: mu = 0.3
  # The paper does not give epsilon. 0.9 is the normal restitution of quartz-sand collisions used
  # by the aeolian splash DEM this paper builds on (Xin et al. 2021, its ref. 38; Anderson & Haff
  # 1991) and lies within measured values for silica spheres (0.8-0.95). It sets the dashpot of
  # every pair; the bed's restitution of the incident grain (e_r ~ 0.5-0.6) is an emergent result.
  restitution_coefficient: 0.9

bed:
  length_diameters: 100        # paper: 100 <d> long; 5000 grains then settle about 50 <d> deep
  # Beds: 5 settled beds per moisture level, each shared by the impacts of repeats r and r+5 at every
  # V_in. The spread of splash numbers is dominated by the impact point on a rough surface (e from
  # 0.14 to 0.91 over 8 points on one bed, facts file section 7), so 10 seeded impact points on 5 beds
  # sample both the point and the bed-to-bed variation, at 20 settlings instead of 280.
  count: 5
  settle_velocity_m_s: 1.0e-5  # paper: "until the maximum velocity of each sand particle is less than 1e-5 m/s"
  settle_max_time_s: 2.0
  cooling_time_s: 5.0e-3       # "grain cooling": viscous drag of this relaxation time while settling
  # Not a cost cut: the drag only on grains in contact or moving up, after a drop of 1.0 free-fall times
  # (bed.cooling_drag: in_contact_or_rising, drop_time_factor: 1.0) took 18% fewer steps per base bed on
  # 4 paired seeds but no less CPU (the mask costs 31% more per cooling step), and N_ej fell by 22%
  # [0.6%, 43%] over 24 paired impacts (V_in 1, 4, 7 m/s); the drag stays on every grain
  # (sweeps/beds_in_seconds.yaml, docs/notebook/2026-12-24-beds-in-seconds.md).
  # Cost cut (bed preparation): drop and cool the loose packing at LIGGGHTS' softest E, then relax the
  # settled bed in x10 stiffness stages to the impact's E (and wet it from there). The packing it gives
  # against one settled at the impact's E: tables/beds.csv (porosity, coordination, roughness, depth).
  settle_youngs_modulus_pa: 5.0e6
  # Not taken: holding the grains at rest still during the base bed's cooling (bed.cooling_sleep_speed_m_s:
  # 1e-4, then all woken and cooled again) kept the packings to 0.3% and every paired splash number within its
  # interval (56 impacts, sweeps/convergence_bed_sleep.yaml), but saved only ~11 CPU s of a ~165 s bed chain
  # (the drop, which it leaves alone, is most of it).
  # Not a cost cut: every preparation stage at dt = t_c/5 instead of t_c/10 halves a bed chain's CPU
  # and keeps porosity, coordination, roughness and depth (sweeps/convergence_beds.yaml), but on 35
  # impact points per preparation at 5 m/s, dry (sweeps/convergence_beds_points.yaml) it raises e_r
  # by +0.117 [0.036, 0.198] (+21%) and lowers P by 24% and the crater area by 44%: the drop stays at t_c/10.
  settle_timestep_fraction: 0.1
  # Cost cut (bed preparation): the relaxations from a parent bed (to the impact's E, and the wetting) at
  # dt = t_c/5. They start from a bed at rest, so the chaotic drop is not redone at the larger step: the
  # drop stays at t_c/10. Measured on 140 paired impacts on the same drops and impact points (V_in 1..7 m/s,
  # w 0 and 0.03, 10 points; sweeps/convergence_relax_timestep.yaml, docs/notebook/speed_against_error.md "Relaxations at t_c/5"):
  # 0.50x the relaxation steps; e_r identical, N_ej +1.4 +- 1.9%, V_ej at launch -0.3 +- 1.1%, P +0.6 +-
  # 1.0%; V_ej of all grains that left -1.7 +- 1.5%, excavated area -2.5 +- 2.1%, wet tension -2.0 +- 1.6%;
  # porosity, coordination, roughness and depth within 0.1%.
  relax_timestep_fraction: 0.2
  # Cost cut (bed preparation): a wetted bed is at rest below 3e-4 m/s. The drop and the dry beds keep the
  # paper's 1e-5 m/s; the wetting relaxation ends once every grain is slower than 3e-4 m/s, under the
  # slowest speed an impact puts grains to sleep at (1e-3 m/s). What it cuts is one or a few grains
  # creeping at 1e-4 to 1e-3 m/s as their bridges pull them into a new pocket: 1/3 of the wetting
  # relaxation's steps (79,501 against 26,748 on the 5 seeds at w = 0.03). Measured on 70 paired impacts
  # on those beds (V_in 1..7 m/s, 10 points; sweeps/convergence_relax_velocity.yaml, docs/notebook/speed_against_error.md "Wet beds at
  # rest sooner"): e_r identical, N_ej -1.6 +- 3.1%, V_ej at launch +0.6 +- 1.1%, every other reading and
  # the crater and force network within their intervals; porosity, coordination, roughness and depth
  # within 0.1%. The same cut on the dry beds (relax_velocity_m_s: 3e-4) moved their N_ej by +1.7 +- 1.7%
  # and V_ej at launch by -1.3 +- 1.3% (70 pairs): not taken.
  wet_relax_velocity_m_s: 3.0e-4

impact:
  incident_velocity_m_s: [1, 2, 3, 4, 5, 6, 7]
  incident_angle_deg: 11.5     # paper: "the most frequent in aeolian sand transport"
  launch_height_diameters: 10  # paper: shot "at initial 10<d> high"
  t_end_s: 0.05                # paper: "0.05 s was chosen as the final moment of calculation"
  repeats: 10
  target_window_diameters: 20  # impact points uniform over the central 20 <d> of the bed

liquid:
  moisture: [0, 0.01, 0.02, 0.03]   # paper: w in g/g

numerics:
  # Chosen by the convergence study (sweeps/convergence.yaml, README "Speed against error"): the
  # rung fast[max_overlap_fraction=0.1,timestep_fraction=0.2], paired against the stiffest rung that
  # ran. Stiffness shortcut: the bed is as soft as keeps the largest overlap (7 m/s, mean grains) at
  # 10% of <d> (E = 3.7e7 Pa instead of 70 GPa); measured cost: e_r +2.4 +- 1.4% against 5% overlap,
  # N_ej within its interval. Set stiffness_policy: paper to run the physical E.
  stiffness_policy: max_overlap
  max_overlap_fraction: 0.1
  characteristic_velocity_m_s: 7.0  # the hooke spring is the Hertz-equivalent one at the largest V_in
  timestep_fraction: 0.2            # dt = t_c/5 of the smallest pair (binary restitution within 5%, make bench)
  neighbor_skin_diameters: 1.0      # few neighbour-list builds: they are costly with frozen grains

output:
  full_dump_interval_s: 5.0e-3
  motion_dump_interval_s: 1.0e-4
  pair_dump_interval_s: 2.5e-2   # per-contact forces at 0, 0.025 and 0.05 s (Figures 5-6)

shortcuts:
  geometry: monolayer          # spheres with centres in one plane stand for the paper's 2D disks
  # Cost cuts, each measured alone and combined on paired impacts (sweeps/convergence.yaml): grains
  # deeper than 20 <d> below the top grain, or farther than 25 <d> along x from the impact point, are
  # frozen during the impact (not integrated, no contacts among themselves); the incident grain's
  # free flight from 10 <d> is computed exactly and LIGGGHTS starts half a grain above the bed.
  frozen_depth_diameters: 20
  frozen_distance_diameters: 25
  # Frozen grains touch only mobile ones: those more than 5 <d> from every mobile grain touch nothing
  # and are deleted from the impact (the frozen surface beyond the mobile stretch stays, for grains that
  # land there). Measured on 18 paired impacts (sweeps/convergence_trim.yaml): 1.38x cheaper, e_r equal
  # to 8 digits, N_ej and V_ej within 1-2%; the crater area, a late-time count, scatters (+65 +- 143%),
  # as it does between any two runs whose sums differ in rounding.
  frozen_shell_diameters: 5
  flight: closed_form
  # Grains at rest fall asleep 10 ms after the incident grain reaches the surface: each grain slower than
  # 1e-3 m/s that touches another is frozen for the rest of the impact; the contacts it freezes are
  # written first and added back to the later contact snapshots. 97.7% of the ejections of a whole
  # campaign happen within 10 ms of the impact. Measured on 60 paired impacts against every grain
  # integrated to t_end (V_in 1, 5, 7 m/s; w 0 and 0.03; 10 points; sweeps/convergence_sleep.yaml;
  # docs/notebook/speed_against_error.md "Sleeping grains"): 2.9x cheaper per impact; e_r identical, N_ej +0.3 +- 0.9%, every V_ej
  # reading and the excavated crater area within +-2.3%, the wet force network within +-3%. A sleeper's
  # spin is stopped with its velocity (shortcuts.sleepers_spin: stopped, the default): left spinning, its
  # surface slid under the awake grains it touched, and the dry compression under the crater at t_end came
  # out +454 +- 253%; stopped, +5.1 +- 12.5% (28 dry pairs against every grain integrated;
  # sweeps/convergence_spin.yaml, docs/notebook/speed_against_error.md "Sleepers' spin").
  sleep_after_impact_s: 0.01
  sleep_speed_m_s: 1.0e-3
  # A wet bed is quiet sooner: its liquid bridges' viscous force damps what a dry bed's contacts leave
  # ringing. Its grains fall asleep 5 ms after the impact, below 3e-3 m/s (a grain that slow cannot rise
  # 1 <d> on its own: that needs sqrt(2 g <d>) = 0.07 m/s). Measured on 30 wet pairs (w = 0.03, V_in 1, 5,
  # 7 m/s, 10 points) against every grain integrated (sweeps/convergence_sleep_speed.yaml, docs/notebook/speed_against_error.md "Wet
  # beds' own look"): 0.71x the CPU of the 10 ms look (3.51 against 4.91 s per impact); e_r and N_ej
  # identical in every pair, V_ej at launch in 27 of 30 (0.0% on average), V_ej at t_end +0.1 +- 0.1%,
  # excavated area +1.1 +- 1.8%, compression +2.8 +- 3.4%, tension +2.6 +- 2.0% (10 ms: +1.2 +- 0.9%).
  # Dry beds keep the 10 ms look: at 5 ms their N_ej is +4.3 +- 7.2% and their compression +791%.
  wet_sleep_after_impact_s: 0.005
  wet_sleep_speed_m_s: 3.0e-3
  # The sleepers buried 3 <d> below both the surface the incident grain was aimed at and every grain still
  # awake leave the impact at the look (written to dump.buried; the analysis puts them back in every later
  # full snapshot): nothing can reach them, and on a wet bed, where a few grains stay awake, they were
  # most of the sleeping phase's cost (LIGGGHTS' per-grain work on every step). Measured on 56 paired
  # impacts on the same beds and points (V_in 1..7 m/s, w 0 and 0.03, 4 points; sweeps/convergence_bury.yaml,
  # docs/notebook/speed_against_error.md "Buried sleepers"): wet 0.75x the CPU (2.51 against 3.34 s per
  # impact), every reading identical; dry no cheaper (its ringing grains stay awake deep down: 221 of
  # 1662 grains go), N_ej +0.0 +- 0.8%, excavated area -0.9 +- 2.5%, compression -0.7 +- 3.5%.
  bury_sleepers_diameters: 3
  # Later looks (sleep_again_every_s: 0.01) put a dry bed's ringing grains to sleep too: dry impacts 0.81
  # +- 0.09 of the CPU, wet unchanged, V_ej at t_end +2.1 +- 1.7% (docs/notebook/speed_against_error.md "Later looks");
  # with the sleepers' spin stopped, V_ej at t_end +14.0 +- 6.5% against every grain integrated (26 dry pairs,
  # sweeps/convergence_spin.yaml); not taken.
