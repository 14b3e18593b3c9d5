# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_turn
description: >
  hexapod_walk.yaml told to turn in place, anticlockwise at 1.3 rad/s (74 deg/s): the same
  hierarchy, only the references changed (the body level controls the body's rate of turn
  over its support feet; the gait lands the feet along their homes' ground velocity).
  Clockwise: --set 'references.yaw_rate={steps: [[2.0, -1.3]]}'; 150 deg/s:
  --set 'references.yaw_rate={waypoints: [[2.0, 0.0], [6.0, 2.62]]}'. See docs/walking.md.
remove:
  - references.vx
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/results/walking.md
references: {yaw_rate: {steps: [[2.0, 1.3]]}}
metrics:
  plant_window: [6.0, null]               # once the turn has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_yaw_rate_deg, ge: 60.0, le: 89.3}  # >= 60, within 20 % of 74.5
  - {metric: plant.centroid_drift, le: 0.125}             # 0.25 body lengths (0.5 m)
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
