# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk_rough.yaml
name: quadruped_walk_rough
description: >
  hexapod_walk_rough.yaml's terrain options on the trotting quadruped of
  quadruped_trot.yaml, over seeded +-4 cm rough ground; a landing foot moves into the
  plane over 0.2 s (not 0.3 s), pitch and roll kp 18 (quadruped_trot: 15). See
  docs/walking.md.
plant:
  params:
    body: {legs: 4}
    sensing: {foothold_blend: 0.2}
levels:
  - {name: gait, gait: {pattern: trot}}
  - name: body
    # pitch and roll stiffer than on flat ground (15): the body drops less onto
    # a diagonal that lifts before the feet that landed carry their share
    controllers: [{name: pitch, kp: 18.0}, {name: roll, kp: 18.0}]
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.072}                # 70 % of this config's 0.102 on flat ground
  - {metric: plant.max_rel_tilt_deg, le: 5.0}         # seeds 0-9, 60 s: docs/walking.md
