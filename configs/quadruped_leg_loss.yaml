# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped.yaml
name: quadruped_leg_loss
description: >
  The standing quadruped loses its front left leg at t = 3 s (the leg goes limp, loses its
  collision shape and nearly all its mass). The footprint centre moves to the centroid of
  the three remaining feet, so the surge and sway controllers carry the body over the new
  support triangle. It keeps standing for 20 s. See docs/legged.md.
timing: {duration: 23.0}                 # physics_dt and control_dt default to 1/240 s
disturbances:
  - {kind: remove_leg, target: leg0, at: 3.0}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.legs_removed, eq: 1}
  # from 2 s to the end (20 s after the loss) the height stays within 3 cm of 0.30 m
  - {metric: plant.max_height_error, le: 0.03}
