# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_turn
description: >
  The hexapod turns in place, anticlockwise at the commanded 1.3 rad/s (74 deg/s), with
  a 0.4 s tripod: the gait lifts three legs, swings them anticlockwise about the
  footprint centre and puts them down turned (`turn: rotate`), and the body heading
  controller turns the body after them, held half a step ahead of the footprint (the
  gait's heading_lead) so that the stance feet sweep both ways about their homes. The
  yaw row also moves the front and rear feet along the radius (`yaw_knees`).
  Clockwise: --set 'references.yaw_rate={steps: [[2.0, -1.3]]}'. See docs/walking.md.
remove:
  - references.vx
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/walking.md
levels:
  - {name: command, controllers: [{name: yaw_rate, limit: 4.0}]}
  - {name: gait, gait: {period: 0.4, step_height: 0.04, turn: rotate, reach: 0.12}}
  - name: joints
    linkage: {options: {yaw_knees: 0.5}}
references: {yaw_rate: {steps: [[2.0, 1.3]]}}
metrics:
  plant_window: [6.0, null]               # once the stride has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_yaw_rate_deg, ge: 60.0, le: 89.3}  # >= 60, within 20 % of 74.5
  - {metric: plant.centroid_drift, le: 0.125}             # 0.25 body lengths (0.5 m)
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
