# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe.yaml
name: backhoe4
description: >
  A backhoe with a 4-joint arm (boom, two dipper links, bucket): one more joint than the
  bucket's reach, lift and tilt need. A fourth top-level controller fixes the spare degree
  of freedom by holding the exterior angles of joints 2 and 3 equal (a3 - k a2 = 0, k = 1),
  which keeps the arm away from the folded and the straight extremes. Same traverse as
  backhoe.yaml: 2 m straight out along lift = 0.5 m at 0.25 m/s, bucket at -60 deg. See
  docs/backhoe.md.
remove: [levels.joint_rate.controllers.dipper]
plant:
  params:
    n: 4
    lengths: [2.5, 1.2, 1.2, 0.7]                   # m
    masses: [50.0, 24.0, 24.0, 20.0]                # kg
    torque_limits: [10000.0, 3300.0, 1300.0, 200.0]  # N m, about 3 x the worst gravity torque
    initial_deg: [33.15, -85.2, -85.2, 77.24]       # bucket at (2.3, 0.5), -60 deg, a3 = a2
levels:                                             # backhoe.yaml's, and:
  - name: bucket
    controllers:
      - {name: equalise23, perceive: {a3: 1.0, a2: -1.0}, kp: 60.0, ki: 180.0}
  - name: joint_rate
    controllers:                                    # output: effort (fraction of the limit)
      - {name: boom}
      - {name: dipper1, perceive: joint2.rate, actuator: joint2.effort, kp: 4.0, ki: 8.0}
      - {name: dipper2, perceive: joint3.rate, actuator: joint3.effort, kp: 1.0, ki: 2.0}
      - {name: bucket_joint, perceive: joint4.rate, actuator: joint4.effort}
references:
  equalise23: 0.0
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.01}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  - {metric: plant.equalise_max_error_deg, le: 1.0}
  - {metric: controllers.reach.final_error, lt: 0.005}
