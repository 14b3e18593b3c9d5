# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_stairs_up
description: >
  hexapod_walk.yaml up five 4 cm risers and 30 cm treads (the first 0.8 m ahead) onto a 5
  m landing. The general walking design with 11 cm steps
  (`step_height`: a front foot meets each riser unwarned; the feet behind also clear the
  tread the feet ahead stand on); a foot comes down until it senses the tread, and a
  support foot off the ground reaches down for it; body height and tilt are sensed from the plane of the feet that are down
  (`sensing.height: feet`). The same config climbs 6 and 8 cm risers: `--set
  plant.params.terrain.riser=0.08` (and hexapod_stairs_down.yaml descends them). See
  docs/walking.md.
plant:
  params:
    terrain: {kind: stairs, riser: 0.04, tread: 0.3, count: 5, landing: 5.0}
    sensing: {height: feet}
levels: [{name: gait, gait: {step_height: 0.11}}]   # the front feet meet each riser unwarned
metrics:
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, ge: 0.18}                  # of the 0.2 m the five risers rise
