# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_food.yaml
name: hexapod_food_rough
description: >
  hexapod_food.yaml on +-4 cm rough ground, with the terrain options of
  hexapod_walk_rough.yaml (the body held above the plane of its footholds, a landing foot
  settling into it over 0.3 s); a support foot drawn in under its hip is stepped out again
  (stance_inward). See docs/navigation.md.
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
      # a support foot drawn in toward the centre line (under its hip, anchoring the
      # body against the turn) is stepped out once a step now lands 5 cm further out
      stance_inward: 0.05
  - name: joints
    linkage: {options: {yaw_knees: 0.5}}   # as hexapod_turn: feet moved along the radius
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 4}
