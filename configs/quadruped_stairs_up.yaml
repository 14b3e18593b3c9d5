# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: quadruped_stairs_up
description: >
  quadruped_walk.yaml's crawl up five 4 cm risers and 30 cm treads (the first 0.8 m ahead)
  onto a 5 m landing: the general walking design with 11 cm steps (`step_height`: a front
  foot meets each riser unwarned). 8 cm risers
  down: `--set plant.params.terrain.riser=0.08` on quadruped_stairs_down.yaml (up, it
  falls: docs/results/walking.md). See docs/walking.md.
plant:
  params: {terrain: {kind: stairs, riser: 0.04, tread: 0.3, count: 5, landing: 5.0}}
timing: {duration: 45.0}                  # the body centre passes the last riser at ~40 s
levels: [{name: gait, gait: {step_height: 0.11}}]   # the front feet meet each riser unwarned
metrics:
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, ge: 0.18}                  # of the 0.2 m the five risers rise
