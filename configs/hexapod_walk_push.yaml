# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_walk_push
description: >
  The walking hexapod of hexapod_walk.yaml (tripod gait, 0.1 m/s) kicked every 3 s: each
  kick adds 0.5 m/s to the body's velocity in a seeded random horizontal direction. It
  must not fall and must keep walking. See docs/walking.md.
disturbances:
  # kicks at t = 3, 6, 9, ... s, to the end of the run
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0}
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.075}                 # 70 % of the unpushed 0.107 m/s
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
