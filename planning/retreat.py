"""The way a gripper retreats from its work (after a slice, a grasp, a put-down): up, or up and
back, or up and away from the other gripper, or lower and further back, by the first way the
arm planner finds, in a line or a joint move.

The ways, in the order they are tried (thirteen at most):

- the targets, in this order: straight up; up and back towards the robot; up and away from the
  other gripper (the arm that holds the food may be in the way); half as high and twice as far
  back (an arm at the end of its reach: a line only there, then a joint move to any);
- to each target in a straight line, then through joint space with the gripper as it is
  turned, then through joint space turned any way (the way out matters, not its angle);
- last, straight up only half as high (an arm at the end of its reach after a pour gets most
  of the way up).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from cutpour.kinematics import PR2_GRIPPER_FRAMES, FrameTask, JointTrajectory

from .arm import SPEED, ArmPlanner, Move
from .failure import NodeFailure
from .poses import level_unit

if TYPE_CHECKING:
    from .scene import Contacts
    from .state import PlanningState

__all__ = ["RETRACT_ASIDE_M", "RetreatWay", "retreat_ways", "plan_retreat"]

#: How far a retract that cannot go straight up goes aside as well (m).
RETRACT_ASIDE_M = 0.10


@dataclass(frozen=True)
class RetreatWay:
    """One way to retreat: ``how`` the gripper gets to ``target`` ("line": a straight line;
    "move": a joint move, the gripper turned as it is; "loosely": a joint move, turned any
    way), and ``where`` in words."""

    how: str
    target: pin.SE3
    where: str


def retreat_ways(state: PlanningState, arm: str, height: float) -> list[RetreatWay]:
    """The ways ``arm``'s gripper may retreat ``height`` m up from where it is now, in the order
    they are tried (see the module)."""
    gripper = PR2_GRIPPER_FRAMES[arm]
    here = state.frame_pose(gripper)
    up = np.array([0.0, 0.0, height])
    other = state.frame_pose(PR2_GRIPPER_FRAMES["left" if arm == "right" else "right"]).translation
    back, away = level_unit(state.base.translation - here.translation), level_unit(here.translation - other)
    aims = [(up, "straight up")] + [(up + RETRACT_ASIDE_M * d, name) for d, name in
                                    ((back, "up and back"), (away, "up and away from the other gripper"))
                                    if d is not None]
    sides = [d for d in (back, away) if d is not None]
    targets = [(pin.SE3(here.rotation, here.translation + aim), name) for aim, name in aims]
    ways = [RetreatWay("line", target, name) for target, name in targets]
    if sides:
        low = pin.SE3(here.rotation, here.translation + up / 2 + 2 * RETRACT_ASIDE_M * sides[0])
        ways.append(RetreatWay("line", low, "half as high and twice as far back"))
        targets.append((low, "half as high and twice as far back"))
    ways += [RetreatWay("move", target, name) for target, name in targets]
    ways += [RetreatWay("loosely", target, name) for target, name in targets]
    ways.append(RetreatWay("line", pin.SE3(here.rotation, here.translation + up / 2), "straight up, half as high"))
    return ways


def plan_retreat(planner: ArmPlanner, arm: str, ways: list[RetreatWay], positions: np.ndarray,
                 contacts: Contacts | None = None) -> tuple[JointTrajectory, RetreatWay]:
    """The first of ``ways`` the planner finds from ``positions``, and which; NodeFailure
    with why the first could not be when none is found."""
    gripper = PR2_GRIPPER_FRAMES[arm]
    first = None
    for way in ways:
        try:
            if way.how == "line":
                return planner.line(arm, gripper, way.target, positions, "retract", contacts), way
            if way.how == "move":
                return planner.move(arm, gripper, way.target, positions, "retract", SPEED["velocity_scale"],
                                    contacts), way
            return _loosely(planner, arm, way.target, positions, contacts), way
        except NodeFailure as problem:
            first = first or problem
    raise first


def _loosely(planner: ArmPlanner, arm: str, target: pin.SE3, positions: np.ndarray,
             contacts: Contacts | None) -> JointTrajectory:
    """A joint move putting the gripper at ``target``'s position, turned any way."""
    gripper = PR2_GRIPPER_FRAMES[arm]
    guard = planner.guard(arm, contacts)
    task = FrameTask(gripper, planner.to_base(target), orientation_cost=0.0)
    result = planner.clear_solution(arm, task, positions, guard)
    if not result.success:
        raise NodeFailure(f"retract: unreachable with the {arm} arm ({result.reason})")
    goal = pin.SE3(planner.frame_pose(gripper, result.positions).rotation, target.translation)
    return planner.path_to(Move(arm, gripper, goal, positions, result.positions, guard, "retract",
                                SPEED["velocity_scale"]))
