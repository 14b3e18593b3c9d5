# yaml-language-server: $schema=../schema/hpct.schema.json
# docs/gym/ant.md: this hierarchy's figure, numbers and how they were found
name: gym_ant
description: >
  Gymnasium's Ant-v5 (MuJoCo's quadruped) trotting by a two-level hierarchy. The gait
  level's sequence has two states, one per diagonal pair of legs (1 and 3, 2 and 4): the
  pair's ankles lift and its hips swing the feet forward while the other pair's hips
  sweep its feet back on the ground; the state ends when the swinging pair's hips are
  perceived to have come forward, and the other pair swings. No clock times the steps.
  Eight joint-angle loops, each led by its joint's rate, write the eight torques. See
  docs/gymnasium.md.
seed: 0
plant:
  backend: gymnasium
  model: Ant-v5
  params:
    include_cfrc_ext_in_observation: false      # 27 components: no contact forces
    observation:
      - {index: 0, name: torso.z, unit: m}
      - {index: 4, name: torso.qz}                # the orientation quaternion's z: sin(yaw / 2)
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
  - name: gait
    controllers:
      # output: how far all four hips turn (rad, added to their references): the stance
      # legs turn the torso back to the heading it started on (+x)
      - {name: heading, perceive: {torso.qz: 2.0}, kp: 1.0, limit: 0.2}
    sequence:
      channels:
        # the joints' angle references
        - {name: hip_1_target}
        - {name: ankle_1_target}
        - {name: hip_2_target}
        - {name: ankle_2_target}
        - {name: hip_3_target}
        - {name: ankle_3_target}
        - {name: hip_4_target}
        - {name: ankle_4_target}
        # how far forward a pair's feet have swung (a hip's angle on its leg's sign:
        # a positive angle sends legs 1 and 2 back, legs 3 and 4 forward)
        - {name: pair_a_seen, perceive: {hip_1.angle: 0.5, hip_3.angle: -0.5}}
        - {name: pair_b_seen, perceive: {hip_2.angle: 0.5, hip_4.angle: -0.5}}
      states:
        - name: swing_a          # legs 1 and 3 lift and swing forward, 2 and 4 sweep back
          set: {hip_1_target: -0.5, ankle_1_target: 0.5, hip_3_target: 0.5, ankle_3_target: -0.5,
                hip_2_target: 0.5, ankle_2_target: -0.7, hip_4_target: -0.5, ankle_4_target: 0.7}
          next: [{to: swing_b, when: pair_a_seen, below: -0.3}]   # 1 and 3 have come forward
        - name: swing_b          # legs 2 and 4 lift and swing forward, 1 and 3 sweep back
          set: {hip_2_target: -0.5, ankle_2_target: -0.5, hip_4_target: 0.5, ankle_4_target: 0.5,
                hip_1_target: 0.5, ankle_1_target: 0.7, hip_3_target: -0.5, ankle_3_target: -0.7}
          next: [{to: swing_a, when: pair_b_seen, below: -0.3}]   # 2 and 4 have come forward
  - name: joints
    linkage:
      matrix:
        heading: {hip_1: 1.0, hip_2: 1.0, hip_3: 1.0, hip_4: 1.0}
        hip_1_target: {hip_1: 1.0}
        ankle_1_target: {ankle_1: 1.0}
        hip_2_target: {hip_2: 1.0}
        ankle_2_target: {ankle_2: 1.0}
        hip_3_target: {hip_3: 1.0}
        ankle_3_target: {ankle_3: 1.0}
        hip_4_target: {hip_4: 1.0}
        ankle_4_target: {ankle_4: 1.0}
    defaults: {limit: 1.0}
    controllers:
      # angle loops led by their rates
      - {name: hip_1, perceive: {hip_1.angle: 1.0, hip_1.rate: 0.2}, kp: 0.5, actuator: hip_1.torque}
      - {name: ankle_1, perceive: {ankle_1.angle: 1.0, ankle_1.rate: 0.2}, kp: 0.5, actuator: ankle_1.torque}
      - {name: hip_2, perceive: {hip_2.angle: 1.0, hip_2.rate: 0.2}, kp: 0.5, actuator: hip_2.torque}
      - {name: ankle_2, perceive: {ankle_2.angle: 1.0, ankle_2.rate: 0.2}, kp: 0.5, actuator: ankle_2.torque}
      - {name: hip_3, perceive: {hip_3.angle: 1.0, hip_3.rate: 0.2}, kp: 0.5, actuator: hip_3.torque}
      - {name: ankle_3, perceive: {ankle_3.angle: 1.0, ankle_3.rate: 0.2}, kp: 0.5, actuator: ankle_3.torque}
      - {name: hip_4, perceive: {hip_4.angle: 1.0, hip_4.rate: 0.2}, kp: 0.5, actuator: hip_4.torque}
      - {name: ankle_4, perceive: {ankle_4.angle: 1.0, ankle_4.rate: 0.2}, kp: 0.5, actuator: ankle_4.torque}
expect:
  - {metric: status, eq: truncated}                # 1000 steps, never unhealthy
  - {metric: plant.x_velocity_mean, ge: 0.5}       # forward at 0.5 m/s or more
