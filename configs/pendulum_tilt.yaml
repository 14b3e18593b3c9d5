# yaml-language-server: $schema=../schema/hpct.schema.json
extends: pendulum.yaml
name: pendulum_tilt
description: >
  The pendulum controllers of configs/pendulum.yaml (same gains), started with the pole
  10 degrees off upright and everything at rest; the bob is to return to x = 0. For the
  nonlinear regime: `--set plant.params.initial_angle_deg=45`.
plant:
  params: {initial_angle_deg: 10.0}
timing: {duration: 10.0}
references:
  bob_x: 0.0
disturbances: []
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  # back within 2 cm of x = 0 (and staying there) within 6 s of the start
  - {metric: controllers.bob_x.settling_time, lt: 6.0}
  - {metric: plant.final_angle_deg, gt: -0.5}
  - {metric: plant.final_angle_deg, lt: 0.5}
