# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: hexapod_food_rough
description: >
  The walking hexapod forages on +-4 cm rough ground: eight food blobs lie scattered from
  the seed over 4 m x 4 m around it. A navigation level above the walking commands
  perceives the direction of the nearest blob and how far it lies ahead (a direction
  sensor on the body, not the simulator's map) and sets the yaw_rate and vx commands: it
  turns toward the blob, walks to it, slower as it nears, and eats it on arrival; then
  the next nearest is sensed. No planner, no map. The walking levels have the terrain
  options of hexapod_walk_rough (the body held above the plane of its footholds, a
  landing foot settling into it over 0.3 s). A support foot drawn in under its hip is
  stepped out again (stance_inward). See docs/navigation.md.
plant:
  params:
    terrain: {kind: rough, amplitude: 0.04, size: 8.0}
    sensing: {plane: footholds, foothold_blend: 0.3, height: feet}
levels:
  - name: gait
    gait:
      seek: true
      seek_standing: true
      search_depth: 0.06
      recover: true
      stance_inward: 0.05
  - name: joints
    linkage: {options: {yaw_knees: 0.5}}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 4}
