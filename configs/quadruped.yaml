# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped
description: >
  The paper's legged robot on pybullet: a 10 kg quadruped rises from a crouch (0.18 m) to
  0.30 m and holds its body still. Six body controllers (height, pitch, roll, yaw, surge,
  sway) set joint-rate references through the `legged` linkage (1/0/-1, uniform in leg
  pairs); twelve PI joint-rate controllers set the joint torques. Try
  `--set plant.params.body.legs=6` (or 8, 10, 12). See docs/legged.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
timing: {duration: 8.0}                 # physics_dt and control_dt default to 1/240 s
levels:                                   # top first
  - name: body
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
      - {name: yaw, perceive: body.yaw, kp: 8.0}
      - {name: surge, perceive: body.surge, kp: 20.0}
      - {name: sway, perceive: body.sway, kp: 20.0}
  - name: joints
    linkage: {pattern: legged, options: {knees: true}}
    # rate loops: torque = kp (r - rate) + ki * integral; kp well under 2 I / dt. Each
    # perceives its joint's rate sensor corrected, slower than 10 ms, by the rate of change
    # of its encoder angle (rate_of): a rate sensor's noise, integrated, would make the
    # joints wander; the encoder's does not accumulate (docs/robustness.md)
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0, rate_blend: 0.01}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", rate_of: "{stem}.angle",
         actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", rate_of: "{stem}.angle",
         actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", rate_of: "{stem}.angle",
         actuator: "{stem}.torque"}
references:
  height: 0.30
metrics:
  plant_window: [2.0, null]   # plant.height_rms_error etc. against the references, from 2 s
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # rises to within 5 mm of 0.30 m in under 2 s
  - {metric: controllers.height.settling_time, lt: 2.0}
  # then holds: height RMS error <= 5 mm, pitch and roll (relative to the feet) within 1 deg
  - {metric: plant.height_rms_error, le: 0.005}
  - {metric: controllers.height.rms_error, le: 0.005, window: [2.0, null]}
  - {metric: controllers.pitch.max_abs_error, le: 0.01745, window: [2.0, null]}
  - {metric: controllers.roll.max_abs_error, le: 0.01745, window: [2.0, null]}
