# yaml-language-server: $schema=../schema/hpct.schema.json
extends: a1.yaml
name: mini_cheetah
description: >
  a1.yaml's controllers on MIT Mini Cheetah (the URDF that comes with pybullet): it rises
  from its folded rest pose to 0.28 m and holds its body still. See docs/urdf.md.
plant:
  params: {body: {urdf: mini_cheetah}}
levels: [{name: joints, defaults: {kp: 4.0, ki: 120.0}}]
references:
  height: 0.28
