# The cart-pole (configs/pendulum.yaml: the bob stepped to +1 m, pushed, stepped to -1 m)
# over randomised physics, sensing and actuation, scored by that config's own claims (no
# fall, pole within 30 deg, no track end, each step settled to 2 cm within 6 s, the push
# recovered before the next step). Each seed draws every physical parameter (cart and bob
# mass, bob radius, rod length; rod mass and the frictions are 0 in this config and stay
# 0) times uniform(0.7, 1.3), sensor noise on every signal (positions 1 cm, velocities
# 0.1 m/s, the pole's angle 0.01 rad and rate 0.2 rad/s: legged_gym's joint position,
# linear and angular velocity levels) and 0-3 control ticks of actuation lag (4 ms each).
# Run from the repository root (held-out draws: add --set seed=1000):
#   hpct sweep sweeps/robust_pendulum.yaml --workers 1
name: robust_pendulum
description: >
  configs/pendulum.yaml's claims over 200 draws of +-30 % on every physical parameter,
  sensor noise and 0-3 ticks of lag.
config: ../configs/pendulum.yaml
set:
  plant.params.randomise:
    physical: 0.3
    noise: {position: 0.01, velocity: 0.1, angle: 0.01, rate: 0.2}
    actuation_delay: [0, 3]
seeds: 200
metrics:
  - passed                      # 1: every claim of the config holds
  - plant.max_angle_deg                 # claim: < 30
  - expectations.4.value                # s, settling of the step to +1 m (claim <= 6)
  - expectations.5.value                # s, back within 2 cm after the push (claim < 5.9)
  - expectations.6.value                # s, settling of the step to -1 m (claim <= 6)
