# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_walk_leg_loss
description: >
  hexapod_walk.yaml (here a 0.6 s cycle) loses its front left leg at t = 10 s. The gait
  perceives which legs are attached (leg<i>.attached), regroups the five that remain and
  moves the feet's homes half way under the body (`rehome`); as in hexapod_walk.yaml
  the odometry weighs support feet by load and vx feeds its command forward. It walks on
  at its commanded speed. See docs/walking.md.
plant:
  params: {sensing: {odometry_weights: load}}
levels:
  - {name: command, controllers: [{name: vx, kp: 0.5, ki: 0.5, feedforward: 0.7}]}
  # a 0.6 s tripod: once regrouped, each group's swing lasts 0.3 s (a 0.9 s cycle of
  # three groups), so that the steps are short for the speed; rehome: the homes half
  # way under the body
  - {name: gait, gait: {period: 0.6, recover: true, leg_loss: regroup, rehome: 0.5}}
disturbances:
  - {kind: remove_leg, target: leg0, at: 10.0}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.legs_removed, eq: 1}
  # from 2 s after the loss within 15 % of the 0.1 m/s command (about 90 % of the speed
  # before the loss; the issue asks 50 %, see docs/walking.md)
  - {metric: plant.mean_vx, ge: 0.085, window: [12.0, null]}
