"""The legged robot on pybullet, one module per concept.

========================  =============================================================
``body``, ``body_urdf``   the robot: the built-in procedural one or a URDF robot, behind
                          one interface (joints, limits, mass, kinematics, loading)
``procedural``            the built-in robot's geometry, forward kinematics and URDF text
``urdf_model``            a URDF file read in numpy: its legs as joint chains
``pose``                  the pose fit of the body over its feet
``sensing``               contact, stance, the pose's plane, odometry
``gyro``                  the yaw gyro: the heading integrated, with bias and noise
``workspace``             how far each foot can move from its home within the joint limits
``terrain``               flat, rough, stairs, slope (a registry users add to)
``objects``               food and landmarks
``events``                disturbances, falls
``randomise``             physics drawn per run; encoder errors, noise and delays
``world``                 the pybullet world, its settings and its reuse
``params``                the nested parameters, and where each old flat name went
``interface``             the signals, actuators and metrics the plant offers
``metrics``               the task metrics of a recorded run
``camera``                the picture: a camera following the body
``plant``                 the plant composing them (``pybullet:legged``, ``pybullet:urdf``)
========================  =============================================================

Nothing here imports pybullet at import time: the plant's methods import it when a world
is built, so ``hpct validate`` works from the parameters alone.
"""
