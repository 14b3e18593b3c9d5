# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped.yaml
name: quadruped_rough
description: >
  The quadruped on seeded rough ground (a heightfield with heights uniform in +-4 cm on a
  15 cm grid; `--seed` draws another field) rises from its crouch and is then nudged every
  3 s by a 0.5 m/s kick in a random horizontal direction. The body holds itself level
  relative to the plane of its feet (which itself tilts with the ground under them, up to
  about 5 degrees) and does not fall. See docs/legged.md.
plant:
  params: {terrain: {kind: rough, amplitude: 0.04, cell: 0.15}}
timing: {duration: 20.0}                 # physics_dt and control_dt default to 1/240 s
disturbances:
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0, until: 18.0}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # tilt relative to the plane of the feet within 3 deg from 2 s on, kicks included
  - {metric: plant.max_rel_tilt_deg, le: 3.0}
  - {metric: controllers.pitch.max_abs_error, le: 0.05236, window: [2.0, null]}
  - {metric: controllers.roll.max_abs_error, le: 0.05236, window: [2.0, null]}
  - {metric: plant.height_rms_error, le: 0.01}
