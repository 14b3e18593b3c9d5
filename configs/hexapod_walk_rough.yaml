# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_walk_rough
description: >
  hexapod_walk.yaml over seeded rough ground (+-4 cm on a 15 cm grid; `--seed` draws
  another field; a 14 m square, twice the 6 m of a 60 s walk). The gait is
  hexapod_walk.yaml's (a support foot off the ground reaches down for it); the body is held level with and above
  the plane of the footholds, a landing foot moving into it over 0.3 s (`sensing.plane:
  footholds`, `foothold_blend`); pitch and roll kp 20 (flat: 15). See docs/walking.md.
plant:
  params:
    terrain: {kind: rough, amplitude: 0.04, cell: 0.15, size: 14.0}
    sensing: {plane: footholds, foothold_blend: 0.3, height: feet}
levels:
  - name: body
    # pitch and roll stiffer than on flat ground (15): the body drops less onto
    # a tripod that lifts before the feet that landed carry their share
    controllers: [{name: pitch, kp: 20.0}, {name: roll, kp: 20.0}]
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.079}                # 70 % of this config's 0.113 on flat ground
  - {metric: plant.max_rel_tilt_deg, le: 5.0}         # seeds 0-9, 60 s: docs/walking.md
