# yaml-language-server: $schema=../schema/hpct.schema.json
name: quadruped_walk
description: >
  The paper's walking robot: a quadruped stands up, then walks at the commanded speed with
  a crawl (one leg at a time). Four levels: the commands (vx, vy, yaw_rate) set the stride
  of a gait level; the gait switches each leg between supporting the body and stepping by
  rewriting the linkage below, lands each stepping foot at the neutral point of the stride
  corrected by a foot-placement loop, and swings it there on its own clock; the body level
  controls height, pitch and roll, and the body's velocity over the ground (sensed from the
  support feet) through the supporting legs (the `legged` 1/0/-1 pattern), and each
  stepping foot's position through that leg's jacobian; joint-rate controllers, limited at
  the motor torques, set the torques. The heading is held on a gyro. Other speeds and
  directions change only `references` (the crawl walks up to 0.25 m/s; told 0.3 it
  falls: docs/results/walking.md). See docs/walking.md.
seed: 0
plant:
  backend: pybullet
  model: legged
  params:
    body: {legs: 4, start_height: 0.18}
    sensing: {stance: sensed, odometry_weights: load}
timing: {duration: 30.0}                  # 60 s runs in docs/results/walking.md
levels:                                   # top first
  - name: command
    # the stride is the command (m/s, rad/s): the body level below tracks its speeds;
    # yaw_rate also integrates the error of the gyro's rate of turn, which holds the
    # heading (its integral is the heading error, with the gyro's drift)
    defaults: {kp: 0.0, feedforward: 1.0, limit: 2.0}
    controllers:
      - {name: vx, perceive: body.ground_vx}
      - {name: vy, perceive: body.ground_vy}
      - {name: yaw_rate, perceive: body.gyro_yaw_rate, ki: 3.0, limit: 3.0}
  - name: gait
    linkage:
      matrix:
        vx: {stride_vx: 1.0}
        vy: {stride_vy: 1.0}
        yaw_rate: {stride_yaw_rate: 1.0}
    # the wave's order (rear left, front left, rear right, front right); the defaults
    # do the rest: each foot lands at the neutral point (half the stance's travel ahead of
    # its home) plus the placement loop's correction, on a swing that arrives and clears
    # the highest support foot; a support foot that loses the ground reaches down for it
    gait: {pattern: crawl, period: 0.6, duty: 0.75}
  - name: body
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
  - name: joints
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
  vx: {steps: [[2.0, 0.1]]}   # faster commands ramped: docs/results/walking.md
metrics:
  plant_window: [10.0, null]              # walking metrics once the stride has settled
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.09, le: 0.11}        # within 10 % of the 0.1 m/s command
  - {metric: plant.lateral_drift, lt: 0.06}            # 3 % of the ~2 m walked
  - {metric: plant.max_rel_tilt_deg, lt: 8.0}
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
