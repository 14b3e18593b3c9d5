# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_leg_loss_push
description: >
  The standing quadruped loses its front left leg at t = 3 s (as in quadruped_leg_loss.yaml),
  then is kicked every 3 s for 30 s: each kick adds 1 m/s to the body's velocity in a
  seeded random horizontal direction. It stands 5 cm lower than quadruped.yaml (0.25 m):
  at 0.30 m the three-legged stand falls under these kicks. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
timing: {duration: 36.0}                  # physics_dt and control_dt default to 1/240 s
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
  height: 0.25                            # lower than the four-legged 0.30: see the doc
disturbances:
  - {kind: remove_leg, target: leg0, at: 3.0}
  # kicks at t = 6, 9, ..., 33 s: 30 s of kicks on three legs
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 1.0, axes: [0, 1], start: 6.0, until: 35.0}
metrics:
  plant_window: [2.0, null]
expect:                                   # on seeds 0-9 (docs/walking.md)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.legs_removed, eq: 1}
  - {metric: plant.max_height_error, le: 0.03}          # measured 0.023 m on every seed
