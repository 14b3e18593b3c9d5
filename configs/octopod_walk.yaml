# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: octopod_walk
description: >
  hexapod_walk.yaml on eight legs with a ripple gait (a back-to-front wave on each side,
  the sides half a cycle apart), at the commanded 0.1 m/s. See docs/walking.md.
plant:
  params: {body: {legs: 8}}
levels: [{name: gait, gait: {pattern: ripple, period: 0.5, duty: 0.5}}]
