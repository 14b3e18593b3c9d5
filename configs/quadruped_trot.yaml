# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: quadruped_trot
description: >
  hexapod_walk.yaml on four legs with a trot (diagonal pairs step together), at the
  commanded 0.1 m/s; the same config walks up to 0.8 m/s. See docs/walking.md.
plant:
  params: {body: {legs: 4}}
levels: [{name: gait, gait: {pattern: trot}}]
