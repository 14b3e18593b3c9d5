# yaml-language-server: $schema=../schema/hpct.schema.json
extends: backhoe4.yaml
name: backhoe4_k_half
description: >
  backhoe4.yaml with the general equaliser a3 - k a2 = 0 at k = 0.5 instead of 1: the
  third joint's exterior angle is held at 0.5 times the second's. The start pose has the
  bucket where backhoe4's has it ((2.3, 0.5), -60 deg) with a3 = 0.5 a2, so the equaliser
  starts satisfied. Same gains, traverse and claims. See docs/backhoe.md.
plant:
  params:
    initial_deg: [44.627, -104.069, -52.034, 51.476]  # bucket at (2.3, 0.5), -60 deg, a3 = 0.5 a2
levels:
  - name: bucket
    controllers:
      - {name: equalise23, perceive: {a3: 1.0, a2: -0.5}}
