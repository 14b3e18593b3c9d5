"""The legged plant's picture: a camera that follows the body (``hpct run --video``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def follow(plant: Any, size: tuple[int, int] | None = None) -> np.ndarray:
    """The camera follows the body: aimed at it from behind-left, turning with its
    heading (smoothed, so a wobble does not shake the picture); RGB, ``size`` (w, h)."""
    import pybullet

    c = plant._client  # drawing changes nothing restoring the state would not undo
    pos, orn = c.getBasePositionAndOrientation(plant.robot)
    heading = math.degrees(c.getEulerFromQuaternion(orn)[2])
    yaw = plant.__dict__.get("_camera_yaw")  # drawing only: never read by the physics
    if yaw is None or size is None:
        yaw = heading
    else:  # follow the heading with a lag of a few frames (shortest way round)
        yaw += 0.2 * ((heading - yaw + 180.0) % 360.0 - 180.0)
    plant.__dict__["_camera_yaw"] = yaw
    w, h = (320, 240) if size is None else size
    cam_yaw = 45.0 if size is None else yaw - 45.0
    view = c.computeViewMatrixFromYawPitchRoll(pos, 1.4, cam_yaw, -25.0, 0.0, 2)
    proj = c.computeProjectionMatrixFOV(60.0, w / h, 0.05, 20.0)
    w, h, rgb, _, _ = c.getCameraImage(w, h, view, proj,
                                       renderer=pybullet.ER_TINY_RENDERER)
    return np.asarray(rgb, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()
