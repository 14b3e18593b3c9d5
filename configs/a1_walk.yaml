# yaml-language-server: $schema=../schema/hpct.schema.json
name: a1_walk
description: >
  The Unitree A1 of a1.yaml walks at the commanded speed with a trot (diagonal pairs step
  together), the hierarchy of quadruped_walk.yaml: commands, gait (the neutral-point
  landing with a foot-placement loop, a swing that arrives), body controllers of the
  height, attitude and the body's velocity over the ground, and foot controllers,
  joint-rate controllers; the body rows of the linkage are the `kinematic` pattern
  generated from the URDF, the foot rows the stepping leg's jacobian. See docs/urdf.md.
seed: 0
plant:
  backend: pybullet
  model: urdf
  params:
    body: {urdf: a1}
    sensing: {stance: sensed, odometry_weights: load}
timing: {duration: 30.0}                  # 60 s runs in docs/urdf.md
levels:                                   # top first
  - name: command
    # the stride is the command; yaw_rate integrates the gyro's rate error (heading hold)
    defaults: {kp: 0.0, feedforward: 1.0, limit: 2.0}
    controllers:
      - {name: vx, perceive: body.ground_vx}
      - {name: vy, perceive: body.ground_vy}
      - {name: yaw_rate, perceive: body.gyro_yaw_rate, ki: 3.0, limit: 3.0}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    gait: {pattern: trot, period: 0.4, duty: 0.5}
  - name: body
    linkage: {pattern: matching}          # each step target to its foot controller
    defaults: {kp: 3.0, limit: 1.0}
    controllers:
      - {name: height, perceive: body.height, limit: 0.15, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch}
      - {name: roll, perceive: body.roll}
      - {name: yaw, perceive: body.yaw}
      # the body's velocity over its feet (PI, the stride fed forward)
      - {name: surge, perceive: body.ground_vx, ki: 10.0, feedforward: 1.0, limit: 20.0}
      - {name: sway, perceive: body.ground_vy, ki: 2.0, feedforward: 1.0, limit: 20.0}
      - {each: "leg*.foot.*", name: "{sid}", kp: 1500.0, limit: 150.0}
  - name: joints
    linkage:
      pattern: kinematic
      options: {coordinated: [height, pitch, roll, yaw, surge, sway], values: rates,
                threshold: 0.0}
      jacobian_rows: "leg*.foot.*"
    defaults: {kp: 2.5, ki: 80.0, i_limit: 30.0}
    controllers:
      - {each: "leg*.abduct.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.hip.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.27
  vx: {steps: [[2.0, 0.1]]}
metrics:
  plant_window: [10.0, null]              # walking metrics once the stride has settled
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.1}
