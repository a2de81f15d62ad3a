"""The sampling planner of an arm's joint space: round an obstacle a straight joint move meets,
reproducible, and honest when there is no way."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cutpour.kinematics import PR2_ARM_JOINTS, RobotModel, joint_motion
from cutpour.kinematics.joint_planner import plan_joint_path

FRAME = "r_gripper_tool_frame"
BALL_RADIUS_M = 0.08


def _arm(pr2: RobotModel, **values: float) -> np.ndarray:
    positions = pr2.neutral()
    for name, value in values.items():
        positions[pr2.joint_index(name)] = value
    return positions


@pytest.fixture(scope="module")
def ends(pr2: RobotModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two configurations of the right arm in front of the robot, and a ball halfway between
    the tool's two positions that the straight joint move between them sweeps the tool through."""
    bent = {"r_shoulder_lift_joint": 0.3, "r_upper_arm_roll_joint": -1.5, "r_elbow_flex_joint": -1.5,
            "r_forearm_roll_joint": 0.0, "r_wrist_flex_joint": -1.0, "r_wrist_roll_joint": 0.0}
    start = _arm(pr2, r_shoulder_pan_joint=-0.9, **bent)
    goal = _arm(pr2, r_shoulder_pan_joint=0.3, **bent)
    middle = pr2.frame_pose(0.5 * (start + goal), FRAME).translation
    return start, goal, middle


def _clear_of(pr2: RobotModel, ball: np.ndarray):
    def clear(positions: np.ndarray) -> bool:
        return bool(np.linalg.norm(pr2.frame_pose(positions, FRAME).translation - ball) > BALL_RADIUS_M)
    return clear


def _sweep(pr2: RobotModel, corners: list[np.ndarray]) -> np.ndarray:
    """Every configuration the joint moves through the corners pass, finely."""
    rows = [joint_motion(pr2, a, b, steps=200).positions for a, b in zip(corners, corners[1:])]
    return np.concatenate(rows)


def test_the_planner_goes_round_what_a_straight_joint_move_passes_through(pr2, ends) -> None:
    start, goal, ball = ends
    clear = _clear_of(pr2, ball)
    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    assert not all(clear(q) for q in _sweep(pr2, [start, goal]))  # the straight way meets the ball
    corners = plan_joint_path(pr2, start, goal, mask, clear, seed=1)
    assert corners is not None
    np.testing.assert_allclose(corners[0], start)
    np.testing.assert_allclose(pr2.frame_pose(corners[-1], FRAME).translation,
                               pr2.frame_pose(goal, FRAME).translation, atol=1e-9)
    swept = _sweep(pr2, corners)
    # the planner checks its edges every 0.025 rad; the ball is wide enough that nothing slips
    # between two checks, and the joint moves through the corners are the edges it checked
    assert all(clear(q) for q in swept)
    # only the right arm moved
    assert np.all(np.abs(swept[:, ~mask] - start[~mask]) < 1e-12)
    assert np.all(swept >= pr2.lower - 1e-9) and np.all(swept <= pr2.upper + 1e-9)


def test_the_same_seed_plans_the_same_path(pr2, ends) -> None:
    start, goal, ball = ends
    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    first = plan_joint_path(pr2, start, goal, mask, _clear_of(pr2, ball), seed=4)
    # another plan in between (OMPL's random numbers are the process's): the seed still rules
    assert plan_joint_path(pr2, start, goal, mask, _clear_of(pr2, ball), seed=9) is not None
    again = plan_joint_path(pr2, start, goal, mask, _clear_of(pr2, ball), seed=4)
    assert first is not None and again is not None
    assert len(first) == len(again) and all(np.allclose(a, b) for a, b in zip(first, again))


def test_no_path_to_a_goal_inside_an_obstacle_and_a_budget_that_ends(pr2, ends) -> None:
    start, goal, _ = ends
    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    at_goal = pr2.frame_pose(goal, FRAME).translation
    assert plan_joint_path(pr2, start, goal, mask, _clear_of(pr2, at_goal), seed=1) is None
    # a goal walled off (every configuration with the pan past -0.3 rad blocked but the goal
    # itself): the planner gives up after its checks instead of running on
    pan = pr2.joint_index("r_shoulder_pan_joint")
    calls = []

    def walled(positions: np.ndarray) -> bool:
        calls.append(1)
        return bool(positions[pan] < -0.3 or np.allclose(positions, goal))

    assert plan_joint_path(pr2, start, goal, mask, walled, seed=1, checks=500) is None
    assert 500 <= len(calls) < 600


def test_a_continuous_joint_is_never_taken_the_long_way_between_corners(pr2, ends) -> None:
    start, _, _ = ends
    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    roll = pr2.joint_index("r_forearm_roll_joint")
    goal = start.copy()
    goal[roll] += 0.9 * math.pi
    corners = plan_joint_path(pr2, start, goal, mask, lambda q: True, seed=2)
    assert corners is not None
    steps = np.abs(np.diff(np.array(corners)[:, pr2.continuous], axis=0))
    assert np.all(steps < math.pi)  # a joint move takes each step the way the planner checked
