# One factor at a time for the walking hexapod (configs/hexapod_walk.yaml and its claims):
# the file sweeps nothing itself; each factor is a --grid axis on plant.params.randomise
# (a single number is that value, not a range). docs/robustness.md has each factor's
# breaking point and the command that found it, e.g. from the repository root:
#   hpct sweep sweeps/factors_hexapod_walk.yaml --workers 1 --store runs/sweeps/f_lag.sqlite \
#     --grid plant.params.randomise.actuation_delay=0,1,2,3,4,5,6
name: factors_hexapod_walk
description: >
  configs/hexapod_walk.yaml's claims with one randomised factor fixed at each value of a
  --grid axis (friction, payload, lag, noise, motor strength).
config: ../configs/hexapod_walk.yaml
seeds: 1                        # the drawn noise is the only randomness: --seeds 5 for it
set:
  timing.duration: 20.0         # the claims' window [10 s, end) is then 10 s long
metrics:
  - passed                      # 1: every claim of the config holds
  - plant.fell
  - plant.mean_vx               # m/s over [10 s, end)
  - plant.lateral_drift         # m
  - plant.max_rel_tilt_deg      # deg
