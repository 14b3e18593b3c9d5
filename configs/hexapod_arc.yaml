# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_arc
description: >
  hexapod_walk.yaml told to walk an arc: forward at 0.2 m/s while turning anticlockwise
  at 0.4 rad/s, a circle of radius vx / yaw_rate = 0.5 m. The same hierarchy, only the
  references changed: the body level controls the body's velocity and rate of turn over
  its support feet together, and the gait lands each foot along its home point's ground
  velocity. See docs/walking.md.
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/results/walking.md
references:
  vx: {steps: [[2.0, 0.2]]}
  yaw_rate: {steps: [[2.0, 0.4]]}
metrics:
  plant_window: [6.0, null]               # once the stride has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.turn_radius, ge: 0.425, le: 0.575}     # within 15 % of 0.5 m (issue 26)
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
