# yaml-language-server: $schema=../schema/hpct.schema.json
name: a1_push
description: >
  The standing Unitree A1 of a1.yaml, kicked every 3 s for 30 s: each kick adds 0.5 m/s
  to the body's velocity in a seeded random horizontal direction. It must not fall. See
  docs/urdf.md.
seed: 0
plant:
  backend: pybullet
  model: urdf
  params:
    body: {urdf: a1}
timing: {duration: 33.0}
levels:
  - name: body
    defaults: {kp: 3.0, limit: 1.0}
    controllers:
      - {name: height, perceive: body.height, limit: 0.15, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch}
      - {name: roll, perceive: body.roll}
      - {name: yaw, perceive: body.yaw}
      - {name: surge, perceive: body.surge}
      - {name: sway, perceive: body.sway}
  - name: joints
    linkage:
      pattern: kinematic
      options: {coordinated: [height, pitch, roll, yaw, surge, sway], values: rates,
                threshold: 0.0}
    defaults: {kp: 2.5, ki: 80.0, i_limit: 30.0}
    controllers:
      - {each: "leg*.abduct.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.hip.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.27
disturbances:
  # kicks at t = 3, 6, ..., 30 s: 0.5 m/s added to the body's velocity, seeded direction
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0, until: 30.0}
metrics:
  plant_window: [2.0, null]
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # measured over seeds 0-9: tilt relative to the feet at most 3.1 deg, height RMS at
  # most 2.8 mm (docs/urdf.md)
  - {metric: plant.max_rel_tilt_deg, le: 4.0}
  - {metric: plant.height_rms_error, le: 0.004}
