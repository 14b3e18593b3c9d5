# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_rough
description: >
  The quadruped on seeded rough ground (a heightfield with heights uniform in +-4 cm on a
  15 cm grid; `--seed` draws another field) rises from its crouch and is then nudged every
  3 s by a 0.5 m/s kick in a random horizontal direction. The body holds itself level
  relative to the plane of its feet (which itself tilts with the ground under them, up to
  about 5 degrees) and does not fall. See docs/legged.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
    terrain: {kind: rough, amplitude: 0.04, cell: 0.15}
timing: {duration: 20.0}                 # physics_dt and control_dt default to 1/240 s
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
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0, until: 18.0}
metrics:
  plant_window: [2.0, null]   # plant.height_rms_error etc. after the rise
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # tilt relative to the plane of the feet within 3 deg from 2 s on, kicks included
  - {metric: plant.max_rel_tilt_deg, le: 3.0}
  - {metric: controllers.pitch.max_abs_error, le: 0.05236, window: [2.0, null]}
  - {metric: controllers.roll.max_abs_error, le: 0.05236, window: [2.0, null]}
  - {metric: plant.height_rms_error, le: 0.01}
