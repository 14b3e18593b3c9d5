# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: quadruped_food
description: >
  hexapod_food.yaml on four legs, trotting (the paper's Figure 4): a navigation level
  turns toward the nearest of eight seeded food blobs, walks to it and eats it; no
  planner, no map. The walking levels are quadruped_trot.yaml's; the turn is asked for at
  up to 0.4 rad/s. See docs/navigation.md.
plant:
  params: {body: {legs: 4}}
levels:
  - {name: navigate, controllers: [{name: turn_to, limit: 0.4}]}
  - {name: gait, gait: {pattern: trot}}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 3}
