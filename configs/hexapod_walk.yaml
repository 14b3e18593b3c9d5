# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: hexapod_walk
description: >
  quadruped_walk.yaml (the paper's walking robot, four levels: commands, gait, body,
  joints) on six legs with a tripod gait (three legs step together), at the commanded
  0.1 m/s; the same config walks up to 0.8 m/s, backwards and sideways, and turns in
  place at 150 deg/s (change only `references`). See docs/walking.md.
remove:
  - levels.gait.gait.reseat_after
plant:
  params: {body: {legs: 6}}
levels:
  - {name: gait, gait: {pattern: tripod, period: 0.4, duty: 0.5}}
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.095, le: 0.105}      # within 5 % of the 0.1 m/s command
  - {metric: plant.lateral_drift, lt: 0.06}            # 3 % of the ~2 m walked
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
