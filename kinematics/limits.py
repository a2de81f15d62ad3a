"""Joint limits as box bounds on one IK step's joint displacement ``dq`` (radians or metres).

Every limit the PR2 needs is a box: position limits bound ``q + dq``, velocity limits bound
``|dq| <= v_max * dt``, and joints a motion must not move are pinned at ``dq = 0``. The QP
of :func:`~cutpour.kinematics.solve_ik` intersects them as hard constraints.
"""

from __future__ import annotations

import numpy as np

from .robot import RobotModel

__all__ = ["ConfigurationLimit", "VelocityLimit", "StepLimit", "box_bounds"]


class ConfigurationLimit:
    """Keep every joint inside its URDF position limits (continuous joints are unbounded)."""

    def __init__(self, robot: RobotModel):
        self.lower = robot.lower.copy()
        self.upper = robot.upper.copy()

    def bounds(self, positions: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        return self.lower - positions, self.upper - positions


class VelocityLimit:
    """Bound each joint's speed by ``scale`` times its URDF velocity limit (rad/s or m/s)."""

    def __init__(self, robot: RobotModel, scale: float = 1.0):
        self.limit = robot.velocity_limit * float(scale)

    def bounds(self, positions: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        return -self.limit * dt, self.limit * dt


class StepLimit:
    """Bound each joint's displacement per step by ``max_step`` (a trust region for full IK)."""

    def __init__(self, robot: RobotModel, max_step: float = 1.0):
        self.upper = np.full(robot.nv, float(max_step))
        self.lower = -self.upper

    def bounds(self, positions: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        return self.lower, self.upper


def box_bounds(
    limits: list, positions: np.ndarray, dt: float, active: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Intersection of the limits' boxes; joints outside the ``active`` mask are pinned.

    Where a joint already sits outside its limits, the box lets it move back in, never
    further out.
    """
    lower = np.full(positions.shape, -np.inf)
    upper = np.full(positions.shape, np.inf)
    for limit in limits:
        lo, hi = limit.bounds(positions, dt)
        np.maximum(lower, lo, out=lower)
        np.minimum(upper, hi, out=upper)
    crossed = lower > upper  # outside a position limit by more than the step can fix
    if np.any(crossed):
        toward = np.where(lower > 0, lower, upper)
        lower[crossed] = np.minimum(0.0, toward[crossed])
        upper[crossed] = np.maximum(0.0, toward[crossed])
    if active is not None:
        lower[~active] = 0.0
        upper[~active] = 0.0
    return lower, upper
