# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_stairs_up.yaml
name: hexapod_stairs_down
description: >
  hexapod_stairs_up.yaml the other way: down five 4 cm risers and 30 cm treads, from the
  landing it starts on (the first riser 0.8 m ahead) to the ground, with the same tripod
  and stepping (11 cm steps, `sensing.height: feet`). See docs/walking.md.
remove:
  - plant.params.terrain.landing
  - levels.gait.gait.step_height           # going down, the general 5 cm steps
plant:
  params: {terrain: {direction: down}}
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, le: -0.18}                 # of the 0.2 m the five risers fall
