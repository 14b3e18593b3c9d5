# The standing quadruped's config with 4, 6, 8, 10 and 12 legs: the same controllers, the
# legged linkage generated for each number of leg pairs (paper: the pattern is uniform in
# leg pairs). `passed` is 1 where every claim of configs/quadruped.yaml holds (rise within
# 2 s, height RMS <= 5 mm, pitch and roll within 1 deg). Run from the repository root:
#   hpct sweep sweeps/legs.yaml
name: legs
description: >
  configs/quadruped.yaml's claims with 4, 6, 8, 10 and 12 legs.
config: ../configs/quadruped.yaml
axes:
  plant.params.body.legs: {values: [4, 6, 8, 10, 12], label: legs}
seeds: 1
metrics:
  - passed                              # 1: every claim of the config holds
  - controllers.height.settling_time    # s, to within 5 mm of 0.30 m (claim < 2)
  - plant.height_rms_error              # m, from 2 s (claim <= 0.005)
  - plant.max_rel_tilt_deg              # deg, from 2 s, relative to the feet
  - plant.max_world_tilt_deg            # deg, from 2 s, the simulator's
  - wall_time                           # s
