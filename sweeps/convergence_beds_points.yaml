# Do beds prepared at dt = t_c/5 give other splash numbers than beds at t_c/10? The two packings of a
# seed are different surfaces (the drop is chaotic), so their impacts differ by the point-to-point
# spread (e_r 0.17-0.91 between points); only many impact points decide. This runs 35 seeded impact
# points (7 on each of the 5 bed seeds) on both preparations, dry, at 5 m/s:
#   campaign converge sweeps/convergence_beds_points.yaml -j 2
# and compares the two means unpaired (the pair table's intervals do not apply: read rung_mean and the
# per-rung spread in tables/convergence.csv, or runs.parquet).
extends: convergence_beds.yaml
name: convergence_beds_points
description: 35 impact points at 5 m/s, dry, on the t_c/10 and the t_c/5 beds of the same 5 seeds

impact:
  incident_velocity_m_s: [5]
  repeats: 35

liquid:
  moisture: [0]
