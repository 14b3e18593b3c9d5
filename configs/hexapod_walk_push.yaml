# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_walk_push
description: >
  The walking hexapod of hexapod_walk.yaml (tripod gait, 0.1 m/s) kicked every 3 s: each
  kick adds 0.5 m/s to the body's velocity in a seeded random horizontal direction. It
  must not fall and must keep walking. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    sensing: {stance: sensed}
timing: {duration: 30.0}                  # 60 s runs over seeds 0-9 in docs/walking.md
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
    gait: {pattern: tripod, period: 0.8, duty: 0.5, step_height: 0.05, start: 2.0,
           recover: true}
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
disturbances:
  # kicks at t = 3, 6, 9, ... s, to the end of the run
  - kind: velocity
    target: body
    random: {every: 3.0, magnitude: 0.5, axes: [0, 1], start: 3.0}
metrics:
  plant_window: [10.0, null]              # walking metrics once the stride has settled
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.075}                 # 70 % of the unpushed 0.107 m/s
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
