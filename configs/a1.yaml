# yaml-language-server: $schema=../schema/hpct.schema.json
name: a1
description: >
  Unitree A1 from the URDF that comes with pybullet: it rises from its folded rest pose to
  0.27 m and holds its body still. Six body controllers set joint-rate references through
  the `kinematic` linkage (generated from the URDF's kinematics at the standing pose);
  twelve PI joint-rate controllers set the joint torques. See docs/urdf.md.
seed: 0
plant:
  backend: pybullet
  model: urdf
  params:
    body: {urdf: a1}
timing: {duration: 8.0}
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
metrics:
  plant_window: [2.0, null]
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # rises to within 5 mm of its standing height in under 2.5 s, then holds: height RMS
  # error <= 5 mm, pitch and roll (relative to the feet) within 1 deg
  - {metric: controllers.height.settling_time, lt: 2.5}
  - {metric: plant.height_rms_error, le: 0.005}
  - {metric: controllers.pitch.max_abs_error, le: 0.01745, window: [2.0, null]}
  - {metric: controllers.roll.max_abs_error, le: 0.01745, window: [2.0, null]}
