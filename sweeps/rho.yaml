# The two-level controller's response against rho = k'/(m k) (paper: fastest near rho = 4).
# With m = k = 1, rho is the velocity level's gain. Run from the repository root:
#   hpct sweep sweeps/rho.yaml
#   hpct results runs/sweeps/rho.sqlite --plot controllers.x.settling_time --out rho.png
name: rho
config: ../configs/two_level.yaml
axes:
  levels.velocity.defaults.kp: {values: "range(0.5, 12.25, 0.25)", label: rho}  # 0.5 ... 12
seeds: 1                                                  # the plant is deterministic
metrics:
  - controllers.x.settling_time       # 2 % band around the unit step, from the step at t = 1
  - controllers.x.rms_error
  - plant.max_abs_x                   # overshoot shows as max |x| > 1
