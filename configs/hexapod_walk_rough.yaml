# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_walk_rough
description: >
  The hexapod walks at the commanded 0.1 m/s with a tripod gait over seeded rough ground
  (heights uniform in +-4 cm on a 15 cm grid; `--seed` draws another field), a 14 m
  square centred on the start: twice the 6 m of a 60 s walk. A supporting foot sensed
  off the ground reaches down for it (`seek`, and before walking `seek_standing`), a
  swinging foot comes down wherever it meets the ground (sensed contact) and one that
  finds none within reach is stepped again (`search_depth`), and the body is held level
  with, and at its height above, the plane of the footholds (`sensing.plane: footholds`: each
  foot where it is down, or where it was last down, so the plane does not jump as a
  foot lifts; `sensing.foothold_blend`: a foot that lands moves into the plane over 0.3 s, so
  it does not jump as a foot lands either; `sensing.height: feet`). Otherwise the
  hierarchy and gains are those of `hexapod_walk` on flat ground, but for stiffer pitch
  and roll (kp 20, against 15). See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    terrain: {kind: rough, amplitude: 0.04, cell: 0.15, size: 14.0}
    sensing: {stance: sensed, plane: footholds, foothold_blend: 0.3, height: feet}
timing: {duration: 30.0}                  # 60 s runs in docs/walking.md
levels:                                   # top first
  - name: command
    # stride (m/s, rad/s) = ki * integral of the speed error (odometry is too noisy for kp)
    defaults: {kp: 0.0, ki: 1.0, limit: 1.0}
    controllers:
      - {name: vx, perceive: body.ground_vx}
      - {name: vy, perceive: body.ground_vy}
      - {name: yaw_rate, perceive: body.ground_yaw_rate, limit: 1.5}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    # seek: a support foot off the ground reaches down for it; seek_standing: so does a
    # foot left hanging as the robot stands up; search_depth: a foot that can reach no
    # further down without ground is stepped again; recover: a tripod lifts whole;
    # timed_swing: a swing is not held mid-air while the cycle waits
    gait: {pattern: tripod, period: 0.8, duty: 0.5, step_height: 0.05, start: 2.0,
           seek: true, seek_standing: true, search_depth: 0.06, recover: true,
           timed_swing: true}
  - name: body
    linkage: {pattern: matching}          # each step target to its foot controller
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      # pitch and roll stiffer than on flat ground (15): the body drops less onto a
      # tripod that lifts before the feet that landed carry their share (docs/walking.md)
      - {name: pitch, perceive: body.pitch, kp: 20.0}
      - {name: roll, perceive: body.roll, kp: 20.0}
      - {name: yaw, perceive: body.yaw, kp: 8.0}
      - {name: surge, perceive: body.surge, kp: 20.0, ki: 20.0}   # PI: no lag behind a moving footprint
      - {name: sway, perceive: body.sway, kp: 20.0}
      # foot position while stepping, through the leg's jacobian
      - {each: "leg*.foot.*", name: "{sid}", kp: 1500.0, limit: 30.0}
  - name: joints
    linkage: {pattern: legged, options: {knees: true}, jacobian_rows: "leg*.foot.*"}
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
  vx: {steps: [[2.0, 0.1]]}
metrics:
  plant_window: [10.0, null]
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.079}                # 70 % of this config's 0.113 on flat ground
  - {metric: plant.max_rel_tilt_deg, le: 5.0}         # seeds 0-9, 60 s: docs/walking.md
