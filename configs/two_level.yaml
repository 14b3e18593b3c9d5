# yaml-language-server: $schema=../schema/hpct.schema.json
name: two_level
description: >
  Position over velocity over force on a unit point mass (the paper's two-level analysis).
  rho = k'/(m k) is the velocity gain here (m = 1, k = 1): `--set levels.velocity.defaults.kp=8`.
seed: 0
plant:
  backend: linear
  model: point_mass
  params: {mass: 1.0}
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 12.0}
levels:                              # top first
  - name: position
    controllers:
      - {name: x, perceive: mass.x, kp: 1.0}          # k
  - name: velocity
    linkage: identity
    defaults: {kp: 4.0}                                  # k' = rho * m * k
    controllers:
      - {name: vx, perceive: mass.vx, actuator: mass.force}
references:
  x: {steps: [[1.0, 1.0]]}
expect:
  - {metric: status, eq: ok}
  - {metric: controllers.x.settling_time, lt: 3.5}
  - {metric: controllers.x.final_error, lt: 0.001}
