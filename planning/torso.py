"""The torso's height as a planner reads it, and how high it goes."""

from __future__ import annotations

from typing import TYPE_CHECKING

from cutpour.kinematics import PR2_TORSO

if TYPE_CHECKING:
    from cutpour.kinematics import RobotModel

    from .state import PlanningState

__all__ = ["TORSO_TOLERANCE_M", "torso_height", "torso_top"]

#: How near its goal the torso counts as there (m): the world follows its trajectory exactly.
TORSO_TOLERANCE_M = 1e-4


def torso_height(state: PlanningState) -> float:
    """The torso's height, as the robot reads it back (m)."""
    return float(state.joint_positions()[state.robot.joint_index(PR2_TORSO)])


def torso_top(robot: RobotModel) -> float:
    """The highest the torso goes (m, the robot model's limit)."""
    return float(robot.upper[robot.joint_index(PR2_TORSO)])
