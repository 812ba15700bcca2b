# yaml-language-server: $schema=../docs/guide/sweep.schema.json
# The tutorial's sweep (docs/guide/tutorial.md): the demo's small bed, hit at three launch angles.
name: incident_angle
description: the demo bed hit at 8, 11.5 and 15 degrees below the horizontal, at 2 and 6 m/s, dry and wet
extends: demo.yaml
impact:
  incident_velocity_m_s: [2, 6]
  incident_angle_deg: [8, 11.5, 15]
