# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped.yaml
name: quadruped_push
description: >
  The standing quadruped of quadruped.yaml, kicked every 3 s for 30 s: each kick adds
  1 m/s to the body's velocity in a seeded random horizontal direction. It must not fall.
  See docs/legged.md.
timing: {duration: 33.0}                  # physics_dt and control_dt default to 1/240 s
disturbances:
  # kicks at t = 3, 6, ..., 30 s
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 1.0, axes: [0, 1], start: 3.0, until: 30.0}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: controllers.height.settling_time, lt: 2.0, window: [0.0, 3.0]}
