# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe.yaml
name: backhoe_strokes
description: >
  The backhoe of backhoe.yaml doing what an operator does at the face: a 1 m down stroke
  and the up stroke back, straight along reach = 3.0 m at 0.25 m/s, the bucket held at
  -60 deg. The linkage, the controllers and their gains are those of backhoe.yaml. See
  docs/backhoe.md.
plant:
  params:
    initial_deg: [32.04, -104.89, 12.85]     # the bucket at (3.0, 0.5), tilt -60 deg
timing: {duration: 18.0}
references:
  reach: 3.0
  # down 1 m and back up at 0.25 m/s, easing in and out over 1.5 s
  lift:
    move:
      - {start: 3.0, from: 0.5, to: -0.5, speed: 0.25, ease: 1.5}
      - {start: 10.5, from: -0.5, to: 0.5, speed: 0.25, ease: 1.5}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.01}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  - {metric: controllers.lift.final_error, lt: 0.005}
