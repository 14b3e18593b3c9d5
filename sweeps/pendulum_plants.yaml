# The pendulum config's gains on 27 plants: cart mass, bob mass and rod length each at
# x0.5, x1 and x2 of the nominal (1 kg, 0.1 kg, 1 m). `passed` is 1 where every claim of
# configs/pendulum.yaml holds (no fall, pole within 30 deg, no track end, both steps
# settled to 2 cm within 6 s, the push recovered before the next step). Run from the
# repository root:
#   hpct sweep sweeps/pendulum_plants.yaml
#   hpct results runs/sweeps/pendulum_plants.sqlite --export plants.csv
name: pendulum_plants
description: >
  configs/pendulum.yaml's claims on the 27 plants of cart mass, bob mass and rod length at
  x0.5, x1 and x2.
config: ../configs/pendulum.yaml
axes:
  plant.params.cart_mass: {values: [0.5, 1.0, 2.0], label: cart_kg}
  plant.params.bob_mass: {values: [0.05, 0.1, 0.2], label: bob_kg}
  plant.params.rod_length: {values: [0.5, 1.0, 2.0], label: rod_m}
seeds: 1                                # the plant and the scenario are deterministic
metrics:
  - passed                              # 1: every claim of the config holds
  - plant.max_angle_deg                 # claim: < 30
  - plant.max_force                     # N; the clip is max_force (60 N)
  - expectations.4.value                # s, settling of the step to +1 m (claim <= 6)
  - expectations.5.value                # s, back within 2 cm after the push (claim < 5.9)
  - expectations.6.value                # s, settling of the step to -1 m (claim <= 6)
