# yaml-language-server: $schema=../schema/hpct.schema.json
name: backhoe4_no_equaliser
description: >
  backhoe4.yaml with its equaliser switched off: gains zero, so three top-level
  controllers (reach, lift, tilt) route their outputs to four joints through the Jacobian
  transpose and nothing holds the spare degree of freedom; a3 - a2 is still perceived, so
  its drift is measured. Same start pose and gains. The arm holds the start pose for about
  1.8 s, then folds and flails with every joint at its torque limit; the run stops at 2.6 s,
  because at 3.0 s, before the traverse would start, it diverges (`--set
  timing.duration=15`: status diverged, joint rate beyond 50 rad/s). See docs/backhoe.md.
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
    initial_deg: [33.15, -85.2, -85.2, 77.24]       # bucket at (2.3, 0.5), -60 deg, a3 = a2
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 2.6}
levels:
  - name: bucket
    controllers:
      - {name: reach, perceive: bucket.reach, kp: 12.0, ki: 36.0}
      - {name: lift, perceive: bucket.lift, kp: 18.0, ki: 54.0}
      - {name: tilt, perceive: bucket.tilt, kp: 30.0, ki: 90.0}
      - {name: equalise23, perceive: {a3: 1.0, a2: -1.0}, kp: 0.0, ki: 0.0}   # off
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
  plant_window: [0.0, null]   # the whole run: it fails while holding the start pose
expect:
  - {metric: status, eq: ok}
  # at first it holds the pose (as backhoe4 does over the same 1.5 s: 3.0 cm, 0.08 deg) ...
  - {metric: plant.path_max_deviation, le: 0.05, window: [0.0, 1.5]}
  - {metric: plant.equalise_max_error_deg, le: 2.0, window: [0.0, 1.5]}
  # ... then folds: a3 - a2 swings through 180 deg, the bucket turns over and the tip
  # leaves the line by metres, with every joint at its torque limit
  - {metric: plant.equalise_max_error_deg, gt: 90.0}
  - {metric: plant.tilt_max_error_deg, gt: 90.0}
  - {metric: plant.path_max_deviation, gt: 1.0}
  - {metric: plant.max_torque_fraction, ge: 1.0}

