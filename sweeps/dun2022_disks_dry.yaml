# The dry half of sweeps/dun2022_disks.yaml (70 impacts on its 5 dry beds, the same ids), for a quick
# look at the disks regime. (It was once all the disks regime could give: wet disk beds did not settle
# because a 2D write_data/read_data round trip multiplied every disk's mass by 3/(4r); the bed deck now
# resets the density after read_data, and sweeps/dun2022_disks.yaml runs whole.) Run it in the disks
# workspace so both share their runs:
#   campaign run sweeps/dun2022_disks_dry.yaml --workspace runs/dun2022_disks -j 2
extends: dun2022_disks.yaml
name: dun2022_disks_dry
description: the disks regime's 70 dry impacts

liquid:
  moisture: [0]
