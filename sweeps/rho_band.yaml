# How the best rho depends on what "settled" means: the settling time of the two-level
# controller over rho and over the settling band (absolute, for the unit step: 0.02 is the
# usual 2 %). The tighter the band, the more the slowest pole decides, and the minimum
# moves up towards rho = 4 where the two poles meet. Run from the repository root:
#   hpct sweep sweeps/rho_band.yaml
#   hpct results runs/sweeps/rho_band.sqlite --plot controllers.x.settling_time \
#       --x rho --out rho_band.png
name: rho_band
description: The two-level controller's settling time over rho and over the settling band.
config: ../configs/two_level.yaml
axes:
  levels.position.controllers.x.settle_band: {values: [0.02, 0.005, 0.001, 0.0001], label: band}
  levels.velocity.defaults.kp: {values: "range(2, 6.25, 0.25)", label: rho}
seeds: 1
metrics:
  - controllers.x.settling_time
