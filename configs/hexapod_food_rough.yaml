# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: hexapod_food_rough
description: >
  hexapod_food.yaml on +-4 cm rough ground: the same navigation level over the general
  walking hierarchy (hexapod_walk.yaml's levels), with only the terrain, its sensing (the
  body held above the plane of its footholds, a landing foot settling into it over 0.3 s)
  and the turn asked for at up to 0.4 rad/s, as quadruped_food.yaml asks it (at 0.8 rad/s
  it fell on seeds 2, 5 and 8 of 0-9). See docs/navigation.md.
plant:
  params:
    sensing: {plane: footholds, foothold_blend: 0.3, height: feet}
    terrain: {kind: rough, amplitude: 0.04, size: 8.0}
levels:
  - {name: navigate, controllers: [{name: turn_to, limit: 0.4}]}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 4}
