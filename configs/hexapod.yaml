# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped.yaml
name: hexapod
description: >
  The quadruped's controllers, unchanged, on six legs (three pairs): the linkage pattern
  grows with the number of pairs. Same claims as quadruped.yaml. See docs/legged.md.
plant:
  params: {body: {legs: 6}}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # rises to within 5 mm of 0.30 m in under 2 s
  - {metric: controllers.height.settling_time, lt: 2.0}
  # then holds: height RMS error <= 5 mm, pitch and roll (relative to the feet) within 1 deg
  - {metric: plant.height_rms_error, le: 0.005}
  - {metric: controllers.pitch.max_abs_error, le: 0.01745, window: [2.0, null]}
  - {metric: controllers.roll.max_abs_error, le: 0.01745, window: [2.0, null]}
