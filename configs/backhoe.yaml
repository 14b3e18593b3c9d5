# yaml-language-server: $schema=../schema/hpct.schema.json
name: backhoe
description: >
  The paper's backhoe excavator: a 3-joint arm (boom, dipper, bucket) on pymunk with torque
  actuators. Top level: bucket reach, lift and tilt; bottom level: one joint-rate
  controller per joint. The linkage between them is the arm's Jacobian d(reach, lift,
  tilt)/d(joint angles), re-evaluated every tick, so the routing follows the configuration.
  The operator drives the bucket 2 m straight out along lift = 0.5 m at 0.25 m/s with the
  bucket held at -60 deg. See docs/backhoe.md.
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
    initial_deg: [34.12, -127.93, 33.81]     # the bucket at (2.3, 0.5), tilt -60 deg
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 15.0}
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
  # 2 m at 0.25 m/s, easing in and out over 1.5 s (raised-cosine speed profile)
  reach: {move: {start: 3.0, from: 2.3, to: 4.3, speed: 0.25, ease: 1.5}}
  lift: 0.5
  tilt: -1.0471976                           # -60 deg
metrics:
  plant_window: [3.0, null]   # path and tilt metrics against the reach, lift and tilt references
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.01}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  - {metric: plant.dlift_djoint2_min, gt: 0.0}     # the dipper stays on one side of vertical
  - {metric: controllers.reach.final_error, lt: 0.005}
