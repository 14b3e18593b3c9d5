# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: quadruped_stairs_up
description: >
  quadruped_walk.yaml's crawl up five 4 cm risers and 30 cm treads (the first 0.8 m ahead)
  onto a 5 m landing (`swing: clear`, `seek`, `reseat_after`, `shift`). A 2.6 s cycle, not
  1.6 s (with the shorter swing a front foot stuck at the first riser), and a swing ends
  on contact only after 80 % of it, not 60 % (a foot brushing a riser face is not taken to
  have landed). The 0.1 m reach caps the 0.1 m/s command at about 0.055 m/s; the body
  passes the last riser at about 38 s. See docs/walking.md.
plant:
  params: {terrain: {kind: stairs, riser: 0.04, tread: 0.3, count: 5, landing: 5.0}}
timing: {duration: 45.0}                  # the body centre passes the last riser at ~40 s
levels:
  - name: gait
    gait: {period: 2.6, step_height: 0.07, swing: clear, seek: true, touchdown_after: 0.8}
metrics:
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, ge: 0.18}                  # of the 0.2 m the five risers rise
