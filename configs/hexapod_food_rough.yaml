# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_food_rough
description: >
  The hexapod forages on +-4 cm rough ground: eight seeded food blobs over 4 m x 4 m, a
  navigation level over the walking commands as in hexapod_food.yaml. Its walking levels
  are the hierarchy before issue 26 (a position surge over the footprint, `turn: rotate`,
  and the footing options seek, seek_standing, search_depth, recover and stance_inward),
  not the general walking config's: on that one the forage fell on seeds 3, 5 and 6
  within 120 s (docs/navigation.md). The body is held above the plane of its footholds, a
  landing foot settling into it over 0.3 s. See docs/navigation.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    sensing: {stance: sensed, odometry_weights: load, plane: footholds, foothold_blend: 0.3,
              height: feet}
    objects: {food: {count: 8, area: 4.0}}
    terrain: {kind: rough, amplitude: 0.04, size: 8.0}
timing: {duration: 120.0}
levels:                                   # top first
  - name: navigate
    # no planner, no map: turn toward the nearest blob, walk on as far as it lies ahead
    controllers:
      - {name: turn_to, perceive: {food.bearing: -1.0}, kp: 1.5, limit: 0.8}
      - {name: approach, perceive: {food.ahead: -1.0}, kp: 0.5, limit: [0.0, 0.15]}
  - name: command
    linkage:
      matrix:
        turn_to: {yaw_rate: 1.0}
        approach: {vx: 1.0}
    # as the position-surge hexapod_walk_fast had it: the command is stepped at once (feedforward), the loop on the
    # load-weighted odometry corrects the rest; i_limit: no windup while turning
    defaults: {kp: 0.0, ki: 1.0, feedforward: 1.0, limit: 1.0, i_limit: 0.5}
    controllers:
      - {name: vx, perceive: body.ground_vx, kp: 0.5, ki: 0.5, feedforward: 0.7}
      - {name: vy, perceive: body.ground_vy}
      - {name: yaw_rate, perceive: body.ground_yaw_rate, limit: 1.5}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    # hexapod_arc's 0.5 s tripod: turned feet are swung round the footprint centre
    # the gait before issue 26 (a sine arc, landing half a stride of the period ahead,
    # no placement loop, 0.1 m reach): the general walking hierarchy falls under the
    # navigation's commands, which act from t = 0, before stepping begins
    gait: {pattern: tripod, period: 0.5, duty: 0.5, step_height: 0.04, turn: rotate,
           swing: arc, timed_swing: true, landing: stride, placement: 0.0, reach: 0.1,
           seek: true, seek_standing: true, search_depth: 0.06, recover: true,
           stance_inward: 0.05}
  - name: body
    linkage: {pattern: matching}          # each step target to its foot controller
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
      - {name: yaw, perceive: body.yaw, kp: 8.0}
      - {name: surge, perceive: body.surge, kp: 30.0, ki: 40.0, limit: 4.0}   # position surge (its own hierarchy)
      - {name: sway, perceive: body.sway, kp: 20.0}
      # foot position while stepping, through the leg's jacobian
      - {each: "leg*.foot.*", name: "{sid}", kp: 1500.0, limit: 30.0}
  - name: joints
    linkage: {pattern: legged, options: {knees: true, yaw_knees: 0.5},
              jacobian_rows: "leg*.foot.*"}
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.pitch.rate", perceive: "{signal}", actuator: "{stem}.torque"}
      - {each: "leg*.knee.rate", perceive: "{signal}", actuator: "{stem}.torque"}
references:
  height: 0.30
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 4}
