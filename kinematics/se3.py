"""Small helpers on poses (``pinocchio.SE3``): distance between two, and a point between them."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from .reproducible import dot, matmul, norm

__all__ = ["interpolate_pose", "pose_error", "pose_from_xyz_rpy"]


def pose_from_xyz_rpy(xyz, rpy_deg) -> pin.SE3:
    """The pose a YAML file writes as position (m) and roll, pitch, yaw (degrees)."""
    return pin.SE3(pin.rpy.rpyToMatrix(*np.radians(rpy_deg)), np.array(xyz, dtype=float))


def pose_error(a: pin.SE3, b: pin.SE3) -> tuple[float, float]:
    """``(distance in m, rotation angle in rad)`` from pose ``a`` to pose ``b``."""
    offset = b.translation - a.translation
    return math.sqrt(dot(offset, offset)), float(norm(pin.log3(matmul(a.rotation.T, b.rotation))))


def interpolate_pose(start: pin.SE3, goal: pin.SE3, s: float) -> pin.SE3:
    """The pose a fraction ``s`` of the way: straight line for the origin, slerp for the rotation."""
    rotation = matmul(start.rotation, pin.exp3(s * pin.log3(matmul(start.rotation.T, goal.rotation))))
    translation = start.translation + s * (goal.translation - start.translation)
    return pin.SE3(rotation, translation)
