# yaml-language-server: $schema=../schema/hpct.schema.json
name: two_leg
description: >
  The simplified two-leg robot: height and pitch controllers over the two leg-rate
  controllers (m = l = I = 1, k_h = k_p = 1, k = 2). alpha is the linkage entry from the
  height controller to the x-leg controller:
  `--set levels.legs.linkage.matrix.height.x_rate=-0.9`.
seed: 0
plant:
  backend: linear
  model: two_leg
  params: {mass: 1.0, length: 1.0, inertia: 1.0, bound: 1.0}   # bound: leg stroke, m / rad
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 30.0}
levels:
  - name: body
    defaults: {kp: 1.0, settle_band: 0.002}          # band: 2 % of the 0.1 push
    controllers:
      - {name: height, perceive: body.height}
      - {name: pitch, perceive: body.pitch}
  - name: legs
    linkage:
      matrix:                                          # r_x = alpha o_h - o_p, r_y = o_h + o_p
        height: {x_rate: 1.0, y_rate: 1.0}
        pitch: {x_rate: -1.0, y_rate: 1.0}
    defaults: {kp: 2.0}
    controllers:
      - {name: x_rate, perceive: leg_x.rate, actuator: leg_x.force}
      - {name: y_rate, perceive: leg_y.rate, actuator: leg_y.force}
references: {height: 0.0, pitch: 0.0}
disturbances:
  - {kind: displace, target: body.height, at: 1.0, value: 0.1}
  - {kind: displace, target: body.pitch, at: 1.0, value: 0.1}
expect:
  - {metric: status, eq: ok}
  - {metric: controllers.height.settling_time, lt: 4.0, window: [1.0, null]}
  - {metric: controllers.pitch.settling_time, lt: 6.0, window: [1.0, null]}
  - {metric: controllers.height.final_error, lt: 0.001}
  - {metric: controllers.pitch.final_error, lt: 0.001}
