# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_stairs_up.yaml
name: hexapod_stairs_down_8cm
description: >
  The hexapod walks at the commanded 0.1 m/s down a flight of five 8 cm risers and 30 cm
  treads, from the landing it starts on (the first riser 0.8 m ahead) to the ground,
  with the wave gait of hexapod_stairs_up_8cm (one leg at a time, 3.6 s cycle) and 11 cm
  steps (`swing: clear`, `seek`, `sensing.height: feet`). See docs/walking.md.
remove:
  - plant.params.terrain.landing
plant:
  params: {terrain: {riser: 0.08, direction: down}}
timing: {duration: 60.0}
levels: [{name: gait, gait: {pattern: wave, period: 3.6, duty: 0.85, step_height: 0.11}}]
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, le: -0.36}                 # of the 0.4 m the five risers fall
