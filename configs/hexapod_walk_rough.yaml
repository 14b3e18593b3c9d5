# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_walk_rough
description: >
  The hexapod walks at the commanded 0.1 m/s with a tripod gait over seeded rough ground
  (heights uniform in +-4 cm on a 15 cm grid; `--seed` draws another field), a 14 m
  square centred on the start: twice the 6 m of a 60 s walk. A supporting foot sensed
  off the ground reaches down for it (`seek`, and before walking `seek_standing`), a
  swinging foot comes down wherever it meets the ground (sensed contact) and one that
  finds none within reach is stepped again (`search_depth`), and the body is held level
  with, and at its height above, the plane of the footholds (`sensing.plane: footholds`: each
  foot where it is down, or where it was last down, so the plane does not jump as a
  foot lifts; `sensing.foothold_blend`: a foot that lands moves into the plane over 0.3 s, so
  it does not jump as a foot lands either; `sensing.height: feet`). Otherwise the
  hierarchy and gains are those of `hexapod_walk` on flat ground, but for stiffer pitch
  and roll (kp 20, against 15). See docs/walking.md.
plant:
  params:
    terrain: {kind: rough, amplitude: 0.04, cell: 0.15, size: 14.0}
    sensing: {plane: footholds, foothold_blend: 0.3, height: feet}
levels:
  - name: gait
    gait:
      seek: true
      seek_standing: true
      search_depth: 0.06
      recover: true
      timed_swing: true
  - name: body
    controllers: [{name: pitch, kp: 20.0}, {name: roll, kp: 20.0}]
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.079}                # 70 % of this config's 0.113 on flat ground
  - {metric: plant.max_rel_tilt_deg, le: 5.0}         # seeds 0-9, 60 s: docs/walking.md
