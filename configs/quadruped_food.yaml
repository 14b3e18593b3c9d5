# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: quadruped_food
description: >
  hexapod_food.yaml on four legs, trotting (the paper's Figure 4): a navigation level
  turns toward the nearest of eight seeded food blobs, walks to it and eats it; no
  planner, no map. See docs/navigation.md.
remove:
  - levels.body.controllers.surge.limit
plant:
  params: {body: {legs: 4}}
levels:
  - {name: gait, gait: {pattern: trot, reach: 0.12}}
  - {name: body, controllers: [{name: surge, kp: 20.0, ki: 20.0}]}
  - name: joints
    linkage: {options: {yaw_knees: 0.25}}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 3}
