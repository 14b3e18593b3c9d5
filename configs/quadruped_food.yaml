# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: quadruped_food
description: >
  hexapod_food.yaml on four legs, trotting (the paper's Figure 4): a navigation level
  turns toward the nearest of eight seeded food blobs, walks to it and eats it; no
  planner, no map. See docs/navigation.md.
plant:
  params: {body: {legs: 4}}
levels:
  # the trot turns slower than the tripod (it falls turning at 43 deg/s:
  # docs/results/walking.md), so the navigation asks at most 0.4 rad/s
  - {name: navigate, controllers: [{name: turn_to, limit: 0.4}]}
  - {name: gait, gait: {pattern: trot}}   # quadruped_trot.yaml's gait
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 3}
