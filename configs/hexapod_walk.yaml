# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: hexapod_walk
description: >
  quadruped_walk.yaml (the paper's walking robot, four levels: commands, gait, body,
  joints) on six legs with a tripod gait, at the commanded 0.1 m/s. See docs/walking.md.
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
  - {name: body, controllers: [{name: surge, ki: 20.0}]}   # PI: no lag behind a moving footprint
