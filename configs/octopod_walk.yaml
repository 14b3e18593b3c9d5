# yaml-language-server: $schema=../schema/hpct.schema.json
name: octopod_walk
description: >
  The paper's walking robot: an eight-legged robot stands up, then walks forward at the commanded
  0.1 m/s with a ripple gait (a back-to-front wave on each side, the sides half a cycle apart). Four levels: the commands (vx, vy, yaw_rate, compared with
  the body's velocity over the ground sensed from the stance feet) set the stride of a gait
  level; the gait sends stepping feet along arcs and switches each leg between supporting
  the body and stepping by rewriting the linkage below; six body controllers act through
  the supporting legs (the `legged` 1/0/-1 pattern) and three foot controllers per leg
  through the stepping leg's jacobian; joint-rate controllers set the torques.
  See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 8, start_height: 0.18}
    sensing: {stance: sensed}
timing: {duration: 30.0}                  # 60 s runs in docs/walking.md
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
    gait: {pattern: ripple, period: 1.0, duty: 0.75, step_height: 0.05, start: 2.0}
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
  plant_window: [10.0, null]              # walking metrics once the stride has settled
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.085, le: 0.115}      # within 15 % of the 0.1 m/s command
  - {metric: plant.lateral_drift, lt: 0.1}             # under 5 % of the ~2 m walked
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
