# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_stairs_up.yaml
name: hexapod_stairs_down
description: >
  The hexapod walks at the commanded 0.1 m/s with a tripod gait down a flight of five 4
  cm risers and 30 cm treads, from the landing it starts on (the first riser 0.8 m
  ahead) to the ground. A swinging foot rises 7 cm above the higher of lift-off and
  landing before it moves forward (`swing: clear`), so it clears a riser wherever the
  riser lies in the step, and comes down until it senses the tread; a supporting foot
  off the ground reaches down for it (`seek`). body.height is sensed from the plane of
  the feet that are down (`sensing.height: feet`), so the body does not jump as it
  passes a riser, and pitch and roll hold the body parallel to that plane. See
  docs/walking.md.
remove:
  - plant.params.terrain.landing
plant:
  params: {terrain: {direction: down}}
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, le: -0.18}                 # of the 0.2 m the five risers fall
