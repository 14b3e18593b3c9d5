# yaml-language-server: $schema=../schema/hpct.schema.json
name: pendulum_tilt
description: >
  The pendulum controllers of configs/pendulum.yaml (same gains), started with the pole
  10 degrees off upright and everything at rest; the bob is to return to x = 0. For the
  nonlinear regime: `--set plant.params.initial_angle_deg=45`.
seed: 0
plant:
  backend: pymunk
  model: cartpole
  params:
    cart_mass: 1.0
    bob_mass: 0.1
    rod_length: 1.0
    rod_mass: 0.0
    track_length: 20.0
    max_force: 60.0
    initial_angle_deg: 10.0
timing: {physics_dt: 0.001, control_dt: 0.004, duration: 10.0}
levels:                                   # top first
  - name: bob_position
    controllers:
      - {name: bob_x, perceive: bob.x, kp: 0.6, limit: 0.6, settle_band: 0.02}
  - name: bob_velocity
    linkage: identity
    controllers:
      - {name: bob_vx, perceive: bob.vx, kp: 0.45}
  - name: lean
    linkage: identity
    controllers:
      - {name: lean, perceive: {bob.x: 1, cart.x: -1}, kp: 6.0}
  - name: cart_velocity
    linkage: [[-1.0]]
    controllers:
      - {name: cart_vx, perceive: cart.vx, kp: 60.0, actuator: cart.force}
references:
  bob_x: 0.0
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # back within 2 cm of x = 0 (and staying there) within 6 s of the start
  - {metric: controllers.bob_x.settling_time, lt: 6.0}
  - {metric: plant.final_angle_deg, gt: -0.5}
  - {metric: plant.final_angle_deg, lt: 0.5}
