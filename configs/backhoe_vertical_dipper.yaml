# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe.yaml
name: backhoe_vertical_dipper
description: >
  The backhoe of backhoe.yaml on a traverse that carries the dipper through vertical: the
  bucket starts tucked in close to the machine (reach 0.9 m, dipper folded back past
  vertical) and is driven 2 m straight out along lift = -0.3 m at 0.25 m/s, held at
  -80 deg. d(lift)/d(dipper) starts at -1.56 m (raising the dipper lowers the bucket) and
  ends at +0.50 m, so a linkage that is not re-evaluated routes the lift controller through
  the dipper with the wrong sign. Compare with `--set levels.joint_rate.linkage.frozen=true`.
  See docs/backhoe.md.
plant:
  params:
    initial_deg: [-10.63, -148.22, 78.84]    # the bucket at (0.9, -0.3), tilt -80 deg
references:
  reach: {move: {start: 3.0, from: 0.9, to: 2.9, speed: 0.25, ease: 1.5}}
  lift: -0.3
  tilt: -1.3962634                           # -80 deg
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.01}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  # the dipper passes through vertical: d(lift)/d(dipper) changes sign during the window
  - {metric: plant.dlift_djoint2_min, lt: -1.0}
  - {metric: plant.dlift_djoint2_max, gt: 0.4}
  - {metric: controllers.reach.final_error, lt: 0.005}
