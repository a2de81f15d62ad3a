"""Posture task: a regulariser that pulls joints towards reference positions."""

from __future__ import annotations

import numpy as np

from .exceptions import ShapeError
from .robot import RobotModel

__all__ = ["PostureTask"]


class PostureTask:
    """Keep joint positions near ``reference`` (size nv) with weight ``cost`` (per joint or one).

    Typically a small cost, so it only acts in the null space of the frame tasks: it picks
    the elbow of a 7-DoF arm and keeps trajectories away from odd configurations.
    """

    def __init__(self, reference: np.ndarray, cost: float | np.ndarray = 1e-3):
        self.reference = np.asarray(reference, dtype=float).copy()
        cost = np.broadcast_to(np.asarray(cost, dtype=float), self.reference.shape)
        if not np.all(np.isfinite(cost)) or np.any(cost < 0):
            raise ShapeError("posture cost", "costs >= 0", cost.tolist())
        self._weights = np.sqrt(cost)
        self._rows = np.flatnonzero(self._weights > 0)

    def compute_weighted_at(self, robot: RobotModel, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(J, e)`` in the frame-task convention: ``e - J dq`` is the posture error after ``dq``."""
        if self.reference.shape != (robot.nv,):
            raise ShapeError("posture reference", f"{robot.nv} joint positions", self.reference.shape)
        rows, w = self._rows, self._weights[self._rows]
        jac = np.zeros((len(rows), robot.nv))
        jac[np.arange(len(rows)), rows] = w
        return jac, (self.reference - positions)[rows] * w
