# The Bond scan without the bridges' viscous force (viscosity 0: the capillary pull alone), to tell the
# capillary part of the cohesion from the viscous one. Two of bond_scan.yaml's Bond numbers (weak, and
# the spheres' physical ~79) on its first 5 impact points: the same dry impacts and the same points, so
# every wet run pairs with its dry run on every axis. Sized to the CPU budget of issue 28.
extends: bond_scan.yaml
name: bond_scan_inviscid
description: Bond scan (0.1, 79) without viscosity, V_in 1, 5, 7 m/s, w = 0 and 0.03

impact:
  repeats: 5

liquid:
  target_bond_number: [0.1, 79]
  viscosity_pa_s: 0
