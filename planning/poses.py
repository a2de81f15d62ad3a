"""Small pose constructions the planners share: a gripper pointing down, level directions."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from cutpour.kinematics.reproducible import dot, norm

__all__ = ["down_pose", "level_unit", "level_axes"]


def down_pose(point: np.ndarray, closing: np.ndarray) -> pin.SE3:
    """A gripper pose pointing straight down at ``point``, fingers closing along ``closing``."""
    x = np.array([0.0, 0.0, -1.0])
    y = np.asarray(closing, dtype=float)
    y = y - dot(y, x) * x
    y /= norm(y)
    return pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.asarray(point, dtype=float))


def level_unit(vector: np.ndarray) -> np.ndarray | None:
    """``vector`` made level (its z dropped) and of unit length; None when it is (nearly) vertical."""
    level = np.array([vector[0], vector[1], 0.0])
    length = norm(level)
    return level / length if length > 1e-6 else None


def level_axes(pose: pin.SE3) -> list[np.ndarray]:
    """The axes of ``pose``'s frame that a motion can come in level along (unit, level): not
    those within 30 degrees of vertical."""
    axes = [np.array([axis[0], axis[1], 0.0]) for axis in pose.rotation.T]
    return [axis / norm(axis) for axis in axes if norm(axis) >= 0.5]
