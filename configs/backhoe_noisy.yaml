# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe.yaml
name: backhoe_noisy
description: >
  backhoe.yaml with every entry of the Jacobian linkage multiplied by its own seeded
  factor drawn from uniform(0.7, 1.3) (drawn once per run: the routing is wrong by up to
  30 % throughout). Claim: the bucket stays within 3 cm of the line. `--seed N` draws other
  factors. See docs/backhoe.md.
levels:
  - name: joint_rate
    linkage: {noise: {scale: 0.3}}
expect:
  - {metric: status, eq: ok}
  - {metric: plant.path_max_deviation, le: 0.03}
  - {metric: plant.tilt_max_error_deg, le: 1.0}
  - {metric: plant.dlift_djoint2_min, gt: 0.0}     # the dipper stays on one side of vertical
  - {metric: controllers.reach.final_error, lt: 0.02}
