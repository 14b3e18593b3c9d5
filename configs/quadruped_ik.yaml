# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_ik
description: >
  The conventional alternative to quadruped.yaml's rate hierarchy: the quadruped stood by
  twelve joint-angle controllers whose references are the inverse kinematics of the
  demanded body pose (0.30 m high, level, feet under the knees: pitch -0.1253 rad, knee
  -1.4455 rad, yaw 0), above the same PI joint-rate loops. The references here are for an
  exact kinematic model; `hpct compare legged` recomputes them from a model with wrong
  link lengths and compares with the rate hierarchy. See docs/legged.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
timing: {duration: 8.0}
levels:                                   # top first
  - name: body
    # the demand 0.30 m, perceived but not acted on (kp 0, no linkage): it only gives the
    # height metrics (plant.height_rms_error) the reference they are measured against
    controllers:
      - {name: height, perceive: body.height, kp: 0.0, settle_band: 0.005}
  - name: angles
    linkage: [[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]]
    # output: joint-rate demand, rad/s, capped as the height controller's is
    defaults: {kp: 10.0, limit: 0.6}
    controllers:
      - {each: "leg*.yaw.angle", name: "{sid}", perceive: "{signal}"}
      - {each: "leg*.pitch.angle", name: "{sid}", perceive: "{signal}"}
      - {each: "leg*.knee.angle", name: "{sid}", perceive: "{signal}"}
  - name: joints
    linkage: identity                     # leg<i>_<joint>_angle -> leg<i>_<joint>
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
  leg0_yaw_angle: 0.0
  leg1_yaw_angle: 0.0
  leg2_yaw_angle: 0.0
  leg3_yaw_angle: 0.0
  leg0_pitch_angle: -0.12532783116806515
  leg1_pitch_angle: -0.12532783116806515
  leg2_pitch_angle: -0.12532783116806515
  leg3_pitch_angle: -0.12532783116806515
  leg0_knee_angle: -1.4454684956268313
  leg1_knee_angle: -1.4454684956268313
  leg2_knee_angle: -1.4454684956268313
  leg3_knee_angle: -1.4454684956268313
metrics:
  plant_window: [2.0, null]
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # with an exact model it stands, more slowly and less level than quadruped.yaml (1.55 s,
  # 0.2 mm, 1e-4 deg): measured 2.66 s, 0.79 mm RMS and 0.52 deg from 2 s
  - {metric: controllers.height.settling_time, lt: 3.0}
  - {metric: plant.height_rms_error, le: 0.001}
  - {metric: plant.max_world_tilt_deg, lt: 1.0}
