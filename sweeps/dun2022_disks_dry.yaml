# The dry half of sweeps/dun2022_disks.yaml (70 impacts on its 5 dry beds, the same ids): what the disks
# regime can give today. Its wet beds do not settle: relaxed under cohesion from the dry disk bed, the
# bed's kinetic energy oscillates with a period of about 25 ms and decays only slowly under the cooling
# drag (vmax 0.12 m/s falling to 0.014 m/s over 0.25 s of relaxation, 2026-12-16), so a wet disk bed
# would take most of bed.settle_max_time_s. Run it in the disks workspace so both share their runs:
#   campaign run sweeps/dun2022_disks_dry.yaml --workspace runs/dun2022_disks -j 2
extends: dun2022_disks.yaml
name: dun2022_disks_dry
description: the disks regime's 70 dry impacts (its wet beds do not settle yet)

liquid:
  moisture: [0]
