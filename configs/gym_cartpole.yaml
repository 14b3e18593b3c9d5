# yaml-language-server: $schema=../schema/hpct.schema.json
# docs/gym/cartpole.md: this hierarchy's figure, numbers and how they were found
name: gym_cartpole
description: >
  Gymnasium's CartPole-v1 balanced for the whole 500-step episode by four proportional
  loops, the paper's inverted-pendulum cascade: cart position sets a cart velocity
  reference, cart velocity sets a pole angle reference (the pole leans the way the cart is
  to go), the angle sets a pole rate reference, and only the pole-rate loop pushes the
  cart (left or right: the env's two actions). See docs/gymnasium.md.
seed: 0
plant:
  backend: gymnasium
  model: CartPole-v1
  params:
    observation:
      - {index: 0, name: cart.x, unit: m}
      - {index: 1, name: cart.vx, unit: m/s}
      - {index: 2, name: pole.angle, unit: rad}     # positive: leaning toward +x
      - {index: 3, name: pole.rate, unit: rad/s}
    action:
      - {name: cart.push, range: [-1.0, 1.0]}       # -1: push left, +1: push right
    discrete: {0: [-1.0], 1: [1.0]}                 # the env's actions: 0 left, 1 right
timing: {physics_dt: 0.02, duration: 10.0}          # one env step = 0.02 s (the env's tau)
levels:                                             # top first
  - name: position
    controllers:
      # output: cart velocity reference (m/s)
      - {name: cart_x, perceive: cart.x, kp: 0.1, limit: 0.5}
  - name: velocity
    linkage: identity
    controllers:
      # output: pole angle reference (rad): lean the way the cart is to speed up
      - {name: cart_vx, perceive: cart.vx, kp: 0.1, limit: 0.1}
  - name: angle
    linkage: identity
    controllers:
      # output: pole rate reference (rad/s)
      - {name: angle, perceive: pole.angle, kp: 10.0}
  - name: rate
    # pushing the cart toward +x turns the pole toward -x: the rate loop perceives the
    # negative rate and takes the negative of the reference above
    linkage: [[-1.0]]
    controllers:
      - {name: rate, perceive: {pole.rate: -1.0}, kp: 10.0, actuator: cart.push}
references: {cart_x: 0.0}
expect:
  - {metric: status, eq: truncated}                 # the time limit, not a fall
  - {metric: plant.episode_steps, eq: 500}
  - {metric: plant.return, ge: 475.0}               # Gymnasium's "solved" threshold
