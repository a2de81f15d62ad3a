"""One step of differential inverse kinematics as a QP (pink's ``solve_ik``, box limits).

The step ``dq`` minimises the weighted sum of task errors left after it,
``sum_i ||e_i - J_i dq||^2 + damping ||dq||^2``, subject to every limit as a hard bound.
Several frame tasks share one stacked Jacobian, so two grippers and the torso that carries
both are solved together (the dual-arm IK of seed 002).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from .frame_task import FrameTask
from .limits import ConfigurationLimit, VelocityLimit, box_bounds
from .posture_task import PostureTask
from .qp import DEFAULT_SOLVER, solve_box_qp
from .reproducible import dot, matmul
from .robot import RobotModel

__all__ = ["solve_ik", "build_qp", "StepQP"]

Task = FrameTask | PostureTask


class StepQP(NamedTuple):
    """The QP of one step, and the frame tasks' residuals it was built from."""

    hessian: np.ndarray
    linear: np.ndarray
    cost: float  # weighted squared error of all tasks (before the step)
    position_error_m: float  # largest over the frame tasks
    rotation_error_rad: float


def build_qp(
    robot: RobotModel,
    positions: np.ndarray,
    tasks: Sequence[Task],
    damping: float,
    gain: float = 1.0,
    error_damping: float = 0.0,
) -> StepQP:
    """Hessian and linear term of the step QP at ``positions``.

    The damping on the diagonal is ``damping + error_damping * cost`` (Levenberg-Marquardt
    with Sugihara's rule when ``error_damping > 0``). ``robot.data`` must hold the joint
    Jacobians at ``positions`` (``pin.computeJointJacobians``), so that several tasks share
    one kinematics pass.
    """
    if len(tasks) == 1 and isinstance(tasks[0], FrameTask):  # the common case, kept lean
        jac, err, position_error, rotation_error = tasks[0].linearize(robot)
    else:
        jacobians, errors = [], []
        position_error = rotation_error = 0.0
        for task in tasks:
            if isinstance(task, PostureTask):
                jac, err = task.compute_weighted_at(robot, positions)
            else:
                jac, err, pos, rot = task.linearize(robot)
                position_error = max(position_error, pos)
                rotation_error = max(rotation_error, rot)
            jacobians.append(jac)
            errors.append(err)
        jac = np.vstack(jacobians)
        err = np.concatenate(errors)
    jac_t = jac.T
    cost = dot(err, err)
    hessian = matmul(jac_t, jac)
    hessian += (damping + error_damping * cost) * robot.identity
    linear = matmul(jac_t, err)
    linear *= -gain
    return StepQP(hessian, linear, cost, position_error, rotation_error)


def solve_ik(
    robot: RobotModel,
    positions: np.ndarray,
    tasks: Sequence[Task],
    dt: float,
    *,
    limits: Sequence | None = None,
    active: np.ndarray | None = None,
    damping: float = 1e-9,
    gain: float = 1.0,
    solver: str = DEFAULT_SOLVER,
) -> np.ndarray:
    """Joint velocities (size nv, rad/s or m/s) that best achieve ``tasks`` in one step of ``dt`` s.

    ``limits`` default to the URDF position and velocity limits; ``active`` is a boolean
    mask of the joints allowed to move (default: all). ``gain`` in (0, 1] is the fraction
    of the task error corrected in this step.
    """
    positions = robot.check_positions(positions)
    if limits is None:
        limits = [ConfigurationLimit(robot), VelocityLimit(robot)]
    pin.computeJointJacobians(robot.model, robot.data, robot.to_q(positions))
    qp = build_qp(robot, positions, tasks, damping, gain)
    lower, upper = box_bounds(list(limits), positions, dt, active)
    step = solve_box_qp(qp.hessian, qp.linear, lower, upper, solver)
    if active is not None:
        step[~np.asarray(active, dtype=bool)] = 0.0  # exactly, whatever the solver's rounding
    return step / dt
