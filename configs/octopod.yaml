# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod.yaml
name: octopod
description: >
  The quadruped's controllers, unchanged, on eight legs (four pairs). Same claims as
  quadruped.yaml. See docs/legged.md.
plant:
  params: {body: {legs: 8}}
