# The four cascade gains of configs/pendulum.yaml, searched for the best worst-case
# settling of the two 1 m steps over the 27 plants of sweeps/pendulum_plants.yaml (cart
# mass, bob mass and rod length at x0.5, x1 and x2). A trial is infeasible if any plant
# falls or breaks a claim of the config (lean under 30 deg, both steps settled within
# 6 s, the push recovered, ...). Hand-tuned: worst 5.60 s (docs/pendulum.md). Run from the
# repository root (resumable; the store is runs/tunes/pendulum.sqlite):
#   hpct tune tunes/pendulum.yaml --write-best pendulum_tuned.yaml
#   hpct results runs/tunes/pendulum.sqlite --plot all
name: pendulum
description: >
  The pendulum's four cascade gains tuned for the best worst-case 1 m settling time over
  the 27 cart-pole plants, every claim of the config a constraint.
config: ../configs/pendulum.yaml
params:
  # each from half to twice the hand-tuned value (in the comment)
  levels.bob_position.controllers.bob_x.kp: 0.3:1.2:log         # 0.6
  levels.bob_velocity.controllers.bob_vx.kp: 0.225:0.9:log      # 0.45
  levels.lean.controllers.lean.kp: 3:12:log                     # 6.0
  levels.cart_velocity.controllers.cart_vx.kp: 30:120:log       # 60.0
# per run: the slower of the two 1 m steps (claims 4 and 6 of the config's expect:)
minimize: max(expectations.4.value, expectations.6.value)
aggregate: worst                          # over the 27 plants
over: ../sweeps/pendulum_plants.yaml
seeds: 1                                  # the plant and the scenario are deterministic
trials: 200
sampler: tpe
sampler_seed: 0
claims: true
