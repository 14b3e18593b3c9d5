# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: hexapod_walk
description: >
  The paper's walking robot: a hexapod stands up, then walks forward at the commanded
  0.1 m/s with a tripod gait. Four levels: the commands (vx, vy, yaw_rate, compared with
  the body's velocity over the ground sensed from the stance feet) set the stride of a gait
  level; the gait sends stepping feet along arcs and switches each leg between supporting
  the body and stepping by rewriting the linkage below; six body controllers act through
  the supporting legs (the `legged` 1/0/-1 pattern) and three foot controllers per leg
  through the stepping leg's jacobian; joint-rate controllers set the torques.
  See docs/walking.md.
remove:
  - plant.params.sensing.odometry_weights
  - levels.command.controllers.vx.feedforward
  - levels.command.controllers.vx.ki
  - levels.command.controllers.vx.i_limit
  - levels.gait.gait.shift
  - levels.gait.gait.shift_lead
  - levels.gait.gait.reseat_after
plant:
  params: {body: {legs: 6}}
levels:
  - {name: gait, gait: {pattern: tripod, period: 0.8, duty: 0.5}}
  - {name: body, controllers: [{name: surge, ki: 20.0}]}
