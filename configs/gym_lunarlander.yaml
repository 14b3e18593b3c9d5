# yaml-language-server: $schema=../schema/hpct.schema.json
# docs/gym/lunarlander.md: this hierarchy's figure, numbers and how they were found
name: gym_lunarlander
description: >
  Gymnasium's LunarLanderContinuous-v3 landed on the pad by two cascades of proportional
  loops. Across: the lander's x position sets a sideways velocity reference, the velocity
  error sets a tilt reference (a tilt to the left makes the main engine push right), the
  tilt sets a turn-rate reference, and the turn-rate loop fires the side engines. Down: the
  height sets a descent-rate reference and the descent-rate loop throttles the main
  engine. See docs/gymnasium.md.
seed: 0
plant:
  backend: gymnasium
  model: LunarLanderContinuous-v3
  params:
    observation:
      - {index: 0, name: lander.x, unit: "1"}        # 0 at the pad, +-1 at the screen edges
      - {index: 1, name: lander.y, unit: "1"}        # 0 at the pad's height
      - {index: 2, name: lander.vx, unit: "1/s"}
      - {index: 3, name: lander.vy, unit: "1/s"}
      - {index: 4, name: lander.angle, unit: rad}     # positive: tilted to the left
      - {index: 5, name: lander.rate, unit: "1/s"}
      - {index: 6, name: leg_left.contact}
      - {index: 7, name: leg_right.contact}
    action:
      - {name: engine.main, range: [-1.0, 1.0]}     # below 0 off, 0 .. 1: 50 % .. 100 %
      - {name: engine.side, range: [-1.0, 1.0]}     # < -0.5 left engine, > 0.5 right engine
timing: {physics_dt: 0.02, duration: 20.0}           # 50 env steps per s; 1000 at most
levels:                                              # top first
  - name: position
    controllers:
      # output: a sideways velocity reference
      - {name: x, perceive: lander.x, kp: 0.5}
  - name: velocity
    linkage: identity
    controllers:
      # output: the tilt reference (through -1 below: tilting left pushes right)
      - {name: vx, perceive: lander.vx, kp: 1.0}
  - name: attitude
    linkage:
      matrix:
        vx: {angle: -1.0}
    controllers:
      # output: a turn-rate reference
      - {name: angle, perceive: lander.angle, kp: 0.5, limit: 0.4}
      # output: a descent-rate reference (its own reference: the pad's height)
      - {name: height, perceive: lander.y, kp: 0.5}
  - name: engines
    linkage:
      matrix:
        angle: {rate: -1.0}
        height: {vy: 1.0}
    controllers:
      # the side engines turn the lander: a positive command turns it clockwise
      - {name: rate, perceive: {lander.rate: -1.0}, kp: 20.0, actuator: engine.side}
      # the main engine's throttle: off below 0, so the bias -1 keeps it off at no error
      - {name: vy, perceive: lander.vy, kp: 10.0, bias: -1.0, actuator: engine.main}
references: {x: 0.0, height: 0.0}
expect:
  - {metric: status, eq: terminated}
  - {metric: plant.final_reward, gt: 50.0}   # +100 for coming to rest, -100 for a crash
  - {metric: plant.return, ge: 200.0}        # Gymnasium's "solved" threshold
