# yaml-language-server: $schema=../schema/hpct.schema.json
# docs/gym/bipedalwalker.md: this hierarchy's figure, numbers and how they were found
name: gym_bipedalwalker
description: >
  Gymnasium's BipedalWalker-v3 walked by a two-level hierarchy. The gait level's
  sequence takes each leg in turn through three states, each ended by a perceived event:
  swung forward with its knee bent until the other leg is behind the hull, put down
  until its foot touches, then the other leg pushes off until its knee is straight or
  the walker is fast. A fourth state catches a stall: if the support leg's hip swings
  far forward instead (the hull has stopped behind that foot and would tip backwards),
  the stepping leg is put down behind the hull and pushes off from there. Its channels
  set the joints' angle references and switch each hip's angle loop on (stepping) or off
  (supporting). Beside it the pitch loop (led by the hull's rate) and the bounce loop
  add torque to both hips and both knees, and the stride loop sends both hips less far
  forward when the walker is faster than asked. The joint angle loops, led by their
  rates, write the four torques. See docs/gymnasium.md.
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
  - name: gait
    controllers:
      # output: a torque on both hips (their bias) against the hull's pitch, led by its rate
      - name: pitch
        perceive: {hull.pitch: 1.0, hull.rate: 2.64}
        kp: 0.504
        drives: [{target: hip_1.bias, gain: -1.0}, {target: hip_2.bias, gain: -1.0}]
      # output: how much further forward both hips are sent (added to their references: a
      # stepping hip lands its foot nearer when the walker is faster than asked)
      - name: stride
        perceive: hull.vx
        kp: 0.34
        drives: [{target: hip_1.reference}, {target: hip_2.reference}]
      # output: a torque on both knees (their bias) against the hull's bouncing
      - name: bounce
        perceive: hull.vy
        kp: 8.42
        drives: [{target: knee_1.bias}, {target: knee_2.bias}]
    sequence:
      channels:
        - {name: hip_1_target}
        - {name: knee_1_target}
        - {name: hip_2_target}
        - {name: knee_2_target}
        # 1 while a hip holds its angle (kp set), 0 while it only holds the hull
        - {name: hip_1_on, drives: [{target: hip_1.kp, mode: set, gain: 0.541}]}
        - {name: hip_2_on, drives: [{target: hip_2.kp, mode: set, gain: 0.541}]}
        # what the transitions watch
        - {name: hip_1_seen, perceive: hip_1.angle}
        - {name: hip_2_seen, perceive: hip_2.angle}
        - {name: knee_1_seen, perceive: knee_1.angle}
        - {name: knee_2_seen, perceive: knee_2.angle}
        - {name: contact_1, perceive: leg_1.contact}
        - {name: contact_2, perceive: leg_2.contact}
        - {name: speed_seen, perceive: hull.vx}
      states:
        - name: swing_1              # leg 1 steps: swung forward, its knee bent
          set: {hip_1_target: 1.08, hip_1_on: 1.0, knee_1_target: -1.02, knee_2_target: 0.0985}
          next:
            - {to: down_1, when: hip_2_seen, below: 0.105}    # the support leg is behind
            - {to: catch_1, when: hip_2_seen, above: 1.0}     # its foot far ahead: a stall
        - name: down_1               # leg 1 is put down
          set: {hip_1_target: 0.331, hip_1_on: 1.0, knee_1_target: 0.0985, knee_2_target: 0.0985}
          next: [{to: push_1, when: contact_1, above: 0.5}]             # it touches down
        - name: push_1               # leg 2 pushes off; both hips hold the hull only
          set: {knee_1_target: 0.0985, knee_2_target: 1.1}
          next:
            - {to: swing_2, when: knee_2_seen, above: 0.88}   # leg 2's knee is straight
            - {to: swing_2, when: speed_seen, above: 0.331}
        - name: catch_1              # leg 2's foot is far ahead of the hull, which has stalled
          # behind it: leg 1 is put down behind the hull, then pushes off as after a step
          set: {hip_1_target: -0.2, hip_1_on: 1.0, knee_1_target: 0.0985, knee_2_target: 0.0985}
          next: [{to: push_2, when: contact_1, above: 0.5}]             # it touches down
        - name: swing_2              # leg 2 steps: swung forward, its knee bent
          set: {hip_2_target: 1.08, hip_2_on: 1.0, knee_2_target: -1.02, knee_1_target: 0.0985}
          next:
            - {to: down_2, when: hip_1_seen, below: 0.105}    # the support leg is behind
            - {to: catch_2, when: hip_1_seen, above: 1.0}     # its foot far ahead: a stall
        - name: down_2               # leg 2 is put down
          set: {hip_2_target: 0.331, hip_2_on: 1.0, knee_2_target: 0.0985, knee_1_target: 0.0985}
          next: [{to: push_2, when: contact_2, above: 0.5}]             # it touches down
        - name: push_2               # leg 1 pushes off; both hips hold the hull only
          set: {knee_2_target: 0.0985, knee_1_target: 1.1}
          next:
            - {to: swing_1, when: knee_1_seen, above: 0.88}   # leg 1's knee is straight
            - {to: swing_1, when: speed_seen, above: 0.331}
        - name: catch_2              # leg 1's foot is far ahead of the hull, which has stalled
          # behind it: leg 2 is put down behind the hull, then pushes off as after a step
          set: {hip_2_target: -0.2, hip_2_on: 1.0, knee_2_target: 0.0985, knee_1_target: 0.0985}
          next: [{to: push_1, when: contact_2, above: 0.5}]             # it touches down
  - name: joints
    linkage:
      matrix:
        hip_1_target: {hip_1: 1.0}
        knee_1_target: {knee_1: 1.0}
        hip_2_target: {hip_2: 1.0}
        knee_2_target: {knee_2: 1.0}
    defaults: {limit: 1.0}
    controllers:
      # angle loops led by their rate; the hips' kp is set by the gait
      - {name: hip_1, perceive: {hip_1.angle: 1.0, hip_1.rate: 0.2}, kp: 0.0, actuator: hip_1.torque}
      - {name: knee_1, perceive: {knee_1.angle: 1.0, knee_1.rate: 0.0337}, kp: 2.2, actuator: knee_1.torque}
      - {name: hip_2, perceive: {hip_2.angle: 1.0, hip_2.rate: 0.2}, kp: 0.0, actuator: hip_2.torque}
      - {name: knee_2, perceive: {knee_2.angle: 1.0, knee_2.rate: 0.0337}, kp: 2.2, actuator: knee_2.torque}
references: {stride: 0.354}                        # the speed asked for
expect:
  # the episode ends at the course's end (terminated) or after 1600 steps (truncated);
  # a fall also terminates it, with the last step's reward -100
  - {metric: plant.final_reward, gt: -100.0}         # no fall
  - {metric: plant.hull_x_final, ge: 46.7}           # half the course (4.7 to 88.7)
