# yaml-language-server: $schema=../schema/hpct.schema.json
extends: a1.yaml
name: a1_rough
description: >
  The Unitree A1 of a1.yaml standing on rough ground (heights uniform in +-2 cm, a new
  field per seed) and kicked every 3 s for 30 s (0.5 m/s in a seeded horizontal
  direction). It must not fall. See docs/urdf.md.
plant:
  params: {terrain: {kind: rough, amplitude: 0.02}}
timing: {duration: 33.0}
disturbances:
  # kicks at t = 3, 6, ..., 30 s: 0.5 m/s added to the body's velocity, seeded direction
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0, until: 30.0}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # measured over seeds 0-9: tilt relative to the feet at most 3.1 deg, height RMS at
  # most 2.8 mm (docs/urdf.md)
  - {metric: plant.max_rel_tilt_deg, le: 4.0}
  - {metric: plant.height_rms_error, le: 0.004}
