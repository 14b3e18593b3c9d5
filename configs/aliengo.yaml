# yaml-language-server: $schema=../schema/hpct.schema.json
extends: a1.yaml
name: aliengo
description: >
  Unitree Aliengo from the URDF that comes with pybullet: it rises from its folded rest pose to
  0.37 m and holds its body still. Six body controllers set joint-rate references through
  the `kinematic` linkage (generated from the URDF's kinematics at the standing pose);
  twelve PI joint-rate controllers set the joint torques. See docs/urdf.md.
plant:
  params: {body: {urdf: aliengo}}
levels: [{name: joints, defaults: {kp: 5.0, ki: 160.0}}]
references:
  height: 0.37
