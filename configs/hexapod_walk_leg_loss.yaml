# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_walk_leg_loss
description: >
  The walking hexapod of hexapod_walk.yaml (tripod gait, 0.1 m/s; here a 0.6 s cycle)
  loses its front left leg at t = 10 s. The gait perceives which legs are attached
  (leg<i>.attached) and regroups the five that remain into groups that step in turn, each
  leaving a support polygon around the centroid of the remaining feet. It then moves the
  feet's homes half way under the body and holds the body over the new homes' centre,
  half way from the centroid of the remaining feet to where the body stood on six, so
  that the steps aim where the feet stand. As in hexapod_walk_fast.yaml the odometry weighs
  each support foot by its load and vx feeds its command forward into the stride. It
  walks on at its commanded speed. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    sensing: {stance: sensed, odometry_weights: load}
timing: {duration: 30.0}                  # 60 s runs in docs/walking.md
levels:                                   # top first
  - name: command
    # stride (m/s, rad/s) = ki * integral of the speed error (odometry is too noisy for kp)
    defaults: {kp: 0.0, ki: 1.0, limit: 1.0}
    controllers:
      # as in hexapod_walk_fast.yaml: 0.7 of the command stepped at once, kp damps the
      # overshoot (the load-weighted odometry is quiet enough for it), the integral makes
      # up the rest
      - {name: vx, perceive: body.ground_vx, kp: 0.5, ki: 0.5, feedforward: 0.7}
      - {name: vy, perceive: body.ground_vy}
      - {name: yaw_rate, perceive: body.ground_yaw_rate, limit: 1.5}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    # a 0.6 s tripod: once regrouped, each group's swing lasts 0.3 s (a 0.9 s cycle of
    # three groups), so that the steps are short for the speed
    gait: {pattern: tripod, period: 0.6, duty: 0.5, step_height: 0.05, start: 2.0,
           recover: true, leg_loss: regroup,
           rehome: 0.5}                     # the homes half way under the body
  - name: body
    linkage: {pattern: matching}          # each step target to its foot controller
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
      - {name: yaw, perceive: body.yaw, kp: 8.0}
      - {name: surge, perceive: body.surge, kp: 20.0, ki: 20.0}   # PI: no lag behind a moving footprint
      - {name: sway, perceive: body.sway, kp: 20.0}
      # foot position while stepping, through the leg's jacobian
      - {each: "leg*.foot.*", name: "{sid}", kp: 1500.0, limit: 30.0}
  - name: joints
    linkage: {pattern: legged, options: {knees: true}, jacobian_rows: "leg*.foot.*"}
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
  vx: {steps: [[2.0, 0.1]]}
disturbances:
  - {kind: remove_leg, target: leg0, at: 10.0}
metrics:
  plant_window: [10.0, null]              # walking metrics once the stride has settled
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.legs_removed, eq: 1}
  # from 2 s after the loss within 15 % of the 0.1 m/s command (about 90 % of the speed
  # before the loss; the issue asks 50 %, see docs/walking.md)
  - {metric: plant.mean_vx, ge: 0.085, window: [12.0, null]}
