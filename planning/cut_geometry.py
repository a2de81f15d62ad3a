"""The poses of a cut (thesis chapters 4-5): the blade over a cut point, its slice-up and
slice-down heights, which way round the knife is held, and the hand holding the food's end.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.kinematics.reproducible import dot, matmul, norm

from .grasps import LIFT_M, edge_pose, width_across
from .reach import gripper_reach, held_pose
from .scene import GRASP_TIPS_INTO_M, clear_of_surface, surface_height, surface_under

if TYPE_CHECKING:
    from .state import PlanningState, Senses

__all__ = ["ABOVE_M", "BOARD_M", "HOLD_LEANS_DEG", "blade_edge", "slice_height", "handle_to_robot", "blade_target",
           "hold_grasp"]


#: The blade's slice-up height above the food (m).
ABOVE_M = 0.03
#: The slice-down pose above the food's bottom (m), thesis: 2 mm.
BOARD_M = 0.002
#: How far a hold leans in over the food from straight down (deg), the first the arm reaches.
HOLD_LEANS_DEG = (30.0, 15.0, 0.0)


def blade_edge(state: PlanningState, arm: str) -> pin.SE3 | None:
    """Where the edge of the knife ``arm`` holds is (the robot's record of its grasp and the
    joint states), or None when it holds no tool."""
    held = state.grasps.get(arm)
    seen = state.senses.perceive(held.name) if held is not None else None
    if seen is None or seen.knowledge.tool is None or state.senses.holding(arm) != held.name:
        return None
    return held_pose(state, arm) * edge_pose(seen)


def slice_height(food: Any, pose_name: str) -> float:
    """See :meth:`_BladeLeaf.height`. Knowledge poses are written from the food's bottom (the
    thesis' convention), the world's frame is at the food's centre."""
    pose = food.knowledge.poses.get(pose_name)
    if pose is not None:
        return float(pose.xyz[2]) - food.half[2]
    return food.half[2] + ABOVE_M if pose_name == "slice_up" else -food.half[2] + BOARD_M


def handle_to_robot(senses: Senses, food: Any) -> bool:
    """Whether the blade must be turned half a turn from the food's axes for the knife's
    handle (edge frame +y) to point towards the robot: the natural way to hold it."""
    pose = senses.detect(food.name)
    return bool(matmul(pose.rotation[:, 1], senses.base.translation - pose.translation) < 0)


def blade_target(senses: Senses, food: Any, at: np.ndarray, height: float, turned: bool) -> pin.SE3:
    """The knife edge over the cut point ``at`` (world), ``height`` over the food's centre,
    blade across the food (along its y), turned half a turn about the vertical if ``turned``."""
    pose = senses.detect(food.name)
    along = float(pose.actInv(np.asarray(at, dtype=float))[0])  # the cut point on today's body
    rotation = matmul(pose.rotation, pin.rpy.rpyToMatrix(0.0, 0.0, math.pi)) if turned else pose.rotation
    return pin.SE3(rotation, pose * np.array([along, 0.0, height]))


def hold_grasp(state: PlanningState, arm: str, food: Any, pose: pin.SE3, x: float) -> tuple[pin.SE3, pin.SE3]:
    """Where ``hold`` grasps a food at ``x`` along it, and its way in from above (the resolver
    checks the same): from above, leaning in over the food, so that the wrist and forearm stay
    outside its end, out of the knife's way; less, or not at all, where the arm does not reach
    so."""
    point = pose * np.array([x, 0.0, 0.0])
    inward = -math.copysign(1.0, x) * pose.rotation[:, 0]
    inward[2] = 0.0
    inward /= max(norm(inward), 1e-9)
    for lean in HOLD_LEANS_DEG:
        approach = np.array([0.0, 0.0, -math.cos(math.radians(lean))]) + math.sin(math.radians(lean)) * inward
        closing = pose.rotation[:, 1] - dot(pose.rotation[:, 1], approach) * approach
        closing /= norm(closing)
        grasp = pin.SE3(np.column_stack([approach, closing, np.cross(approach, closing)]), point)
        grasp = clear_of_surface(state, arm, grasp, width_across(food, pose, grasp),
                                 surface_height(state, surface_under(state, pose)), GRASP_TIPS_INTO_M)
        above = pin.SE3(grasp.rotation, grasp.translation + [0, 0, LIFT_M])
        if all(gripper_reach(state, arm, target).success for target in (grasp, above)):
            break
    return grasp, above
