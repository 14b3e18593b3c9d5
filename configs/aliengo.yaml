# yaml-language-server: $schema=../schema/hpct.schema.json
extends: a1.yaml
name: aliengo
description: >
  a1.yaml's controllers on Unitree Aliengo (the URDF that comes with pybullet): it rises
  from its folded rest pose to 0.37 m and holds its body still. See docs/urdf.md.
plant:
  params: {body: {urdf: aliengo}}
levels: [{name: joints, defaults: {kp: 5.0, ki: 160.0}}]
references:
  height: 0.37
