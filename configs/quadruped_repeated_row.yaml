# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_repeated_row
description: >
  The standing quadruped of quadruped.yaml with its linkage written out and roll's row
  copied into yaw's, so two body controllers act on the same combination of joints (paper:
  every body loop can be controlled at once only if no two rows act on the same joints).
  The body is twisted by 3 rad/s about the vertical at t = 3 s. With the shipped linkage
  the twist is undone; here nothing turns the body back, and the yaw controller's output,
  sent along the roll row, rolls the body until roll's output cancels it (15 roll error +
  8 yaw error = 0). `hpct validate --show` warns about the two rows. See docs/legged.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
timing: {duration: 8.0}
levels:                                   # top first
  - name: body
    defaults: {limit: 2.0}
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
      - {name: yaw, perceive: body.yaw, kp: 8.0}
      - {name: surge, perceive: body.surge, kp: 20.0}
      - {name: sway, perceive: body.sway, kp: 20.0}
  - name: joints
    # the legged pattern's rows (hpct validate --show configs/quadruped.yaml), except yaw
    linkage:
      matrix:
        height: {leg0_pitch: -1, leg1_pitch: -1, leg2_pitch: -1, leg3_pitch: -1,
                 leg0_knee: 1, leg1_knee: 1, leg2_knee: 1, leg3_knee: 1}
        pitch: {leg0_pitch: 1, leg1_pitch: 1, leg2_pitch: -1, leg3_pitch: -1,
                leg0_knee: -1, leg1_knee: -1, leg2_knee: 1, leg3_knee: 1}
        roll: {leg0_pitch: -1, leg1_pitch: 1, leg2_pitch: -1, leg3_pitch: 1}
        yaw: {leg0_pitch: -1, leg1_pitch: 1, leg2_pitch: -1, leg3_pitch: 1}   # roll's row
        surge: {leg0_yaw: 1, leg1_yaw: -1, leg2_yaw: 1, leg3_yaw: -1}
        sway: {leg0_knee: -1, leg1_knee: 1, leg2_knee: -1, leg3_knee: 1}
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
disturbances:
  - {kind: velocity, target: body.angular, at: 3.0, value: [0.0, 0.0, 3.0]}
metrics:
  plant_window: [2.0, null]
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: controllers.height.settling_time, lt: 2.0, window: [0.0, 3.0]}   # the rise
  # the twist stays: yaw error 2.8 mrad at the end (quadruped.yaml, same twist: 0.01 mrad)
  - {metric: controllers.yaw.final_error, gt: 0.002}
  # and becomes a roll of 8/15 of it (1.5 mrad; quadruped.yaml: 0)
  - {metric: controllers.roll.final_error, gt: 0.001}
  - {metric: controllers.roll.final_error, lt: 0.002}
