# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped.yaml
name: quadruped_noisy_linkage
description: >
  The quadruped with three randomly chosen entries of its 6 x 12 linkage replaced by
  uniform(-1, 1) values (seeded: `--seed N` draws another linkage). It still rises and
  stands. See docs/legged.md.
levels:
  - name: joints
    linkage: {noise: {replace: 3}}
metrics:
  plant_window: [3.0, null]   # plant.height_rms_error etc. after the rise
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # stands: no fall, height within 1 cm RMS of 0.30 m after 3 s, body within 5 deg of the
  # plane of its feet
  - {metric: plant.height_rms_error, le: 0.01}
  - {metric: plant.max_rel_tilt_deg, le: 5.0}
