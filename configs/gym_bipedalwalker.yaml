# yaml-language-server: $schema=../schema/hpct.schema.json
name: gym_bipedalwalker
description: >
  Gymnasium's BipedalWalker-v3 held up by a three-level hierarchy: the hull's pitch (led by
  its rate) sets how far both hips turn together, the hull's bounce sets how far both
  knees bend, each joint's angle loop holds the stance asked of it on top of its own
  reference (the legs apart, the knees bent), and joint-rate loops drive the four motors.
  It stands; it does not walk (there is no gait level for this plant yet): see
  docs/gymnasium.md for the numbers and the goal.
seed: 0
plant:
  backend: gymnasium
  model: BipedalWalker-v3
  params:
    observation:
      - {index: 0, name: hull.pitch, unit: rad}
      - {index: 1, name: hull.rate, unit: "1"}
      - {index: 2, name: hull.vx, unit: "1"}
      - {index: 3, name: hull.vy, unit: "1"}
      - {index: 4, name: hip_1.angle, unit: rad}
      - {index: 5, name: hip_1.rate, unit: "1"}
      - {index: 6, name: knee_1.angle, unit: rad}  # the knee's angle + 1
      - {index: 7, name: knee_1.rate, unit: "1"}
      - {index: 8, name: leg_1.contact}
      - {index: 9, name: hip_2.angle, unit: rad}
      - {index: 10, name: hip_2.rate, unit: "1"}
      - {index: 11, name: knee_2.angle, unit: rad}
      - {index: 12, name: knee_2.rate, unit: "1"}
      - {index: 13, name: leg_2.contact}
      - {slice: [14, 24], name: "lidar.{i}"}
    action:
      - {name: hip_1.torque}
      - {name: knee_1.torque}
      - {name: hip_2.torque}
      - {name: knee_2.torque}
    attributes: {hull_x: hull.position.x}           # the course runs from 4.7 to 88.7
timing: {physics_dt: 0.02, duration: 32.0}           # 50 env steps per s; 1600 at most
levels:                                              # top first
  - name: body
    controllers:
      # output: how far both hips turn together (rad); the perception leads the pitch
      # by its rate, so the loop damps the hull's rocking
      - {name: pitch, perceive: {hull.pitch: 1.0, hull.rate: 1.7}, kp: 1.0, limit: 0.5}
      # output: how far both knees bend (rad) against the hull's bouncing
      - {name: bounce, perceive: hull.vy, kp: 1.0}
  - name: joints
    linkage:
      matrix:
        pitch: {hip_1: -1.0, hip_2: -1.0}
        bounce: {knee_1: 3.75, knee_2: 3.75}
    controllers:
      - {name: hip_1, perceive: hip_1.angle, kp: 3.6}
      - {name: knee_1, perceive: knee_1.angle, kp: 16.0}
      - {name: hip_2, perceive: hip_2.angle, kp: 3.6}
      - {name: knee_2, perceive: knee_2.angle, kp: 16.0}
  - name: rates
    linkage: identity
    controllers:
      - {name: hip_1_rate, perceive: hip_1.rate, kp: 0.25, actuator: hip_1.torque}
      - {name: knee_1_rate, perceive: knee_1.rate, kp: 0.25, actuator: knee_1.torque}
      - {name: hip_2_rate, perceive: hip_2.rate, kp: 0.25, actuator: hip_2.torque}
      - {name: knee_2_rate, perceive: knee_2.rate, kp: 0.25, actuator: knee_2.torque}
references: {pitch: 0.0, bounce: 0.0, hip_1: 0.5, hip_2: -0.5, knee_1: 0.5, knee_2: 0.5}
expect:
  - {metric: status, eq: truncated}                  # 1600 steps without a fall
  - {metric: plant.final_reward, gt: -100.0}         # -100: the hull touched the ground
