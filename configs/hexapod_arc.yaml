# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_arc
description: >
  The hexapod walks an arc: forward at 0.2 m/s while turning anticlockwise at 0.4 rad/s,
  a circle of radius vx / yaw_rate = 0.5 m. The tripod swings the lifted feet forward and
  round the footprint centre (`turn: rotate`); the surge controller pulls the body
  forward and the heading controller turns it after the footprint. See docs/walking.md.
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/walking.md
levels: [{name: gait, gait: {period: 0.5, step_height: 0.04, turn: rotate, reach: 0.12}}]
references:
  vx: {steps: [[2.0, 0.2]]}
  yaw_rate: {steps: [[2.0, 0.4]]}
metrics:
  plant_window: [6.0, null]               # once the stride has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.turn_radius, ge: 0.4, le: 0.6}         # within 20 % of 0.5 m
  - {metric: plant.max_rel_tilt_deg, lt: 10.0}
