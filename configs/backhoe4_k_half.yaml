# yaml-language-server: $schema=../schema/hpct.schema.json
name: backhoe4_k_half
description: >
  backhoe4.yaml with the general equaliser a3 - k a2 = 0 at k = 0.5 instead of 1: the
  third joint's exterior angle is held at 0.5 times the second's. The start pose has the
  bucket where backhoe4's has it ((2.3, 0.5), -60 deg) with a3 = 0.5 a2, so the equaliser
  starts satisfied. Same gains and traverse. See docs/backhoe.md.
seed: 0
plant:
  backend: pymunk
  model: arm
  params:
    n: 4
    lengths: [2.5, 1.2, 1.2, 0.7]                   # m
    masses: [50.0, 24.0, 24.0, 20.0]                # kg
    base: [0.0, 1.5]
    torque_limits: [10000.0, 3300.0, 1300.0, 200.0]  # N m, about 3 x the worst gravity torque
    initial_deg: [44.627, -104.069, -52.034, 51.476]  # bucket at (2.3, 0.5), -60 deg, a3 = 0.5 a2
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 15.0}
levels:
  - name: bucket
    controllers:
      - {name: reach, perceive: bucket.reach, kp: 12.0, ki: 36.0}
      - {name: lift, perceive: bucket.lift, kp: 18.0, ki: 54.0}
      - {name: tilt, perceive: bucket.tilt, kp: 30.0, ki: 90.0}
      - {name: equalise23, perceive: {a3: 1.0, a2: -0.5}, kp: 60.0, ki: 180.0}
  - name: joint_rate
    linkage: {kind: jacobian, update_every: 1, normalize: rows}
    controllers:                                    # output: effort (fraction of the limit)
      - {name: boom, perceive: joint1.rate, actuator: joint1.effort, kp: 0.5, ki: 1.0}
      - {name: dipper1, perceive: joint2.rate, actuator: joint2.effort, kp: 4.0, ki: 8.0}
      - {name: dipper2, perceive: joint3.rate, actuator: joint3.effort, kp: 1.0, ki: 2.0}
      - {name: bucket_joint, perceive: joint4.rate, actuator: joint4.effort, kp: 4.0, ki: 8.0}
references:
  reach: {move: {start: 3.0, from: 2.3, to: 4.3, speed: 0.25, ease: 1.5}}  # as in backhoe.yaml
  lift: 0.5
  tilt: -1.0471976                                  # -60 deg
  equalise23: 0.0
metrics:
  plant_window: [3.0, null]   # path, tilt and equaliser metrics against their references
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.01}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  - {metric: plant.equalise_max_error_deg, le: 1.0}
  - {metric: controllers.reach.final_error, lt: 0.005}
