# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_stairs_up.yaml
name: hexapod_stairs_up_8cm
description: >
  hexapod_stairs_up.yaml with 8 cm risers (about 0.2 leg lengths) and a wave gait (one leg
  at a time, back to front) on a 3.6 s cycle: with the tripod it turns over at 13.2 s,
  with the wave on a 3.0 s cycle it stays on the second tread. 11 cm steps; the 0.1 m
  reach caps the stride at about 0.045 m/s, and the body passes the last riser at about 52
  s. See docs/walking.md.
plant:
  params: {terrain: {riser: 0.08}}
timing: {duration: 70.0}                  # the last riser is passed at ~52 s
levels: [{name: gait, gait: {pattern: wave, period: 3.6, duty: 0.85, step_height: 0.11}}]
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, ge: 0.36}                  # of the 0.4 m the five risers rise
