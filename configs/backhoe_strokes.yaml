# yaml-language-server: $schema=../schema/hpct.schema.json
name: backhoe_strokes
description: >
  The backhoe of backhoe.yaml doing what an operator does at the face: a 1 m down stroke
  and the up stroke back, straight along reach = 3.0 m at 0.25 m/s, the bucket held at
  -60 deg. The linkage, the controllers and their gains are those of backhoe.yaml. See
  docs/backhoe.md.
seed: 0
plant:
  backend: pymunk
  model: arm
  params:
    n: 3
    lengths: [2.5, 1.8, 0.7]                 # boom, dipper, bucket (m)
    masses: [50.0, 36.0, 20.0]               # kg
    base: [0.0, 1.5]                         # boom pivot (m)
    torque_limits: [8000.0, 2200.0, 200.0]   # N m, about 3 x the worst gravity torque
    initial_deg: [32.04, -104.89, 12.85]     # the bucket at (3.0, 0.5), tilt -60 deg
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 18.0}
levels:                                      # top first
  - name: bucket
    controllers:
      # outputs: velocity demands in task space, spread over the joints by the Jacobian
      - {name: reach, perceive: bucket.reach, kp: 12.0, ki: 36.0}
      - {name: lift, perceive: bucket.lift, kp: 18.0, ki: 54.0}
      - {name: tilt, perceive: bucket.tilt, kp: 30.0, ki: 90.0}
  - name: joint_rate
    # entry (i, j) = d(perception i)/d(joint j) at the current angles; each row scaled to
    # unit max-abs so the loop gain does not grow with the reach
    linkage: {kind: jacobian, update_every: 1, normalize: rows}
    controllers:
      # output: effort, the fraction of the joint's torque limit (see docs/backhoe.md for
      # why the three gains differ)
      - {name: boom, perceive: joint1.rate, actuator: joint1.effort, kp: 0.5, ki: 1.0}
      - {name: dipper, perceive: joint2.rate, actuator: joint2.effort, kp: 6.0, ki: 12.0}
      - {name: bucket_joint, perceive: joint3.rate, actuator: joint3.effort, kp: 4.0, ki: 8.0}
references:
  reach: 3.0
  # down 1 m and back up at 0.25 m/s, easing in and out over 1.5 s
  lift:
    move:
      - {start: 3.0, from: 0.5, to: -0.5, speed: 0.25, ease: 1.5}
      - {start: 10.5, from: -0.5, to: 0.5, speed: 0.25, ease: 1.5}
  tilt: -1.0471976                           # -60 deg
metrics:
  plant_window: [3.0, null]   # path and tilt metrics against the reach, lift and tilt references
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.01}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  - {metric: controllers.lift.final_error, lt: 0.005}
