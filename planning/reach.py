"""What an arm reaches and holds, asked of a planning state: IK of a gripper to a world pose,
where a held object is by the robot's record of its grasp, an object's pose from a few looks.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, FrameTask, solve_pose
from cutpour.kinematics.arm_reach import REACH_SLACK_M, arm_reach
from cutpour.kinematics.inverse import IKResult
from cutpour.kinematics.reproducible import matmul

from .failure import NodeFailure
from .state import HeldThing

if TYPE_CHECKING:
    from cutpour.robot_interface import Seen

    from .state import PlanningState, Senses

__all__ = ["REACH_TOLERANCE", "LOOKS", "gripper_reach", "reach_each", "held_pose", "held_now", "looked_at",
           "scene_object"]

#: How close a motion's IK must get (the world's, not the benchmark's 1e-5): m and rad.
REACH_TOLERANCE = {"tolerance_m": 1e-4, "tolerance_rad": 1e-3}
#: How many detections a resolver averages.
LOOKS = 4


def gripper_reach(state: PlanningState, arm: str, pose_world: pin.SE3, iterations: int = 300) -> IKResult:
    """IK of ``arm``'s gripper to a world pose from the arm's current joints, only that arm
    moving: the ``IKResult`` tells whether the arm can get there (resolvers check key poses).
    A pose whose wrist is beyond the arm's reach from the shoulder fails without IK, short by
    at least how far beyond it is (cutpour.kinematics.arm_reach)."""
    kin = state.robot
    target, start = state.base.actInv(pose_world), state.joint_positions()
    question = (id(kin), arm, target.homogeneous.tobytes(), start.tobytes(), iterations)

    def answer_it() -> IKResult:
        beyond = arm_reach(kin, arm).beyond(start, target)
        if beyond > REACH_SLACK_M:  # no joint positions put the gripper there: no IK to try
            return IKResult(start.copy(), False, beyond, 0.0, 0, 0)
        return solve_pose(kin, [FrameTask(PR2_GRIPPER_FRAMES[arm], target)], start,
                          active=kin.joint_mask(PR2_ARM_JOINTS[arm]), max_iterations=iterations, **REACH_TOLERANCE)

    answer = state.cache.reaches(question, answer_it)
    return dataclasses.replace(answer, positions=answer.positions.copy())  # the kept answer stays as it was


def reach_each(state: PlanningState, arm: str, poses: list[tuple[str, pin.SE3]]) -> tuple[list[tuple], str | None]:
    """Each named world pose reached by ``arm`` (:func:`gripper_reach`): (what, pose, joint
    positions) for each, and None; or those before it and why the first it does not reach
    ("cannot reach the source (26 mm short)")."""
    reached = []
    for what, pose in poses:
        result = gripper_reach(state, arm, pose)
        if not result.success:
            return reached, f"cannot reach {what} ({result.position_error_m * 1000:.0f} mm short)"
        reached.append((what, pose, result.positions))
    return reached, None


def held_pose(state: PlanningState, arm: str) -> pin.SE3:
    """Where the object ``arm`` holds is, by the robot's own record of its grasp."""
    held = state.grasps.get(arm)
    if held is None or state.senses.holding(arm) != held.name:
        raise NodeFailure(f"the {arm} gripper holds no {held.name if held else 'object'}")
    return state.frame_pose(PR2_GRIPPER_FRAMES[arm]) * held_now(state, arm).in_gripper


def held_now(state: PlanningState, arm: str) -> HeldThing:
    """The record of ``arm``'s grasp, brought up to date with the held object's size as seen
    now: a loaf held while slices are cut off it is shorter, and its centre nearer the hand."""
    held = state.grasps[arm]
    seen = state.senses.perceive(held.name)
    if seen is not None:
        held = state.grasps[arm] = held.shortened(seen.half)
    return held


def looked_at(senses: Senses, name: str, looks: int = LOOKS) -> pin.SE3:
    """An object's pose from ``looks`` detections, averaged (position and yaw): what a plan
    that lasts, like the slices of a loaf, is made from."""
    poses = [senses.detect(name) for _ in range(looks)]
    position = np.mean([p.translation for p in poses], axis=0)
    yaw = np.mean(np.unwrap([math.atan2(p.rotation[1, 0], p.rotation[0, 0]) for p in poses]))
    first = poses[0].rotation
    turn = pin.rpy.rpyToMatrix(0.0, 0.0, yaw - math.atan2(first[1, 0], first[0, 0]))
    return pin.SE3(matmul(turn, first), position)


def scene_object(state: PlanningState, name: str) -> Seen:
    """What detection knows of object ``name``, or a NodeFailure saying it is not there."""
    seen = state.senses.perceive(name)
    if seen is None:
        raise NodeFailure(f"no {name} in the scene")
    return seen
