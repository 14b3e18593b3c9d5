# The quadruped standing up with k random entries of its 6 x 12 body-to-joint linkage
# replaced by uniform(-1, 1) values (paper: a few random entries control almost as well).
# Each seed draws another linkage (and everything else the seed drives). Run from the
# repository root:
#   hpct sweep sweeps/linkage_noise.yaml
#   hpct results runs/sweeps/linkage_noise.sqlite --plot plant.height_rms_error --out noise.png
name: linkage_noise
description: >
  The standing quadruped with k random entries of its 6 x 12 linkage replaced by
  uniform(-1, 1), 20 seeds each.
config: ../configs/quadruped_noisy_linkage.yaml
axes:
  levels.joints.linkage.noise.replace: {values: [0, 1, 3, 6, 12, 24], label: replaced}
seeds: 20                               # config seed 0, then 1 ... 19
metrics:
  - plant.fell                          # mean = fraction of seeds that fell
  - plant.height_rms_error              # m, over the config's plant_window (from 3 s)
  - plant.max_rel_tilt_deg              # deg, over the same window
  - controllers.height.settling_time
