# configs/hexapod_walk.yaml asked for 0.4 m/s (four times its own command) and kicked
# every 3 s (0.3 m/s added to the body's velocity in a seeded random horizontal direction,
# so the 3 seeds are 3 different runs): the gait's period, duty factor and step height and
# the walking controllers' gains searched for the highest worst-case forward speed over the
# 3 seeds, a fall in any run making a trial infeasible (the config's own claims are about
# 0.1 m/s without kicks, so they are not constraints here).
# Trial 0 is the config's own values. 60 trials take about 10 minutes on one worker; the
# result in docs/walking.md is that of the walking hierarchy before issue 26. Run from
# the repository root (resumable; the store is runs/tunes/hexapod_walk.sqlite):
#   hpct tune tunes/hexapod_walk.yaml --write-best hexapod_walk_tuned.yaml
#   hpct results runs/tunes/hexapod_walk.sqlite --plot all
name: hexapod_walk
description: >
  The hexapod's gait (period, duty, step height) and walking gains tuned for the highest
  worst-case mean_vx over 3 seeds of random kicks at a 0.4 m/s command, no fall allowed.
config: ../configs/hexapod_walk.yaml
set:
  references.vx: {steps: [[2.0, 0.4]]}
  levels.gait.gait.step_height: 0.05      # the defaults, written so that trial 0 has them
  levels.gait.gait.placement: 2.0
  disturbances: [{kind: velocity, target: body, random: {every: 3.0, magnitude: 0.3, axes: [0, 1], start: 3.0}}]
params:
  levels.gait.gait.period: 0.3:1.0                              # s, 0.4
  levels.gait.gait.duty: 0.5:0.7                                # 0.5 (tripod: >= 0.5)
  levels.gait.gait.step_height: 0.03:0.08                       # m, 0.05
  levels.gait.gait.placement: 0.5:8:log                         # 1/s, 2
  levels.body.controllers.surge.kp: 0.2:3:log                   # 0.8 (a body velocity, m/s)
  levels.body.controllers.surge.ki: 0.5:10:log                  # 2.5
  levels.body.controllers.height.kp: 10:40:log                  # 20
maximize: plant.mean_vx                   # m/s over the plant window [10 s, end)
aggregate: worst                          # the slowest of the 3 seeds
seeds: 3
trials: 60
sampler: tpe
sampler_seed: 0
claims: false                             # only falls (and failed runs) are infeasible
baseline: true
