# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe4.yaml
name: backhoe4_k2
description: >
  backhoe4.yaml with the general equaliser a3 - k a2 = 0 at k = 2 instead of 1: the
  third joint's exterior angle is held at 2 times the second's. The start pose has the
  bucket where backhoe4's has it ((2.3, 0.5), -60 deg) with a3 = 2 a2, so the equaliser
  starts satisfied. Same gains and traverse. See docs/backhoe.md.
plant:
  params:
    initial_deg: [10.402, -65.728, -131.456, 126.782]  # bucket at (2.3, 0.5), -60 deg, a3 = 2 a2
levels:
  - name: bucket
    controllers:
      - {name: equalise23, perceive: {a3: 1.0, a2: -2.0}}
expect:
  - {metric: status, eq: ok}
  # measured 14.5 mm, 1.32 deg, 0.41 deg: the k = 1 arm's 1 cm and 1 deg are not met
  - {metric: plant.path_max_deviation, le: 0.02}
  - {metric: plant.tilt_max_error_deg, le: 1.5}
  - {metric: plant.equalise_max_error_deg, le: 0.5}
  - {metric: controllers.reach.final_error, lt: 0.005}
