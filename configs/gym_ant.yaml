# yaml-language-server: $schema=../schema/hpct.schema.json
name: gym_ant
description: >
  Gymnasium's Ant-v5 (MuJoCo's quadruped) trotting by a hierarchy like the legged robot's:
  the body's height over the four ankles, eight joint-angle loops whose references are a
  trot (diagonal legs together, each hip swinging +-0.4 rad at 2 Hz, each ankle lifting a
  quarter period ahead), and eight joint-rate loops driving the motors. The gait is timed
  by its references, not sensed, and it does not carry the ant forward: it shuffles in
  place for the 1000 steps (mean forward speed -0.15 to 0.12 m/s on seeds 0-9), never
  unhealthy. The goal, 0.5 m/s, is not reached: see docs/gymnasium.md.
seed: 0
plant:
  backend: gymnasium
  model: Ant-v5
  params:
    include_cfrc_ext_in_observation: false      # 27 components: no contact forces
    observation:
      - {index: 0, name: torso.z, unit: m}
      - {index: 13, name: torso.vx, unit: m/s}
      - {index: 5, name: hip_1.angle, unit: rad}
      - {index: 6, name: ankle_1.angle, unit: rad}
      - {index: 7, name: hip_2.angle, unit: rad}
      - {index: 8, name: ankle_2.angle, unit: rad}
      - {index: 9, name: hip_3.angle, unit: rad}
      - {index: 10, name: ankle_3.angle, unit: rad}
      - {index: 11, name: hip_4.angle, unit: rad}
      - {index: 12, name: ankle_4.angle, unit: rad}
      - {index: 19, name: hip_1.rate, unit: rad/s}
      - {index: 20, name: ankle_1.rate, unit: rad/s}
      - {index: 21, name: hip_2.rate, unit: rad/s}
      - {index: 22, name: ankle_2.rate, unit: rad/s}
      - {index: 23, name: hip_3.rate, unit: rad/s}
      - {index: 24, name: ankle_3.rate, unit: rad/s}
      - {index: 25, name: hip_4.rate, unit: rad/s}
      - {index: 26, name: ankle_4.rate, unit: rad/s}
    action:                                     # the env's actuator order
      - {name: hip_4.torque, index: 0}
      - {name: ankle_4.torque, index: 1}
      - {name: hip_1.torque, index: 2}
      - {name: ankle_1.torque, index: 3}
      - {name: hip_2.torque, index: 4}
      - {name: ankle_2.torque, index: 5}
      - {name: hip_3.torque, index: 6}
      - {name: ankle_3.torque, index: 7}
    info: [x_velocity]
timing: {physics_dt: 0.05, duration: 50.0}       # 5 MuJoCo steps of 0.01 s per env step
levels:                                           # top first
  - name: body
    controllers:
      # output: how far the ankles push down (rad), on each leg's own sign
      - {name: height, perceive: torso.z, kp: 0.5, limit: 0.1}
  - name: joints
    linkage:
      matrix:
        height: {ankle_1: 1.0, ankle_2: -1.0, ankle_3: -1.0, ankle_4: 1.0}
    controllers:
      - {each: "*.angle", name: "{stem}", kp: 20.0}
  - name: rates
    linkage: identity
    controllers:
      - {each: "*.rate", name: "{stem}_rate", kp: 0.1, actuator: "{stem}.torque"}
references:
  height: 0.6
  hip_1: {sine: {amplitude: 0.4, period: 0.5, phase: 0.000000}}
  hip_2: {sine: {amplitude: 0.4, period: 0.5, phase: 3.141593}}
  hip_3: {sine: {amplitude: 0.4, period: 0.5, phase: 0.000000}}
  hip_4: {sine: {amplitude: 0.4, period: 0.5, phase: 3.141593}}
  ankle_1: {sine: {amplitude: 0.2, period: 0.5, phase: -1.570796}}
  ankle_2: {sine: {amplitude: 0.2, period: 0.5, phase: -1.570796}}
  ankle_3: {sine: {amplitude: 0.2, period: 0.5, phase: 1.570796}}
  ankle_4: {sine: {amplitude: 0.2, period: 0.5, phase: 1.570796}}

expect:
  - {metric: status, eq: truncated}                # 1000 steps, never unhealthy
