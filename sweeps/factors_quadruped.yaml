# One factor at a time for the standing quadruped (configs/quadruped.yaml and its claims):
# the file sweeps nothing itself; each factor is a --grid axis on plant.params.randomise
# (a single number is that value, not a range). docs/robustness.md has each factor's
# breaking point and the command that found it, e.g. from the repository root:
#   hpct sweep sweeps/factors_quadruped.yaml --workers 1 --store runs/sweeps/f_lag.sqlite \
#     --grid plant.params.randomise.actuation_delay=0,1,2,3,4,5,6
name: factors_quadruped
description: >
  configs/quadruped.yaml's claims with one randomised factor fixed at each value of a
  --grid axis (friction, payload, lag, noise, motor strength).
config: ../configs/quadruped.yaml
seeds: 1                        # the drawn noise is the only randomness: --seeds 5 for it
metrics:
  - passed                      # 1: every claim of the config holds
  - plant.fell
  - controllers.height.settling_time    # s (claim < 2)
  - plant.height_rms_error              # m, from 2 s (claim <= 0.005)
  - controllers.pitch.max_abs_error     # rad, from 2 s (claim <= 0.01745)
  - controllers.roll.max_abs_error      # rad, from 2 s (claim <= 0.01745)
