# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: quadruped_trot
description: >
  The paper's walking robot: a quadruped stands up, then walks forward at the commanded
  0.1 m/s with a trot (diagonal pairs step together). Four levels: the commands (vx, vy, yaw_rate, compared with
  the body's velocity over the ground sensed from the stance feet) set the stride of a gait
  level; the gait sends stepping feet along arcs and switches each leg between supporting
  the body and stepping by rewriting the linkage below; six body controllers act through
  the supporting legs (the `legged` 1/0/-1 pattern) and three foot controllers per leg
  through the stepping leg's jacobian; joint-rate controllers set the torques.
  See docs/walking.md.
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
