# yaml-language-server: $schema=../schema/hpct.schema.json
extends: biped2d.yaml
name: biped2d_3joint
description: >
  The planar biped with redundant legs: three joints per leg (hip, knee, ankle; 3 kg per
  leg). Each leg has one degree of freedom the body coordinates do not fix; an
  equalisation controller per leg takes it up by holding ankle - knee at zero (the
  paper's "consecutive joint angles equal"). Otherwise as configs/biped2d.yaml: height,
  pitch and sway (with some derivative action) and splay over joint-rate PI controllers,
  a shorter script of steps (height 2 s, pitch 5 s, sway 8 s) and a 5 N s push at 11 s.
  The light three-link legs have a fast internal mode, hence the 0.25 ms control step;
  see docs/biped.md.
plant:
  params: {joints_per_leg: 3, leg_mass: 3.0}
timing: {physics_dt: 0.00025, control_dt: 0.00025}
levels:
  - name: body
    controllers:
      - {name: pitch, kd: 1.0, d_filter: 0.01}
      - {name: sway, kd: 1.0, d_filter: 0.01}
      - {name: eq_l, perceive: {leg_l.ankle.angle: 1.0, leg_l.knee.angle: -1.0}, kp: 3.0}
      - {name: eq_r, perceive: {leg_r.ankle.angle: 1.0, leg_r.knee.angle: -1.0}, kp: 3.0}
      # splay: as in biped2d.yaml; the gains are the feet-distance gradient in the joints
      - name: splay
        drives:
          - {target: leg_l_hip.bias_rate, gain: 0.57}
          - {target: leg_l_knee.bias_rate, gain: -0.45}
          - {target: leg_l_ankle.bias_rate, gain: -0.19}
          - {target: leg_r_hip.bias_rate, gain: 0.57}
          - {target: leg_r_knee.bias_rate, gain: -0.45}
          - {target: leg_r_ankle.bias_rate, gain: -0.19}
  - name: joints
    # Rows: the joint-rate pattern that moves one perception alone, read off the inverse
    # of the task jacobian at the standing posture and rounded. With three joints per leg
    # the 1/0/-1 rows of biped2d.yaml would make pitch and sway ask for nearly the same
    # knee-ankle motion; here pitch and sway act mainly through the hips. Each eq row
    # folds knee against ankle with a little hip so the body stays put.
    linkage:
      matrix:
        height: {leg_l_hip: -1, leg_l_knee: -0.9, leg_l_ankle: -0.9,
                 leg_r_hip: -1, leg_r_knee: -0.9, leg_r_ankle: -0.9}
        pitch: {leg_l_hip: 1, leg_l_knee: 0.2, leg_l_ankle: 0.2,
                leg_r_hip: -1, leg_r_knee: -0.2, leg_r_ankle: -0.2}
        sway: {leg_l_hip: 1, leg_l_knee: -0.3, leg_l_ankle: -0.3,
               leg_r_hip: -1, leg_r_knee: 0.3, leg_r_ankle: 0.3}
        eq_l: {leg_l_hip: -0.5, leg_l_knee: -1, leg_l_ankle: 1}
        eq_r: {leg_r_hip: -0.5, leg_r_knee: -1, leg_r_ankle: 1}
    # PI rate loops (kp 40 and the torque limit as in biped2d.yaml); knee and ankle need
    # gains near the hip's (the leg-length difference that tilts the body is theirs),
    # which the fast internal leg mode allows only at a 0.25 ms step (docs/biped.md)
    controllers:
      - {each: "leg*.hip.rate", perceive: "{signal}", actuator: "{stem}.torque", ki: 160.0}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque", ki: 160.0}
      - {each: "leg*.ankle.rate", perceive: "{signal}", actuator: "{stem}.torque",
         kp: 30.0, ki: 120.0}
references:
  height: {steps: [[2.0, 0.70]]}
  pitch: {steps: [[5.0, 0.1]]}
  sway: {steps: [[8.0, 0.03]]}
disturbances:
  - {kind: impulse, target: body, at: 11.0, value: [5.0, 0.0]}   # N s, sideways
metrics:
  plant_window: [15.0, null]   # splay and equalisation from 15 s to the end
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: controllers.height.settling_time, lt: 2.0, window: [1.9, 4.9]}
  - {metric: controllers.pitch.settling_time, lt: 2.0, window: [4.9, 7.9]}
  - {metric: controllers.sway.settling_time, lt: 2.0, window: [7.9, 10.9]}
  - {metric: controllers.height.max_abs_error, lt: 0.0025, window: [15.0, null]}
  - {metric: controllers.pitch.max_abs_error, lt: 0.005, window: [15.0, null]}
  - {metric: controllers.sway.max_abs_error, lt: 0.0015, window: [15.0, null]}
  - {metric: plant.splay_force_max, le: 0.05}
  # consecutive joint angles (knee, ankle) within 2 deg of each other, 15-30 s
  - {metric: plant.equalise_max_error_deg, le: 2.0}
  # ... and over the whole run, steps and push included
  - {metric: plant.equalise_peak_error_deg, le: 2.0}
