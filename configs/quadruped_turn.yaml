# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_trot.yaml
name: quadruped_turn
description: >
  The quadruped turns in place, anticlockwise at the commanded 0.7 rad/s (40 deg/s),
  trotting: the gait lifts a diagonal pair, swings it anticlockwise about the footprint
  centre and puts it down turned (`turn: rotate`), and the body heading controller turns
  the body after it, held half a step ahead of the footprint (the gait's heading_lead);
  the yaw row moves the front and rear feet along the radius (`yaw_knees`).
  Clockwise: --set 'references.yaw_rate={steps: [[2.0, -0.7]]}'. See docs/walking.md.
# yaw rate only: the odometry's translation noise while trotting round (RMS 0.06 m/s),
# integrated into a stride by vx and vy loops, walked the body off its spot
remove:
  - levels.command.controllers.vx
  - levels.command.controllers.vy
  - levels.gait.linkage.matrix.vx
  - levels.gait.linkage.matrix.vy
  - references.vx
plant:
  params: {sensing: {contact_release: 0.02}}   # a lifted foot leaves the odometry sooner
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/walking.md
levels:
  - {name: command, controllers: [{name: yaw_rate, limit: 4.0}]}
  - {name: gait, gait: {period: 0.5, step_height: 0.04, turn: rotate, reach: 0.12}}
  - {name: body, controllers: [{name: surge, ki: 20.0}]}
  - name: joints
    linkage: {options: {yaw_knees: 0.25}}
references: {yaw_rate: {steps: [[2.0, 0.7]]}}
metrics:
  plant_window: [6.0, null]               # once the stride has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_yaw_rate_deg, ge: 32.1, le: 48.1}  # >= 30, within 20 % of 40.1
  - {metric: plant.centroid_drift, le: 0.125}             # 0.25 body lengths (0.5 m)
  - {metric: plant.max_rel_tilt_deg, lt: 10.0}
