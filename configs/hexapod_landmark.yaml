# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: hexapod_landmark
description: >
  The walking hexapod of hexapod_food.yaml navigates to a landmark 3 m behind it instead
  of food: it turns on the spot while the landmark is behind, then walks to it, slower as
  it nears. See docs/navigation.md.
remove:
  - plant.params.objects.food
  - levels.navigate.controllers.turn_to.perceive.food.bearing
  - levels.navigate.controllers.approach.perceive.food.ahead
plant:
  params: {objects: {landmarks: [[-3.0, 0.0]]}}
timing: {duration: 45.0}
levels:
  - name: navigate
    controllers:
      - {name: turn_to, perceive: {landmark0.bearing: -1.0}}
      - {name: approach, perceive: {landmark0.ahead: -1.0}}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.landmark_reached, eq: true}
  - {metric: plant.time_to_landmark, lt: 40.0}
  - {metric: plant.path_efficiency, ge: 0.7}
