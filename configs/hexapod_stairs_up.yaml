# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_stairs_up
description: >
  The hexapod walks at the commanded 0.1 m/s with a tripod gait up a flight of five 4 cm
  risers and 30 cm treads (the first riser 0.8 m ahead) onto a 5 m landing. A swinging
  foot rises 7 cm above the higher of lift-off and landing before it moves forward
  (`swing: clear`), so it clears a riser wherever the riser lies in the step, and comes
  down until it senses the tread; a supporting foot off the ground reaches down for it
  (`seek`). body.height is sensed from the plane of the feet that are down
  (`sensing.height: feet`), so the body does not jump as it passes a riser, and pitch
  and roll hold the body parallel to that plane. See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    terrain: {kind: stairs, riser: 0.04, tread: 0.3, count: 5, landing: 5.0}
    sensing: {stance: sensed, height: feet}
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
    gait: {pattern: tripod, period: 0.8, duty: 0.5, step_height: 0.07, start: 2.0,
           swing: clear, seek: true}
  - name: body
    linkage: {pattern: matching}          # each step target to its foot controller
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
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
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, ge: 0.18}                  # of the 0.2 m the five risers rise
