# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_walk_fast
description: >
  hexapod_walk at half a body length per second: the same four levels, walking forward at
  the commanded 0.25 m/s with a faster tripod (0.5 s cycle, 4 cm steps). The odometry
  weighs each support foot by its sensed load, so a foot being lifted (still counted in
  contact by the switch's debounce) does not bias it; the commands feed part of their
  reference forward into the stride and correct the rest from the odometry, so a change of
  command is stepped at once; a stiffer surge controller lets the body keep up; and a
  swing runs on its own clock. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    sensing: {stance: sensed, odometry_weights: load}
timing: {duration: 30.0}                  # 60 s runs in docs/walking.md
levels:                                   # top first
  - name: command
    # stride (m/s, rad/s) = feedforward x the command + ki x the integral of the speed
    # error: the command is stepped at once and the loop corrects the rest
    defaults: {kp: 0.0, ki: 1.0, feedforward: 1.0, limit: 1.0}
    controllers:
      # a stride of 0.085 walks about 0.1 m/s, 0.25 about 0.25: 0.7 of the command is
      # stepped at once, kp damps the overshoot (the load-weighted odometry is quiet
      # enough for it), the integral makes up the rest
      - {name: vx, perceive: body.ground_vx, kp: 0.5, ki: 0.5, feedforward: 0.7}
      - {name: vy, perceive: body.ground_vy}
      # its integral is the heading error: ki is the heading hold's gain (1/s)
      - {name: yaw_rate, perceive: body.ground_yaw_rate, limit: 1.5}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    gait: {pattern: tripod, period: 0.5, duty: 0.5, step_height: 0.04, start: 2.0,
           timed_swing: true}               # a swing is not held mid-air while a leg waits
  - name: body
    linkage: {pattern: matching}          # each step target to its foot controller
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
      - {name: yaw, perceive: body.yaw, kp: 8.0}
      # PI: no lag behind a moving footprint; stiffer than hexapod_walk's 20/20 so the body
      # catches up within a cycle, and allowed 4 rad/s (2 caps the speed near 0.29 m/s)
      - {name: surge, perceive: body.surge, kp: 30.0, ki: 40.0, limit: 4.0}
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
  vx: {steps: [[2.0, 0.25]]}
metrics:
  plant_window: [10.0, null]              # walking metrics once the stride has settled
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.2125, le: 0.2875}    # within 15 % of the 0.25 m/s command
  - {metric: plant.lateral_drift, lt: 0.25}            # under 5 % of the ~5 m walked
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
