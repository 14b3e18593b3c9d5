# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: quadruped_food
description: >
  The trotting quadruped forages (the paper's Figure 4): eight food blobs lie scattered from
  the seed over 4 m x 4 m around it. A navigation level above the walking commands
  perceives the direction of the nearest blob and how far it lies ahead (a direction
  sensor on the body, not the simulator's map) and sets the yaw_rate and vx commands: it
  turns toward the blob, walks to it, slower as it nears, and eats it on arrival; then
  the next nearest is sensed. No planner, no map. See docs/navigation.md.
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
