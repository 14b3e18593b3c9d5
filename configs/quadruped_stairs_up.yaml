# yaml-language-server: $schema=../schema/hpct.schema.json
extends: quadruped_walk.yaml
name: quadruped_stairs_up
description: >
  The quadruped crawls (one leg at a time, as quadruped_walk) toward a flight of five 4
  cm risers and 30 cm treads (the first riser 0.8 m ahead) onto a 5 m landing, and up
  it. A swinging foot rises 7 cm above the higher of lift-off and landing before it
  moves forward (`swing: clear`) and comes down until it senses the tread; a supporting
  foot off the ground reaches down for it (`seek`), and one the body has rocked off is
  lowered again (`reseat_after`). Before each change of side the body is shifted toward
  the feet that stay down (`shift`). Two changes from quadruped_walk: a 2.6 s cycle, not
  1.6 s (with the shorter swing a front foot lifted from against a riser did not rise
  clear of it and stuck at the first riser), and a contact ends a swing only after 80 %
  of it, not 60 % (a foot that brushes a riser face on its way over it is not taken to
  have landed there; with 60 %, the flight 5 cm nearer, the body centre passed only
  three risers in 50 s). The stride is capped by the 0.1 m reach, so the commanded 0.1
  m/s becomes about 0.055 m/s, and the body centre passes the last riser at about 38 s.
  See docs/walking.md.
plant:
  params: {terrain: {kind: stairs, riser: 0.04, tread: 0.3, count: 5, landing: 5.0}}
timing: {duration: 45.0}                  # the body centre passes the last riser at ~40 s
levels:
  - name: gait
    gait: {period: 2.6, step_height: 0.07, swing: clear, seek: true, touchdown_after: 0.8}
metrics:
  plant_window: [2.0, null]                # the whole walk, from the start of stepping
expect:                                   # over the walk [2 s, end)
  - {metric: status, eq: ok}
  - {metric: plant.fell, eq: false}
  - {metric: plant.stairs_cleared, eq: 5}              # the body centre passed all five risers
  - {metric: plant.climbed, ge: 0.18}                  # of the 0.2 m the five risers rise
