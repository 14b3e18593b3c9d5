# yaml-language-server: $schema=../schema/hpct.schema.json
name: pendulum_down
description: >
  No swing-up: the controllers of pendulum.yaml (same gains) with the pole started hanging
  straight down (180 deg) and the bob asked to move to +1 m at t = 1 s. The paper: the
  controller "is not able to swing the pendulum up". The cascade's signs assume the pole
  above the cart; hanging, the lean loop feeds back the wrong way and the cart runs away at
  the force limit, dragging the pole, which never balances. The track is 10 km long, so its
  end stops play no part. See docs/pendulum.md.
seed: 0
plant:
  backend: pymunk
  model: cartpole
  params:
    cart_mass: 1.0
    bob_mass: 0.1
    rod_length: 1.0
    rod_mass: 0.0
    track_length: 10000.0
    max_force: 60.0
    friction: 0.0
    initial_angle_deg: 180.0
timing: {physics_dt: 0.001, control_dt: 0.004, duration: 10.0}
levels:                                   # top first
  - name: bob_position
    controllers:
      # output: bob velocity reference (m/s), capped so a long move cannot demand a lean
      # the pole cannot hold; settle_band 0.02 m = 2 % of a 1 m step
      - {name: bob_x, perceive: bob.x, kp: 0.6, limit: 0.6, settle_band: 0.02}
  - name: bob_velocity
    linkage: identity
    controllers:
      # output: lean reference (m); the bob accelerates at about g * lean / rod_length
      - {name: bob_vx, perceive: bob.vx, kp: 0.45}
  - name: lean
    linkage: identity
    controllers:
      # output: -(cart velocity reference) (m/s), see the linkage below
      - {name: lean, perceive: {bob.x: 1, cart.x: -1}, kp: 6.0}
  - name: cart_velocity
    linkage: [[-1.0]]                     # the lean grows when the cart moves the other way
    controllers:
      - {name: cart_vx, perceive: cart.vx, kp: 60.0, actuator: cart.force}
references:
  bob_x: {steps: [[1.0, 1.0]]}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: true}
  - {metric: plant.hit_track_end, eq: false}
  # dragged at about 5.5 g the pole trails at most 55 deg from upright (measured 55.1)
  - {metric: plant.min_angle_deg, gt: 50.0}
  - {metric: plant.final_angle_deg, gt: 90.0}
  # the bob never gets to +1 m: the cart ends 1.95 km the other way
  - {metric: plant.cart_travel, gt: 1000.0}
  - {metric: controllers.bob_x.final_error, gt: 1000.0}
