"""The arm's reach bound: it never turns down a pose some joint positions reach, and it turns
down a pose just past the stretched arm, where IK runs all its iterations and fails."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, FrameTask, solve_pose
from cutpour.kinematics.arm_reach import REACH_SLACK_M, arm_reach


@pytest.mark.parametrize("arm", ["right", "left"])
def test_no_pose_the_arm_reaches_is_beyond_its_reach(pr2, arm: str) -> None:
    """Random joint positions (torso included), the robot anywhere: the gripper's pose there is
    never ruled out; the stretched arm comes within a few millimetres of the bound."""
    rng = np.random.default_rng(5)
    bound = arm_reach(pr2, arm)
    nearest = -np.inf
    for _ in range(2000):
        positions = pr2.random_positions(rng)
        base = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, rng.uniform(-np.pi, np.pi)), np.array([*rng.uniform(-2, 2, 2), 0.0]))
        reached = base * pr2.frame_pose(positions, PR2_GRIPPER_FRAMES[arm])
        beyond = bound.beyond(positions, base.actInv(reached))
        assert beyond <= 1e-9
        nearest = max(nearest, beyond)
    stretched = pr2.neutral()
    for name in PR2_ARM_JOINTS[arm]:
        stretched[pr2.joint_index(name)] = 0.0
    assert bound.beyond(stretched, pr2.frame_pose(stretched, PR2_GRIPPER_FRAMES[arm])) == \
        pytest.approx(0.0, abs=1e-9)  # the straight arm is the bound
    assert nearest < 0.0


def test_a_pose_past_the_stretched_arm_is_out_of_reach_and_ik_agrees(pr2) -> None:
    arm = "right"
    stretched = pr2.neutral()
    for name in PR2_ARM_JOINTS[arm]:
        stretched[pr2.joint_index(name)] = 0.0
    tool = pr2.frame_pose(stretched, PR2_GRIPPER_FRAMES[arm])
    past = pin.SE3(tool.rotation, tool.translation + tool.rotation[:, 0] * 0.02)  # 2 cm further out
    assert arm_reach(pr2, arm).beyond(stretched, past) == pytest.approx(0.02, abs=1e-9)
    assert arm_reach(pr2, arm).beyond(stretched, past) > REACH_SLACK_M
    result = solve_pose(pr2, [FrameTask(PR2_GRIPPER_FRAMES[arm], past)], stretched,
                        active=pr2.joint_mask(PR2_ARM_JOINTS[arm]), max_iterations=300, tolerance_m=1e-4,
                        tolerance_rad=1e-3)
    assert not result.success and result.iterations == 300  # what the bound spares: all of them
