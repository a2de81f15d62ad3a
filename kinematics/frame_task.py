"""Frame task: bring a frame (gripper, or a tool held by it) to a target pose."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from .exceptions import ShapeError
from .reproducible import dot, matmul
from .robot import RobotModel

__all__ = ["FrameTask"]


def _costs(value: float | Sequence[float], what: str) -> np.ndarray:
    if isinstance(value, (int, float)):
        values = [float(value)] * 3
    else:
        values = [float(v) for v in value] if len(value) == 3 else []
    if len(values) != 3 or not all(math.isfinite(v) and v >= 0 for v in values):
        raise ShapeError(what, "a cost >= 0, or three of them", value)
    return np.array(values)


class FrameTask:
    """Drive ``frame`` to ``target`` (a ``pinocchio.SE3`` in the root frame).

    The error is pink's: the body twist ``log6(T_frame^-1 T_target)`` that would carry the
    frame onto the target, linear rows (m) then angular rows (rad), in the axes of the frame
    itself. ``position_cost`` and ``orientation_cost`` weigh them, per axis if given three
    values; a cost of 0 frees that axis: an orientation cost of ``[1, 1, 0]`` lets the frame
    turn about its own z (a cup about its axis, a knife about its blade normal) and the task
    is still met exactly in position. Rows of zero cost are dropped from the QP.
    """

    def __init__(
        self,
        frame: str,
        target: pin.SE3,
        position_cost: float | Sequence[float] = 1.0,
        orientation_cost: float | Sequence[float] = 1.0,
    ):
        if not isinstance(target, pin.SE3):
            raise ShapeError(f"target of frame task {frame!r}", "a pinocchio.SE3", type(target).__name__)
        self.frame = frame
        self.target = target.copy()
        self.position_cost = _costs(position_cost, f"position_cost of {frame!r}")
        self.orientation_cost = _costs(orientation_cost, f"orientation_cost of {frame!r}")
        weights = np.sqrt(np.concatenate([self.position_cost, self.orientation_cost]))
        self._rows = np.flatnonzero(weights > 0)
        self._weights = weights[self._rows]
        self._free_rotation = np.flatnonzero(self.orientation_cost == 0)
        self._unweighted = len(self._rows) == 6 and bool((weights == 1.0).all())

    def set_target(self, target: pin.SE3) -> None:
        """Move the target (a copy is kept)."""
        self.target = target.copy()

    def compute_error(self, robot: RobotModel) -> np.ndarray:
        """The six-row error at the frame placement last computed in ``robot.data``."""
        pose = robot.data.oMf[robot.frame_id(self.frame)]
        return pin.log6(pose.actInv(self.target)).vector

    def compute_weighted(self, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """``(J, e)``: weighted Jacobian rows and error such that ``e - J dq`` is the error after
        a joint displacement ``dq`` (to first order). ``robot.data`` must hold the joint
        Jacobians of the current configuration (``pin.computeJointJacobians``)."""
        return self.linearize(robot)[:2]

    def linearize(self, robot: RobotModel) -> tuple[np.ndarray, np.ndarray, float, float]:
        """``(J, e, position error m, orientation error rad)``: :meth:`compute_weighted` plus the
        distance to the target and the angle to it about the constrained axes, from one
        kinematics pass (this is the inner loop of every IK solve: keep it lean)."""
        model, data = robot.model, robot.data
        fid = robot._frame_ids.get(self.frame) or robot.frame_id(self.frame)
        frame_to_target = pin.updateFramePlacement(model, data, fid).actInv(self.target)
        error = pin.log6(frame_to_target).vector
        # T -> T exp(v) gives log6(exp(-v) T^-1 T_t) = e - Jlog6(T_t^-1 T) v to first order.
        jac = matmul(pin.Jlog6(frame_to_target.inverse()), pin.getFrameJacobian(model, data, fid, pin.LOCAL))
        offset = frame_to_target.translation
        if self._unweighted:
            angles = error[3:]
            return jac, error, math.sqrt(dot(offset, offset)), math.sqrt(dot(angles, angles))
        angles = error[3:].copy()
        angles[self._free_rotation] = 0.0
        position_error = math.sqrt(dot(offset, offset))
        rotation_error = math.sqrt(dot(angles, angles))
        rows, weights = self._rows, self._weights
        return jac[rows] * weights[:, None], error[rows] * weights, position_error, rotation_error

    def __repr__(self) -> str:
        return f"FrameTask({self.frame!r}, target={self.target.translation.round(4).tolist()})"
