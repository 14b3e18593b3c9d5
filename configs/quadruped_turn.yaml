# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_turn
description: >
  The quadruped turns in place, anticlockwise at the commanded 0.7 rad/s (40 deg/s),
  trotting: the gait lifts a diagonal pair, swings it anticlockwise about the footprint
  centre and puts it down turned (`turn: rotate`), and the body heading controller turns
  the body after it, held half a step ahead of the footprint (the gait's heading_lead);
  the yaw row moves the front and rear feet along the radius (`yaw_knees`).
  Clockwise: --set 'references.yaw_rate={steps: [[2.0, -0.7]]}'. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
    sensing: {stance: sensed, contact_release: 0.02}   # a lifted foot leaves the odometry sooner
timing: {duration: 15.0}                  # short for CI; 60 s runs in docs/walking.md
levels:                                   # top first
  - name: command
    # stride (m/s, rad/s) = ki * integral of the speed error (odometry is too noisy for kp)
    defaults: {kp: 0.0, ki: 1.0, limit: 1.0}
    # yaw rate only: the odometry's translation noise while trotting round (RMS 0.06 m/s),
    # integrated into a stride by vx and vy loops, walked the body off its spot
    controllers:
      - {name: yaw_rate, perceive: body.ground_yaw_rate, limit: 4.0}
  - name: gait
    linkage:
      matrix:
        yaw_rate: {stride_yaw_rate: 1.0}
    gait: {pattern: trot, period: 0.5, duty: 0.5, step_height: 0.04, start: 2.0,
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
    linkage: {pattern: legged, options: {knees: true, yaw_knees: 0.25},
              jacobian_rows: "leg*.foot.*"}
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
  yaw_rate: {steps: [[2.0, 0.7]]}
metrics:
  plant_window: [6.0, null]               # once the stride has settled
expect:                                   # over the plant window [6 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_yaw_rate_deg, ge: 32.1, le: 48.1}  # >= 30, within 20 % of 40.1
  - {metric: plant.centroid_drift, le: 0.125}             # 0.25 body lengths (0.5 m)
  - {metric: plant.max_rel_tilt_deg, lt: 10.0}
