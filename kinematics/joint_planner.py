"""Collision-free paths in an arm's joint space, sampled with OMPL's RRT-Connect.

The straight and Cartesian ways of the motion nodes cover most motions. What they miss is a
long move through a narrow passage: a knife lifted at the end of the reach that must come down
over a slice beside the fingers holding the food, where every straight joint move sweeps the
blade through the hand. A sampling planner finds such a passage when one exists; it is the
last way tried, because it is the slowest and its paths are the least predictable.

The planner works on the arm's joints only (the rest of the robot stays where it is). It is
told what is clear by a function of whole joint vectors, so this module knows nothing of the
scene; the caller checks the path it returns densely (OMPL checks each edge only at
``resolution_rad``). Planning is bounded by a count of checks, not by time, so a sweep gives
the same answer on a fast machine and a slow one, and the seed makes it reproducible.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from .robot import RobotModel

__all__ = ["plan_joint_path", "PLAN_CHECKS", "PLAN_RESOLUTION_RAD"]

#: How many configurations the planner may check before it gives up (each check is one query of
#: the collision model: about a millisecond; the simplification of a path found is extra).
PLAN_CHECKS = 4000
#: The longest joint-space step (rad, Euclidean over the arm's joints) between two checks on an
#: edge: at the PR2's reach of about 0.8 m to the tool, a step moves it about 2 cm, and the
#: caller checks the returned path at 1 cm.
PLAN_RESOLUTION_RAD = 0.025

ou.setLogLevel(ou.LogLevel.LOG_NONE)


class _Budget:
    """Stops the planner after a number of checks: the same bound on every machine."""

    def __init__(self, checks: int):
        self.left = checks

    def spend(self) -> None:
        self.left -= 1

    def spent(self) -> bool:
        return self.left <= 0


def plan_joint_path(
    robot: RobotModel,
    start: np.ndarray,
    goal: np.ndarray,
    mask: np.ndarray,
    clear: Callable[[np.ndarray], bool],
    *,
    seed: int = 0,
    checks: int = PLAN_CHECKS,
    resolution_rad: float = PLAN_RESOLUTION_RAD,
) -> list[np.ndarray] | None:
    """Waypoints (whole joint vectors, ``start`` first and ``goal`` last) of a path on which
    only the joints in ``mask`` move, every configuration checked at ``resolution_rad`` being
    ``clear``; simplified (shortcut). A continuous joint goes to the turn of ``goal`` nearest
    ``start`` and stays within half a turn of either. None when none is found within
    ``checks`` checks, or when either end is not clear."""
    start = robot.clip(robot.check_positions(start, "path start"))
    goal = robot.nearest_turn(robot.clip(robot.check_positions(goal, "path goal")), start)
    index = np.flatnonzero(mask)
    if len(index) == 0 or not clear(start) or not clear(goal):
        return None
    low = np.where(robot.continuous, np.minimum(start, goal) - math.pi, robot.lower)[index]
    high = np.where(robot.continuous, np.maximum(start, goal) + math.pi, robot.upper)[index]
    budget = _Budget(checks)

    def whole(state: object) -> np.ndarray:
        positions = start.copy()
        positions[index] = [state[i] for i in range(len(index))]
        return positions

    def valid(state: object) -> bool:
        budget.spend()
        return bool(clear(whole(state)))

    ou.RNG.setSeed(seed + 1)  # OMPL takes 0 as "pick one"
    space = ob.RealVectorStateSpace(len(index))
    bounds = ob.RealVectorBounds(len(index))
    for i, (lo, hi) in enumerate(zip(low, high)):
        bounds.setLow(i, float(lo))
        bounds.setHigh(i, float(hi))
    space.setBounds(bounds)
    space.setLongestValidSegmentFraction(resolution_rad / space.getMaximumExtent())
    setup = og.SimpleSetup(space)
    setup.setStateValidityChecker(valid)
    ends = []
    for positions in (start, goal):
        state = space.allocState()
        for i, value in enumerate(positions[index]):
            state[i] = float(value)
        ends.append(state)
    setup.setStartAndGoalStates(ends[0], ends[1])
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    setup.solve(ob.PlannerTerminationCondition(budget.spent))
    if not setup.haveExactSolutionPath():  # RRT-Connect may report an approximate one
        return None
    setup.simplifySolution()
    path = setup.getSolutionPath()
    corners = [whole(path.getState(k)) for k in range(path.getStateCount())]
    corners[0], corners[-1] = start, goal
    return _short_turns(robot, corners)


def _short_turns(robot: RobotModel, corners: list[np.ndarray]) -> list[np.ndarray]:
    """``corners`` with points put in along any edge on which a continuous joint turns half a
    turn or more: a joint move takes such a joint the short way, which would not be the edge
    the planner checked."""
    out = [corners[0]]
    for a, b in zip(corners, corners[1:]):
        turn = float(np.max(np.abs(b - a)[robot.continuous], initial=0.0))
        pieces = max(1, math.ceil(turn / (0.5 * math.pi)))
        out += [a + (b - a) * (k / pieces) for k in range(1, pieces + 1)]
    return out
