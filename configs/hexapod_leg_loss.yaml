# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_leg_loss.yaml
name: hexapod_leg_loss
description: >
  The standing hexapod loses its front left leg at t = 3 s and keeps standing for 20 s.
  See quadruped_leg_loss.yaml and docs/legged.md.
plant:
  params: {body: {legs: 6}}
