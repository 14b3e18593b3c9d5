# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_noisy_linkage
description: >
  The quadruped with three randomly chosen entries of its 6 x 12 linkage replaced by
  uniform(-1, 1) values (seeded: `--seed N` draws another linkage). It still rises and
  stands. See docs/legged.md.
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
    linkage: {pattern: legged, options: {knees: true}, noise: {replace: 3}}
    # rate loops: torque = kp (r - rate) + ki * integral; kp well under 2 I / dt
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
metrics:
  plant_window: [3.0, null]   # plant.height_rms_error etc. after the rise
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # stands: no fall, height within 1 cm RMS of 0.30 m after 3 s, body within 5 deg of the
  # plane of its feet
  - {metric: plant.height_rms_error, le: 0.01}
  - {metric: plant.max_rel_tilt_deg, le: 5.0}
