# yaml-language-server: $schema=../schema/hpct.schema.json
extends: a1.yaml
name: laikago
description: >
  a1.yaml's controllers on Unitree Laikago (the URDF that comes with pybullet): it rises
  from its folded rest pose to 0.34 m and holds its body still. See docs/urdf.md.
plant:
  params: {body: {urdf: laikago}}
levels:
  - {name: body, defaults: {kp: 2.0}}
  - {name: joints, defaults: {kp: 5.0, ki: 200.0}}
references:
  height: 0.34
