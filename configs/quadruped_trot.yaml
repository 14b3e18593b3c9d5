# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: quadruped_trot
description: >
  hexapod_walk.yaml on four legs with a trot (diagonal pairs step together), at the
  commanded 0.1 m/s. See docs/walking.md.
remove:
  - levels.body.controllers.surge.ki
plant:
  params: {body: {legs: 4}}
levels: [{name: gait, gait: {pattern: trot}}]
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.085, le: 0.115}      # within 15 % of the 0.1 m/s command
  - {metric: plant.lateral_drift, lt: 0.1}             # under 5 % of the ~2 m walked
  - {metric: plant.max_rel_tilt_deg, lt: 10.0}         # a trot rocks on its diagonals
  - {metric: plant.touchdown_error, lt: 0.02}
