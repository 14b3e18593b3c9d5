# yaml-language-server: $schema=../schema/hpct.schema.json
name: a1_walk
description: >
  The Unitree A1 of a1.yaml walks at the commanded speed with a trot (diagonal pairs step
  together), the hierarchy of quadruped_walk.yaml: commands, gait (the neutral-point
  landing with a foot-placement loop, a swing that arrives), body controllers of the
  height, attitude and the body's velocity over the ground, and foot controllers,
  joint-rate controllers; the height and attitude rows of the linkage are the `kinematic`
  pattern generated from the URDF, the body's velocities the plant's velocity rows, the
  foot rows the stepping leg's jacobian. See docs/urdf.md.
seed: 0
plant:
  backend: pybullet
  model: urdf
  params:
    body: {urdf: a1}
    # the attitude over the feet where they are down or were last down (a foot that
    # lifts does not tilt the plane; one that lands moves it over 0.1 s), and a foot
    # counts as lifted 20 ms after its load goes (50 ms: the lifting foot, already 2-3 cm
    # up, tilted the plane by up to 5 deg and the attitude loops rocked the body with it)
    sensing: {stance: sensed, odometry_weights: load, plane: footholds,
              foothold_blend: 0.1, contact_release: 0.02}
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
      # PI, limit 0.6: at limit 0.15 the height loop sat at its limit trotting and the
      # body sagged 4.6 cm
      - {name: height, perceive: body.height, ki: 3.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 4.5}
      - {name: roll, perceive: body.roll}
      # the body's velocity over its feet (PI with a feed-forward of the stride): their
      # outputs are body velocities (m/s, rad/s), which the velocity rows of the linkage
      # below turn into the support legs' joint rates; yaw limited at 2.5 rad/s (at 5 a
      # slipping foot's yaw-rate spike wound it up to the limit and the A1 fell turning)
      - {name: yaw, perceive: body.ground_yaw_rate, kp: 0.4, ki: 1.0, feedforward: 1.0,
         limit: 2.5}
      - {name: surge, perceive: body.ground_vx, kp: 0.8, ki: 2.5, feedforward: 1.0, limit: 1.5}
      - {name: sway, perceive: body.ground_vy, kp: 0.8, ki: 0.6, feedforward: 1.0, limit: 1.5}
      - {each: "leg*.foot.*", name: "{sid}", kp: 1500.0, limit: 150.0}
  - name: joints
    linkage:
      pattern: kinematic
      options: {coordinated: [height, pitch, roll], values: rates, threshold: 0.0}
      jacobian_rows: "leg*.foot.*"
      velocity_rows: "body.ground_*"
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
