# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe4.yaml
name: backhoe4_no_equaliser
description: >
  backhoe4.yaml with its equaliser switched off: gains zero, so three top-level
  controllers (reach, lift, tilt) route their outputs to four joints through the Jacobian
  transpose and nothing holds the spare degree of freedom; a3 - a2 is still perceived, so
  its drift is measured. Same start pose and gains. The arm holds the start pose for about
  1.8 s, then folds and flails with every joint at its torque limit; the run stops at 2.6 s,
  because at 3.0 s, before the traverse would start, it diverges (`--set
  timing.duration=15`: status diverged, joint rate beyond 50 rad/s). See docs/backhoe.md.
timing: {duration: 2.6}
levels:
  - name: bucket
    controllers:
      - {name: equalise23, kp: 0.0, ki: 0.0}   # off
metrics:
  plant_window: [0.0, null]   # the whole run: it fails while holding the start pose
expect:
  - {metric: status, eq: ok}
  # at first it holds the pose (as backhoe4 does over the same 1.5 s: 3.0 cm, 0.08 deg) ...
  - {metric: plant.path_max_deviation, le: 0.05, window: [0.0, 1.5]}
  - {metric: plant.equalise_max_error_deg, le: 2.0, window: [0.0, 1.5]}
  # ... then folds: a3 - a2 swings through 180 deg, the bucket turns over and the tip
  # leaves the line by metres, with every joint at its torque limit
  - {metric: plant.equalise_max_error_deg, gt: 90.0}
  - {metric: plant.tilt_max_error_deg, gt: 90.0}
  - {metric: plant.path_max_deviation, gt: 1.0}
  - {metric: plant.max_torque_fraction, ge: 1.0}

