# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_arc
description: >
  The hexapod walks an arc: forward at 0.2 m/s while turning anticlockwise at 0.4 rad/s,
  a circle of radius vx / yaw_rate = 0.5 m. The tripod swings the lifted feet forward and
  round the footprint centre (`turn: rotate`); the surge controller pulls the body
  forward and the heading controller turns it after the footprint. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    sensing: {stance: sensed}
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/walking.md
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
    gait: {pattern: tripod, period: 0.5, duty: 0.5, step_height: 0.04, start: 2.0,
           turn: rotate, reach: 0.12}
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
  vx: {steps: [[2.0, 0.2]]}
  yaw_rate: {steps: [[2.0, 0.4]]}
metrics:
  plant_window: [6.0, null]               # once the stride has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.turn_radius, ge: 0.4, le: 0.6}         # within 20 % of 0.5 m
  - {metric: plant.max_rel_tilt_deg, lt: 10.0}
