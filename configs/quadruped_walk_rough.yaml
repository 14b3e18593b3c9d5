# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk_rough.yaml
name: quadruped_walk_rough
description: >
  The quadruped walks at the commanded 0.1 m/s with a trot over seeded rough ground
  (heights uniform in +-4 cm on a 15 cm grid; `--seed` draws another field), a 14 m
  square centred on the start: twice the 6 m of a 60 s walk. A supporting foot sensed
  off the ground reaches down for it (`seek`, and before walking `seek_standing`), a
  swinging foot comes down wherever it meets the ground (sensed contact) and one that
  finds none within reach is stepped again (`search_depth`), and the body is held level
  with, and at its height above, the plane of the footholds (`sensing.plane: footholds`: each
  foot where it is down, or where it was last down, so the plane does not jump as a
  foot lifts; `sensing.foothold_blend`: a foot that lands moves into the plane over 0.2 s, so
  it does not jump as a foot lands either; `sensing.height: feet`). Otherwise the
  hierarchy and gains are those of `quadruped_trot` on flat ground, but for stiffer pitch
  and roll (kp 18, against 15). See docs/walking.md.
remove:
  - levels.body.controllers.surge.ki
plant:
  params:
    body: {legs: 4}
    sensing: {foothold_blend: 0.2}
levels:
  - {name: gait, gait: {pattern: trot}}
  - name: body
    controllers: [{name: pitch, kp: 18.0}, {name: roll, kp: 18.0}]
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.072}                # 70 % of this config's 0.102 on flat ground
  - {metric: plant.max_rel_tilt_deg, le: 5.0}         # seeds 0-9, 60 s: docs/walking.md
