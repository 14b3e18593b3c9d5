# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_leg_loss
description: >
  The standing quadruped loses its front left leg at t = 3 s (the leg goes limp, loses its
  collision shape and nearly all its mass). The footprint centre moves to the centroid of
  the three remaining feet, so the surge and sway controllers carry the body over the new
  support triangle. It keeps standing for 20 s. See docs/legged.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
timing: {duration: 23.0}                 # physics_dt and control_dt default to 1/240 s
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
    # rate loops: torque = kp (r - rate) + ki * integral; kp well under 2 I / dt
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
disturbances:
  - {kind: remove_leg, target: leg0, at: 3.0}
metrics:
  plant_window: [2.0, null]   # plant.height_rms_error etc. after the rise
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.legs_removed, eq: 1}
  # from 2 s to the end (20 s after the loss) the height stays within 3 cm of 0.30 m
  - {metric: plant.max_height_error, le: 0.03}
