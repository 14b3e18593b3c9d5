# The two-leg robot against alpha, the linkage entry from the height controller to the
# x-leg controller (paper: 1 and 0 settle, towards -1 slower, -1 leaves height
# uncorrected, below -1 unstable). Both body coordinates are pushed by 0.1 at t = 1 s;
# settling times count from t = 0. Run from the repository root:
#   hpct sweep sweeps/alpha.yaml
#   hpct results runs/sweeps/alpha.sqlite --plot controllers.height.settling_time --out alpha.png
name: alpha
description: >
  The two-leg robot against alpha, the linkage entry from the height controller to the
  x-leg controller.
config: ../configs/two_leg.yaml
set:
  - timing.duration=100               # alpha = -0.9 has a 20 s height time constant
axes:
  levels.legs.linkage.matrix.height.x_rate:
    values: [1.0, 0.5, 0.0, -0.5, -0.8, -0.9, -1.0, -1.5]
    label: alpha
seeds: 1
metrics:
  - controllers.height.settling_time
  - controllers.height.final_error
  - controllers.pitch.settling_time
  - controllers.pitch.final_error
