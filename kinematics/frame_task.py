"""Frame task: bring a frame (gripper, or a tool held by it) to a target pose."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from .exceptions import ShapeError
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

    The error has six rows: position (target minus current, root-frame axes, metres)
    then orientation (``log3(R^T R_target)``, axes of the frame itself, radians).
    ``position_cost`` and ``orientation_cost`` weigh them, per axis if given three values;
    an orientation cost of 0 leaves rotation about that axis of the frame free (a knife
    may turn about its blade normal, a cup about its axis). Rows of zero cost are dropped.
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
        self._rot_rows = self._rows[self._rows >= 3] - 3
        self._pos_rows = self._rows[self._rows < 3]
        self._all_position = len(self._pos_rows) == 3
        self._all_rotation = len(self._rot_rows) == 3
        self._unweighted = len(self._rows) == 6 and bool((weights == 1.0).all())

    def set_target(self, target: pin.SE3) -> None:
        """Move the target (a copy is kept)."""
        self.target = target.copy()

    def compute_error(self, robot: RobotModel) -> np.ndarray:
        """Six-row error at the configuration last handed to ``robot.data`` (see class doc)."""
        pose = robot.data.oMf[robot.frame_id(self.frame)]
        return self._error(pose)[0]

    def _error(self, pose: pin.SE3) -> tuple[np.ndarray, np.ndarray]:
        rotation_to_target = pose.rotation.T @ self.target.rotation
        error = np.empty(6)
        error[:3] = self.target.translation - pose.translation
        error[3:] = pin.log3(rotation_to_target)
        return error, rotation_to_target

    def compute_weighted(self, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
        """``(J, e)``: weighted Jacobian rows and error such that ``e - J dq`` is the error after
        a joint displacement ``dq`` (to first order). ``robot.data`` must hold the joint
        Jacobians of the current configuration (``pin.computeJointJacobians``)."""
        return self.linearize(robot)[:2]

    def linearize(self, robot: RobotModel) -> tuple[np.ndarray, np.ndarray, float, float]:
        """``(J, e, position error m, orientation error rad)``: :meth:`compute_weighted` plus the
        unweighted residual norms over the constrained axes, from one kinematics pass."""
        model, data = robot.model, robot.data
        fid = robot.frame_id(self.frame)
        pose = pin.updateFramePlacement(model, data, fid)
        rotation_to_target = pose.actInv(self.target).rotation  # R^T R_target
        error = np.empty(6)
        error[:3] = self.target.translation - pose.translation
        error[3:] = pin.log3(rotation_to_target)
        # Linear rows: the frame origin's velocity in root axes (LOCAL_WORLD_ALIGNED).
        # Angular rows: R -> R exp(w) gives log3(exp(-w) R^T R_t) = e - Jlog3^T w to first order.
        jac = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        jac[3:] = pin.Jlog3(rotation_to_target).T @ pin.getFrameJacobian(model, data, fid, pin.LOCAL)[3:]
        position_error = error[:3] if self._all_position else error[:3][self._pos_rows]
        rotation_error = error[3:] if self._all_rotation else error[3:][self._rot_rows]
        norms = math.sqrt(position_error @ position_error), math.sqrt(rotation_error @ rotation_error)
        if self._unweighted:
            return jac, error, *norms
        rows, weights = self._rows, self._weights
        return jac[rows] * weights[:, None], error[rows] * weights, *norms

    def residual_norms(self, robot: RobotModel) -> tuple[float, float]:
        """(position error in m, orientation error in rad) over the constrained axes."""
        pose = robot.data.oMf[robot.frame_id(self.frame)]
        error = self._error(pose)[0]
        return float(np.linalg.norm(error[:3][self._pos_rows])), float(np.linalg.norm(error[3:][self._rot_rows]))

    def __repr__(self) -> str:
        return f"FrameTask({self.frame!r}, target={self.target.translation.round(4).tolist()})"
