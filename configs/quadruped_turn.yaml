# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_trot.yaml
name: quadruped_turn
description: >
  quadruped_trot.yaml told to turn in place, anticlockwise at 0.7 rad/s (40 deg/s): the
  same hierarchy, only the references changed (the body level controls the body's rate of
  turn over its support feet, through the joint rates that turn it about its centre; the
  gait lands the feet along their homes' ground velocity). Clockwise: --set
  'references.yaw_rate={steps: [[2.0, -0.7]]}'; 90 deg/s: --set
  'references.yaw_rate={waypoints: [[2.0, 0.0], [6.0, 1.5708]]}'. See docs/walking.md.
remove:
  - references.vx
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/results/walking.md
references: {yaw_rate: {steps: [[2.0, 0.7]]}}
metrics:
  plant_window: [6.0, null]               # once the turn has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_yaw_rate_deg, ge: 32.1, le: 48.1}  # >= 30, within 20 % of 40.1
  - {metric: plant.centroid_drift, le: 0.1}               # issue 26: <= 0.1 m per turn
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
