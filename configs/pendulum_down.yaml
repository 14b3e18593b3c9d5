# yaml-language-server: $schema=../schema/hpct.schema.json
extends: pendulum.yaml
name: pendulum_down
description: >
  No swing-up: the controllers of pendulum.yaml (same gains) with the pole started hanging
  straight down (180 deg) and the bob asked to move to +1 m at t = 1 s. The paper: the
  controller "is not able to swing the pendulum up". The cascade's signs assume the pole
  above the cart; hanging, the lean loop feeds back the wrong way and the cart runs away at
  the force limit, dragging the pole, which never balances. The track is 10 km long, so its
  end stops play no part. See docs/pendulum.md.
plant:
  params: {track_length: 10000.0, initial_angle_deg: 180.0}
timing: {duration: 10.0}
references:
  bob_x: {steps: [[1.0, 1.0]]}
disturbances: []
expect:
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: true}
  - {metric: plant.hit_track_end, eq: false}
  # dragged at about 5.5 g the pole trails at most 55 deg from upright (measured 55.3)
  - {metric: plant.min_angle_deg, gt: 50.0}
  - {metric: plant.final_angle_deg, gt: 90.0}
  # the bob never gets to +1 m: the cart ends 1.95 km the other way
  - {metric: plant.cart_travel, gt: 1000.0}
  - {metric: controllers.bob_x.final_error, gt: 1000.0}
