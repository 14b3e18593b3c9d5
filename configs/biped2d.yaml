# yaml-language-server: $schema=../schema/hpct.schema.json
name: biped2d
description: >
  The paper's two-dimensional biped on pymunk: a 10 kg body on two 2-joint legs (hip,
  knee; 2 kg each) with round feet on flat ground, torque actuators. Top level: body
  height, pitch and sway relative to the feet (forward kinematics from the joint angles)
  and `splay`, which holds the horizontal force between the feet at zero by driving the
  rate of change of the joint torques (the lower controllers' bias_rate). Bottom level:
  one PI joint-rate controller per joint. Script: steps of height (+5 cm at 3 s), pitch
  (+0.1 rad at 8 s) and sway (+3 cm at 13 s), a 5 N s sideways push on the body at 18 s,
  then 12 s of quiet standing. Switch the splay controller off with
  `--set levels.body.controllers.splay.kp=0`. See docs/biped.md.
seed: 0
plant:
  backend: pymunk
  model: biped2d
  params:
    joints_per_leg: 2
    stance_width: 0.5            # m between the feet (the hips are 0.3 m apart)
    initial_height: 0.65         # m, body centre
timing: {physics_dt: 0.001, control_dt: 0.001, duration: 30.0}
levels:                          # top first
  - name: body
    controllers:
      # outputs: demanded rates of the body coordinates, spread over the joints below
      - {name: height, perceive: body.height, kp: 8.0, settle_band: 0.0025}
      - {name: pitch, perceive: body.pitch, kp: 4.0, settle_band: 0.005}
      - {name: sway, perceive: body.sway, kp: 4.0, settle_band: 0.0015}
      # N -> N m/s of torque change along the pattern that pushes the feet apart
      # (hip out, knee straightening), the gradient of the feet distance in the joints
      - name: splay
        perceive: feet.splay_force
        kp: 1.0
        drives:
          - {target: leg_l_hip.bias_rate, gain: 0.57}
          - {target: leg_l_knee.bias_rate, gain: -0.33}
          - {target: leg_r_hip.bias_rate, gain: 0.57}
          - {target: leg_r_knee.bias_rate, gain: -0.33}
  - name: joints
    # 1/0/-1 by intuition, as in the paper (joint signs: hip + swings the thigh outward,
    # knee + flexes; both legs alike). Raise the body: straighten every joint. Pitch it
    # anticlockwise (right side up): left leg folds, right leg extends. Sway right:
    # left hip out and knee straight, the right leg the mirror. splay has no row: it acts
    # through its drives only.
    linkage:
      matrix:
        height: {leg_l_hip: -1, leg_l_knee: -1, leg_r_hip: -1, leg_r_knee: -1}
        pitch: {leg_l_hip: 1, leg_l_knee: 1, leg_r_hip: -1, leg_r_knee: -1}
        sway: {leg_l_hip: 1, leg_l_knee: -1, leg_r_hip: -1, leg_r_knee: 1}
    # torque = kp (r - rate) + ki * integral + bias; kp kept under 1 / (dt * largest
    # inverse joint inertia) of the standing robot (see docs/biped.md)
    defaults: {kp: 40.0, ki: 80.0, limit: 150.0}
    controllers:
      - {each: "leg*.*.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: {steps: [[3.0, 0.70]], initial: 0.65}
  pitch: {steps: [[8.0, 0.1]], initial: 0.0}
  sway: {steps: [[13.0, 0.03]], initial: 0.0}
disturbances:
  - {kind: impulse, target: body, at: 18.0, value: [5.0, 0.0]}   # N s, sideways
metrics:
  plant_window: [22.0, null]   # plant.splay_force_* over the last 8 s: after the push
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # each step settles into its band (5 % of the step) within 2 s and stays until the next
  - {metric: controllers.height.settling_time, lt: 2.0, window: [2.9, 7.9]}
  - {metric: controllers.pitch.settling_time, lt: 2.0, window: [7.9, 12.9]}
  - {metric: controllers.sway.settling_time, lt: 2.0, window: [12.9, 17.9]}
  # recovered from the push: every body coordinate within its band over the last 8 s
  - {metric: controllers.height.max_abs_error, lt: 0.0025, window: [22.0, 30.0]}
  - {metric: controllers.pitch.max_abs_error, lt: 0.005, window: [22.0, 30.0]}
  - {metric: controllers.sway.max_abs_error, lt: 0.0015, window: [22.0, 30.0]}
  # steady splay force at most 5 % of the robot's weight (metrics.plant_window: 22-30 s)
  - {metric: plant.splay_force_max, le: 0.05}
