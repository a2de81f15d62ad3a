"""Full inverse kinematics: iterate QP steps to tolerance, restarting from random seeds.

Each iteration is one Levenberg-Marquardt step solved as a box-constrained QP (see
:func:`~cutpour.kinematics.solve_ik.build_qp`), with the damping grown with the error
(Sugihara's rule) so far targets take safe steps and near ones converge quadratically.
Joint limits are hard bounds of every step, so no iterate, and no answer, leaves them; a
step may cover only 70% of the way to a limit, so the arm slows down before it.
When an attempt stalls (a step changed the error by under 1%, as when a joint limit holds
the arm; or the error has not dropped 10% in five steps; or 25 steps went by) it restarts
from uniformly random joint positions; the random generator is seeded, so the same query
always gives the same answer.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from .exceptions import QPSolverError, ShapeError
from .frame_task import FrameTask
from .posture_task import PostureTask
from .qp import DEFAULT_SOLVER, solve_box_qp, solve_constrained_qp
from .robot import RobotModel
from .solve_ik import build_qp
from .steps import step as planning_step

__all__ = ["IKResult", "solve_pose"]

_ATTEMPT_ITERATIONS = 25
_STALL_WINDOW = 5
_STALL_RATIO = 0.81  # squared error must drop 19% (the error 10%) over the window
_STUCK_CHANGE = 0.01  # a step that changes the squared error by under 1%: held at a limit


@dataclass(frozen=True)
class IKResult:
    """What :func:`solve_pose` found.

    ``positions`` is always within the joint limits: the solution when ``success``, the
    best configuration found otherwise. The errors are the largest over the frame tasks.
    """

    positions: np.ndarray
    success: bool
    position_error_m: float
    rotation_error_rad: float
    iterations: int
    restarts: int
    collision: Any = None  # a Proximity: what the solution found would pass into

    @property
    def reason(self) -> str:
        """Why it failed, in words ('' on success)."""
        if self.success:
            return ""
        if self.collision is not None:
            return f"the only joint positions found put {self.collision.describe('').replace('  ', ' ')}"
        return (
            f"no joint positions reach the target within the limits: "
            f"{self.position_error_m * 1000:.1f} mm and {math.degrees(self.rotation_error_rad):.2f} deg "
            f"remain after {self.iterations} iterations and {self.restarts} restarts"
        )


#: How many plain IK iterations (no distance constraints: about 0.03 ms each) make one
#: planning step (cutpour.kinematics.steps).
_PLAIN_ITERATIONS_PER_STEP = 8

def solve_pose(
    robot: RobotModel,
    tasks: Sequence[FrameTask | PostureTask],
    seed: np.ndarray | None = None,
    *,
    tolerance_m: float = 1e-5,
    tolerance_rad: float = 1e-5,
    max_iterations: int = 300,
    restarts: bool = True,
    active: np.ndarray | None = None,
    max_step: float = 1.0,
    limit_gain: float = 0.7,
    rng: int | np.random.Generator = 0,
    time_budget_s: float | None = None,
    solver: str = DEFAULT_SOLVER,
    damping: float = 1e-9,
    error_damping: float = 1e-3,
    avoid: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray] | None] | None = None,
) -> IKResult:
    """Joint positions that put every frame task on its target.

    ``seed`` (default: mid-limits) is where the first attempt starts; ``active`` masks the
    joints allowed to move (the others keep their seed value). Success means every frame
    task is within ``tolerance_m`` in position and ``tolerance_rad`` in orientation (over
    its constrained axes). ``restarts=False`` makes a purely local solve from the seed, as a
    trajectory needs. ``max_iterations`` counts steps over all attempts; ``time_budget_s``,
    if given, also stops on the wall clock (benchmarks only: it makes results depend on
    the machine). Continuous joints come back unwrapped next to the seed.

    ``max_step`` bounds each joint's move per iteration (rad or m); ``limit_gain`` is the
    fraction of the distance to a joint limit one iteration may cover (pink's
    ``config_limit_gain``): below 1 an attempt slows down before a limit instead of
    sticking to it, which cuts the restarts four-fold on the PR2.

    ``avoid``, given joint positions (with the joint Jacobians computed there), returns rows
    ``G dq <= h`` that every step must keep (a collision scene's distance constraints): the
    iterates then slide along obstacles instead of passing through them.
    """
    if not any(isinstance(t, FrameTask) for t in tasks):
        raise ShapeError("IK tasks", "at least one FrameTask", [type(t).__name__ for t in tasks])
    seed = robot.neutral() if seed is None else robot.check_positions(seed, "IK seed").copy()
    model, data = robot.model, robot.data
    lower, upper = robot.lower, robot.upper
    # The step box: joint limits intersected with the trust region; pinned joints get 0.
    # (Positions never leave the limits, so the two boxes always intersect.)
    free = np.ones(robot.nv, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    step_floor = np.where(free, -max_step, 0.0)
    step_ceiling = np.where(free, max_step, 0.0)
    # step bounds = gain * (limit - positions), as gain * limit - gain * positions
    gained_lower, gained_upper = limit_gain * lower, limit_gain * upper
    single_q, single_v = robot._single_q, robot._single_v
    pinned = None if active is None else ~free
    started = time.perf_counter() if time_budget_s is not None else 0.0
    generator: np.random.Generator | None = rng if isinstance(rng, np.random.Generator) else None

    positions = np.clip(seed, lower, upper)
    q = robot.to_q(positions)
    best = (math.inf, positions, math.inf, math.inf)
    history: list[float] = []
    n_restarts = 0
    qp_failed = False
    success = False
    iteration = 0
    while True:
        # an iteration kept off obstacles is a step (its distance query is most of it); plain
        # ones are a step every _PLAIN_ITERATIONS_PER_STEP
        if avoid is not None or iteration % _PLAIN_ITERATIONS_PER_STEP == 0:
            planning_step()
        pin.computeJointJacobians(model, data, q)
        qp = build_qp(robot, positions, tasks, damping, 1.0, error_damping)
        iteration += 1
        if qp.cost < best[0]:
            best = (qp.cost, positions, qp.position_error_m, qp.rotation_error_rad)
        if qp.position_error_m <= tolerance_m and qp.rotation_error_rad <= tolerance_rad:
            success = True
            best = (qp.cost, positions, qp.position_error_m, qp.rotation_error_rad)
            break
        if iteration >= max_iterations:
            break
        if time_budget_s is not None and time.perf_counter() - started > time_budget_s:
            break
        history.append(qp.cost)
        stalled = qp_failed or (len(history) > 1 and abs(qp.cost - history[-2]) < _STUCK_CHANGE * history[-2]) or (
            len(history) > _STALL_WINDOW and qp.cost > _STALL_RATIO * history[-1 - _STALL_WINDOW]
        )
        if stalled or len(history) >= _ATTEMPT_ITERATIONS:
            if not restarts:
                break
            if generator is None:
                generator = np.random.default_rng(rng)
            positions = robot.random_positions(generator)
            if active is not None:
                positions = np.where(active, positions, seed)
            q = robot.to_q(positions)
            history = []
            qp_failed = False
            n_restarts += 1
            continue
        shift = limit_gain * positions
        step_lower = gained_lower - shift
        np.maximum(step_lower, step_floor, out=step_lower)
        step_upper = gained_upper - shift
        np.minimum(step_upper, step_ceiling, out=step_upper)
        try:
            rows = avoid(positions) if avoid is not None else None
            if rows is None:
                step = solve_box_qp(qp.hessian, qp.linear, step_lower, step_upper, solver)
            else:
                step = solve_constrained_qp(qp.hessian, qp.linear, step_lower, step_upper, *rows)
        except QPSolverError:  # an iterative backend gave up: treat it as a stalled attempt
            qp_failed = True
            continue
        qp_failed = False
        if pinned is not None:
            step[pinned] = 0.0  # exactly: a QP solver may return 1e-15 for a [0, 0] bound
        positions = positions + step
        np.maximum(positions, lower, out=positions)
        np.minimum(positions, upper, out=positions)
        q = pin.integrate(model, q, step)
        q[single_q] = positions[single_v]  # exact, and clamped like positions

    found = robot.nearest_turn(best[1], seed)
    return IKResult(found, success, best[2], best[3], iteration, n_restarts)
