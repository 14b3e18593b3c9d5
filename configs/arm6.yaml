# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe4.yaml
name: arm6
description: >
  A 6-joint arm (boom, four short links, bucket): three degrees of freedom more than the
  bucket's reach, lift and tilt need. Three equalisation controllers fix them by holding
  the exterior angles of joints 2..5 equal pairwise (a3 - a2, a4 - a3, a5 - a4, k = 1), so
  the four short links bend evenly. The short links carry heavy joint friction (see the
  plant parameters). Same traverse and claims as backhoe4.yaml: 2 m straight out along
  lift = 0.5 m at 0.25 m/s, bucket at -60 deg. See docs/backhoe.md.
remove: [levels.joint_rate.controllers.dipper1, levels.joint_rate.controllers.dipper2]
plant:
  params:
    n: 6
    lengths: [2.5, 0.6, 0.6, 0.6, 0.6, 0.7]                        # m
    masses: [50.0, 12.0, 12.0, 12.0, 12.0, 20.0]                   # kg
    torque_limits: [10000.0, 3300.0, 2200.0, 1300.0, 650.0, 200.0]  # N m, ~3 x gravity
    initial_deg: [21.5, -51.01, -51.01, -51.01, -51.01, 122.52]    # bucket at (2.3, 0.5)
    # Heavy joint friction on the short links (pymunk's damped rotary spring): without it
    # no joint-rate tuning held this chain at a 1 ms control step (docs/backhoe.md).
    joint_damper: [0.0, 1650.0, 1100.0, 650.0, 325.0, 100.0]       # N m s/rad (nominal)
levels:
  - name: bucket
    defaults: {kp: 60.0, ki: 180.0}                                # the equalisers
    controllers:
      - {name: reach, kp: 15.0, ki: 45.0}
      - {name: lift, kp: 22.5, ki: 67.5}
      - {name: tilt, kp: 37.5, ki: 112.5}
      - {name: equalise23}
      - {name: equalise34, perceive: {a4: 1.0, a3: -1.0}}
      - {name: equalise45, perceive: {a5: 1.0, a4: -1.0}}
  - name: joint_rate
    controllers:                                                   # output: effort
      - {name: boom}
      - {name: link2, perceive: joint2.rate, actuator: joint2.effort, kp: 1.0, ki: 2.0}
      - {name: link3, perceive: joint3.rate, actuator: joint3.effort, kp: 1.0, ki: 2.0}
      - {name: link4, perceive: joint4.rate, actuator: joint4.effort, kp: 1.0, ki: 2.0}
      - {name: link5, perceive: joint5.rate, actuator: joint5.effort, kp: 1.0, ki: 2.0}
      - {name: bucket_joint, perceive: joint6.rate, actuator: joint6.effort, kp: 1.2, ki: 2.4}
