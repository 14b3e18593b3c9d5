# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: octopod_walk
description: >
  The paper's walking robot: an eight-legged robot stands up, then walks forward at the commanded
  0.1 m/s with a ripple gait (a back-to-front wave on each side, the sides half a cycle apart). Four levels: the commands (vx, vy, yaw_rate, compared with
  the body's velocity over the ground sensed from the stance feet) set the stride of a gait
  level; the gait sends stepping feet along arcs and switches each leg between supporting
  the body and stepping by rewriting the linkage below; six body controllers act through
  the supporting legs (the `legged` 1/0/-1 pattern) and three foot controllers per leg
  through the stepping leg's jacobian; joint-rate controllers set the torques.
  See docs/walking.md.
plant:
  params: {body: {legs: 8}}
levels: [{name: gait, gait: {pattern: ripple, period: 1.0, duty: 0.75}}]
