# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: quadruped_stairs_down
description: >
  quadruped_walk.yaml's crawl down five 4 cm risers and 30 cm treads from the landing it
  starts on (the first riser 0.8 m ahead) to the ground, with
  quadruped_walk.yaml's gait unchanged. 8 cm risers: `--set
  plant.params.terrain.riser=0.08`. See docs/walking.md.
plant:
  params: {terrain: {kind: stairs, riser: 0.04, tread: 0.3, count: 5, direction: down}}
metrics:
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, le: -0.18}                 # of the 0.2 m the five risers fall
