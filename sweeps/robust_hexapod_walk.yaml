# The walking hexapod (configs/hexapod_walk.yaml: a tripod gait at 0.1 m/s) over
# randomised physics, sensing and actuation, scored by that config's own claims (no fall;
# over the plant window from 10 s: mean speed within the config's band, lateral drift,
# tilt, touchdown error). Each seed draws from the union of published training ranges
# (docs/robustness.md): friction 0.1-3.0, payload -1..+3 kg, every link's mass +-20 %,
# centre of mass +-5 cm, motor strength 0.9-1.1, joint offsets +-0.02 rad, legged_gym's
# sensor noise, 0-6 control ticks of actuation lag above the joint-rate level, and 1 m/s
# pushes every 15 s. The run is shortened to 20 s (the claims' window [10 s, end) is then
# 10 s long, with the push at 15 s in it). `hpct sweep` prints the fraction of draws that
# held every claim and the worst draw. Run from the repository root (held-out draws: add
# --set seed=1000):
#   hpct sweep sweeps/robust_hexapod_walk.yaml --workers 1
name: robust_hexapod_walk
description: >
  configs/hexapod_walk.yaml's claims over draws of the union of published randomisation
  ranges (friction, mass, centre of mass, motors, encoders, sensor noise, lag, pushes).
config: ../configs/hexapod_walk.yaml
set:
  timing.duration: 20.0
  plant.params.randomise:
    friction: [0.1, 3.0]            # walk-these-ways
    payload: [-1.0, 3.0]            # walk-these-ways, kg on the base
    link_mass_scale: [0.8, 1.2]     # pybullet's Minitaur randomiser
    com_offset: 0.05                # Isaac Lab, m per axis
    motor_strength: [0.9, 1.1]      # walk-these-ways
    joint_offset: 0.02              # walk-these-ways' motor offset, rad
    noise: {joint_position: 0.01, joint_velocity: 1.5, body_rate: 0.2}   # legged_gym
    actuation_delay: [0, 6]         # control ticks (1/240 s each here)
    delay_above: joints             # the lag enters above the joint-rate servo, as the
                                    # published lag enters above a PD servo (the lag at
                                    # the joints too: --set ...delay_above=null)
  disturbances:                     # legged_gym: up to 1 m/s every 15 s
    - kind: velocity
      target: body
      random: {every: 15.0, magnitude: 1.0, axes: [0, 1], start: 15.0}
seeds: 200
metrics:
  - passed                      # 1: every claim of the config holds
  - plant.fell
  - plant.mean_vx                       # m/s over [10 s, end)
  - plant.lateral_drift                 # m
  - plant.max_rel_tilt_deg              # deg
