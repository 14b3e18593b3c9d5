# yaml-language-server: $schema=../schema/hpct.schema.json
# docs/gym/mountaincar.md: this hierarchy's figure, numbers and how they were found
name: gym_mountaincar
description: >
  Gymnasium's MountainCarContinuous-v0 driven up the right-hand hill by two loops: the car's
  engine is too weak to climb straight up, so the bottom loop, with a negative gain, pushes
  its velocity perception away from its reference (the way a child pumps a swing: push the
  way you are already going), while the position loop above shifts that reference toward
  the flag. See docs/gymnasium.md.
seed: 0
plant:
  backend: gymnasium
  model: MountainCarContinuous-v0
  params:
    observation:
      - {index: 0, name: car.x, unit: "1"}         # -1.2 .. 0.6; the flag is at 0.45
      - {index: 1, name: car.v, unit: "1/step"}    # -0.07 .. 0.07
    action:
      - {name: car.force, range: [-1.0, 1.0]}
# the env has no time step of its own: hpct counts one env step as 1 s; 999 steps at most
timing: {physics_dt: 1.0, duration: 999.0}
levels:                                           # top first
  - name: position
    controllers:
      # output: how far to shift the velocity reference (1/step), toward the flag
      - {name: position, perceive: car.x, kp: 0.008, limit: 0.01}
  - name: velocity
    linkage: [[-1.0]]    # the negative gain below turns a lower reference into a push right
    controllers:
      # the pump: force = -12 (r - v) = 12 v - 12 r, saturated at the env's +-1
      - {name: velocity, perceive: car.v, kp: -12.0, actuator: car.force}
references: {position: 0.45}
expect:
  - {metric: status, eq: terminated}               # reached the flag
  - {metric: plant.return, ge: 90.0}               # Gymnasium's "solved" threshold
