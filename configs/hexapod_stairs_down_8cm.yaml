# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_stairs_down_8cm
description: >
  The hexapod walks at the commanded 0.1 m/s down a flight of five 8 cm risers and 30 cm
  treads, from the landing it starts on (the first riser 0.8 m ahead) to the ground,
  with the wave gait of hexapod_stairs_up_8cm (one leg at a time, 3.6 s cycle) and 11 cm
  steps (`swing: clear`, `seek`, `sensing.height: feet`). See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    terrain: {kind: stairs, riser: 0.08, tread: 0.3, count: 5, direction: down}
    sensing: {stance: sensed, height: feet}
timing: {duration: 60.0}
levels:                                   # top first
  - name: command
    # stride (m/s, rad/s) = ki * integral of the speed error (odometry is too noisy for kp)
    defaults: {kp: 0.0, ki: 1.0, limit: 1.0}
    controllers:
      - {name: vx, perceive: body.ground_vx}
      - {name: vy, perceive: body.ground_vy}
      - {name: yaw_rate, perceive: body.ground_yaw_rate, limit: 1.5}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    gait: {pattern: wave, period: 3.6, duty: 0.85, step_height: 0.11, start: 2.0,
           swing: clear, seek: true}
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
metrics:
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, le: -0.36}                 # of the 0.4 m the five risers fall
