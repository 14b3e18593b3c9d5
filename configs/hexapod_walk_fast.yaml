# yaml-language-server: $schema=../schema/hpct.schema.json
extends: hexapod_walk.yaml
name: hexapod_walk_fast
description: >
  hexapod_walk at half a body length per second: the same four levels, walking forward at
  the commanded 0.25 m/s with a faster tripod (0.5 s cycle, 4 cm steps). The odometry
  weighs each support foot by its sensed load, so a foot being lifted (still counted in
  contact by the switch's debounce) does not bias it; the commands feed part of their
  reference forward into the stride and correct the rest from the odometry, so a change of
  command is stepped at once; a stiffer surge controller lets the body keep up; and a
  swing runs on its own clock. See docs/walking.md.
plant:
  params: {sensing: {odometry_weights: load}}
levels:
  - name: command
    # stride = feedforward x the command + ki x the integral of the speed error: the
    # command is stepped at once and the loop corrects the rest; vx: a stride of 0.25
    # walks about 0.25 m/s, 0.7 of it stepped at once, kp damps the overshoot (the
    # load-weighted odometry is quiet enough for it)
    defaults: {feedforward: 1.0}
    controllers: [{name: vx, kp: 0.5, ki: 0.5, feedforward: 0.7}]
  # timed_swing: a swing is not held mid-air while a leg waits
  - {name: gait, gait: {period: 0.5, step_height: 0.04, timed_swing: true}}
  # surge stiffer than hexapod_walk's 20/20 so the body catches up within a cycle, and
  # allowed 4 rad/s (2 caps the speed near 0.29 m/s)
  - {name: body, controllers: [{name: surge, kp: 30.0, ki: 40.0, limit: 4.0}]}
references: {vx: {steps: [[2.0, 0.25]]}}
expect:                                   # over the plant window [10 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.mean_vx, ge: 0.2125, le: 0.2875}    # within 15 % of the 0.25 m/s command
  - {metric: plant.lateral_drift, lt: 0.25}            # under 5 % of the ~5 m walked
  - {metric: plant.max_rel_tilt_deg, lt: 5.0}
  - {metric: plant.touchdown_error, lt: 0.02}          # feet land within 2 cm of where sent
