# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_leg_loss.yaml
name: quadruped_leg_loss_push
description: >
  The standing quadruped loses its front left leg at t = 3 s (as in quadruped_leg_loss.yaml),
  then is kicked every 3 s for 30 s: each kick adds 1 m/s to the body's velocity in a
  seeded random horizontal direction. It stands 5 cm lower than quadruped.yaml (0.25 m):
  at 0.30 m the three-legged stand falls under these kicks. See docs/walking.md.
timing: {duration: 36.0}                  # physics_dt and control_dt default to 1/240 s
references:
  height: 0.25                            # lower than the four-legged 0.30: see the doc
disturbances:
  - {kind: remove_leg, target: leg0, at: 3.0}
  # kicks at t = 6, 9, ..., 33 s: 30 s of kicks on three legs
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 1.0, axes: [0, 1], start: 6.0, until: 35.0}
expect:                                   # on seeds 0-9 (docs/walking.md)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.legs_removed, eq: 1}
  - {metric: plant.max_height_error, le: 0.03}          # measured 0.023 m on every seed
