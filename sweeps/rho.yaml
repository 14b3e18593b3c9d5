# The two-level controller's response against rho = k'/(m k) (paper: fastest near rho = 4).
# With m = k = 1, rho is the velocity level's gain. Run from the repository root:
#   hpct sweep sweeps/rho.yaml
#   hpct results runs/sweeps/rho.sqlite --plot controllers.x.settling_time --out rho.png
#   hpct results runs/sweeps/rho.sqlite --plot analysis.dominant_time_constant --out tau.png
name: rho
description: >
  The two-level controller's settling time and dominant time constant against rho = k'/(m k).
config: ../configs/two_level.yaml
axes:
  levels.velocity.defaults.kp: {values: "range(0.5, 12.25, 0.25)", label: rho}  # 0.5 ... 12
seeds: 1                              # the plant and the controllers are deterministic
analysis: true                        # also linearise each run's config (analysis.*)
metrics:
  - controllers.x.settling_time       # simulated: 2 % band around the unit step at t = 1
  - controllers.x.rms_error
  - plant.max_abs_x                   # overshoot shows as max |x| > 1
  - analysis.dominant_time_constant   # 1/|Re| of the slowest closed-loop eigenvalue
