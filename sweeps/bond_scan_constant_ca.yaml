# The Bond scan at a constant capillary number: the viscosity is scaled with the surface tension, so a
# weak bridge is a weak liquid bridge and not a viscous one (with the physical viscosity, the scan's low
# Bond numbers are bridges whose drag, ~55 grain weights per m/s, dwarfs their capillary pull). Two of
# bond_scan.yaml's Bond numbers (weak, and the spheres' physical ~79) on its first 5 impact points: the
# same dry impacts and the same points, so every wet run pairs with its dry run on every axis. Sized to
# the CPU budget of issue 28.
extends: bond_scan.yaml
name: bond_scan_constant_ca
description: Bond scan (0.1, 79) with the viscosity scaled with the surface tension, V_in 1, 5, 7 m/s, w = 0 and 0.03

impact:
  repeats: 5

liquid:
  target_bond_number: [0.1, 79]
  viscosity_scaling: with_surface_tension
