# yaml-language-server: $schema=../schema/hpct.schema.json
name: hexapod_food
description: >
  The walking hexapod forages (the paper's Figure 4): eight food blobs lie scattered from
  the seed over 4 m x 4 m around it. A navigation level above the walking commands
  perceives the direction of the nearest blob and how far it lies ahead (a direction
  sensor on the body, not the simulator's map) and sets the yaw_rate and vx commands: it
  turns toward the blob, walks to it, slower as it nears, and eats it on arrival; then
  the next nearest is sensed. No planner, no map. See docs/navigation.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 6, start_height: 0.18}
    sensing: {stance: sensed, odometry_weights: load}
    objects: {food: {count: 8, area: 4.0}}
timing: {duration: 120.0}
levels:                                   # top first
  - name: navigate
    # no planner, no map: turn toward the nearest blob, walk on as far as it lies ahead
    controllers:
      - {name: turn_to, perceive: {food.bearing: -1.0}, kp: 1.5, limit: 0.8}
      - {name: approach, perceive: {food.ahead: -1.0}, kp: 0.5, limit: [0.0, 0.15]}
  - name: command                         # hexapod_walk.yaml's, its references from above
    linkage:
      matrix:
        turn_to: {yaw_rate: 1.0}
        approach: {vx: 1.0}
    defaults: {kp: 0.0, feedforward: 1.0, limit: 2.0}
    controllers:
      - {name: vx, perceive: body.ground_vx}
      - {name: vy, perceive: body.ground_vy}
      # its heading integral clamped (0.5 rad/s): the navigation's turn, asked for from
      # t = 0 while the robot stands, would wind it up (it fell on seed 1 without)
      - {name: yaw_rate, perceive: body.gyro_yaw_rate, ki: 3.0, i_limit: 0.5, limit: 3.0}
  - name: gait                            # hexapod_walk.yaml's
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    gait: {pattern: tripod, period: 0.4, duty: 0.5}
  - name: body                            # hexapod_walk.yaml's
    linkage: {pattern: matching}          # each stride and step target to its controller
    defaults: {limit: 2.0}                # joint-rate demand, rad/s
    controllers:
      - {name: height, perceive: body.height, kp: 20.0, limit: 0.6, settle_band: 0.005}
      - {name: pitch, perceive: body.pitch, kp: 15.0}
      - {name: roll, perceive: body.roll, kp: 15.0}
      # the body's velocity over its feet (PI with a feed-forward of the stride): their
      # outputs are body velocities (m/s, rad/s), which the velocity rows of the linkage
      # below turn into the support legs' joint rates
      - {name: yaw, perceive: body.ground_yaw_rate, kp: 0.8, ki: 2.0, feedforward: 1.0, limit: 5.0}
      - {name: surge, perceive: body.ground_vx, kp: 0.8, ki: 2.5, feedforward: 1.0, limit: 1.5}
      - {name: sway, perceive: body.ground_vy, kp: 0.8, ki: 0.6, feedforward: 1.0, limit: 1.5}
      # foot position while stepping, through the leg's jacobian; limit 150, not 30 (at 30
      # the feet sat at the limit in half the swing ticks)
      - {each: "leg*.foot.*", name: "{sid}", kp: 1500.0, limit: 150.0}
  - name: joints                          # hexapod_walk.yaml's
    # height, pitch and roll: the paper's 1/0/-1 rows; the body's velocities: each tick,
    # the support legs' joint rates that move the body at 1 m/s (1 rad/s about its
    # centre) over its planted feet (velocity_rows); the feet: each leg's jacobian
    linkage: {pattern: legged, options: {knees: true}, jacobian_rows: "leg*.foot.*",
              velocity_rows: "body.ground_*"}
    # limited at the motor torques (N m), so the integral freezes at a joint stop; each
    # perceives its rate sensor corrected, slower than 10 ms, by its encoder angle's rate
    # of change (rate_of: sensor noise no longer makes the joints wander; docs/robustness.md)
    defaults: {kp: 3.0, ki: 60.0, i_limit: 40.0, rate_blend: 0.01}
    controllers:
      - {each: "leg*.yaw.rate", perceive: "{signal}", rate_of: "{stem}.angle",
         actuator: "{stem}.torque", limit: 20.0}
      - {each: "leg*.pitch.rate", perceive: "{signal}", rate_of: "{stem}.angle",
         actuator: "{stem}.torque", limit: 40.0}
      - {each: "leg*.knee.rate", perceive: "{signal}", rate_of: "{stem}.angle",
         actuator: "{stem}.torque", limit: 30.0}
references:
  height: 0.30
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.food_eaten, ge: 5}
