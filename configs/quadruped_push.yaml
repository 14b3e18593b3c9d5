# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_push
description: >
  The standing quadruped of quadruped.yaml, kicked every 3 s for 30 s: each kick adds
  1 m/s to the body's velocity in a seeded random horizontal direction. It must not fall.
  See docs/legged.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
timing: {duration: 33.0}                  # physics_dt and control_dt default to 1/240 s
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
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
disturbances:
  # kicks at t = 3, 6, ..., 30 s
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 1.0, axes: [0, 1], start: 3.0, until: 30.0}
metrics:
  plant_window: [2.0, null]   # plant.height_rms_error etc. after the rise
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: controllers.height.settling_time, lt: 2.0, window: [0.0, 3.0]}
