# yaml-language-server: $schema=../schema/hpct.schema.json
name: pendulum
description: >
  The paper's inverted pendulum on pymunk: four proportional controllers move the bob of a
  cart-pole to +1 m, then to -1 m, with a push on the bob in between. Bob position sets a
  bob velocity reference, bob velocity sets a lean (bob.x - cart.x) reference, lean sets a
  cart velocity reference (through -1: moving the cart right leans the pole left), cart
  velocity sets the force. See docs/pendulum.md.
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
    friction: 0.0
    initial_angle_deg: 0.0
timing: {physics_dt: 0.001, control_dt: 0.004, duration: 24.0}
levels:                                   # top first
  - name: bob_position
    controllers:
      # output: bob velocity reference (m/s), capped so a long move cannot demand a lean
      # the pole cannot hold; settle_band 0.02 m = 2 % of a 1 m step
      - {name: bob_x, perceive: bob.x, kp: 0.6, limit: 0.6, settle_band: 0.02}
  - name: bob_velocity
    linkage: identity
    controllers:
      # output: lean reference (m); the bob accelerates at about g * lean / rod_length.
      # The perceived velocity is corrected, slower than 0.2 s, by the rate of change of
      # bob.x (rate_of): a noisy velocity sensor then does not make the bob wander; without
      # noise it is the velocity itself (docs/robustness.md, issue 31 acceptance 3)
      - {name: bob_vx, perceive: bob.vx, kp: 0.45, rate_of: bob.x, rate_blend: 0.2}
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
  bob_x: {steps: [[1.0, 1.0], [15.0, -1.0]]}
disturbances:
  - {kind: impulse, target: bob, at: 9.0, value: [0.05, 0.0]}   # 0.5 m/s on a 0.1 kg bob
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.max_angle_deg, lt: 30.0}
  - {metric: plant.hit_track_end, eq: false}
  # the step to +1 m at t = 1 settles (within 2 cm) in at most 6 s
  - {metric: controllers.bob_x.settling_time, le: 6.0, window: [0.0, 9.0]}
  # the push at t = 9 is recovered (back within 2 cm) before the next step
  - {metric: controllers.bob_x.settling_time, lt: 5.9, window: [9.0, 14.9]}
  # the step to -1 m at t = 15 settles (within 2 cm) in at most 6 s
  - {metric: controllers.bob_x.settling_time, le: 6.0, window: [14.0, null]}
  - {metric: controllers.bob_x.final_error, lt: 0.02}
