"""Cartesian motions: straight lines, continuous joints, velocity limits, clean failures."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import MotionError, RobotModel, cartesian_motion, joint_motion
from cutpour.kinematics.se3 import pose_error

FRAME = "r_gripper_tool_frame"


READY = {  # the right arm bent in front of the robot, well inside its limits
    "r_shoulder_pan_joint": -0.3, "r_shoulder_lift_joint": 0.3, "r_upper_arm_roll_joint": -1.5,
    "r_elbow_flex_joint": -1.5, "r_forearm_roll_joint": 0.0, "r_wrist_flex_joint": -1.0,
    "r_wrist_roll_joint": 0.0,
}


@pytest.fixture(scope="module")
def above_board(pr2: RobotModel) -> np.ndarray:
    positions = pr2.neutral()
    for name, value in READY.items():
        positions[pr2.joint_index(name)] = value
    return positions


def test_slice_down_is_a_straight_timed_line(pr2: RobotModel, above_board: np.ndarray) -> None:
    start = pr2.frame_pose(above_board, FRAME)
    goal = pin.SE3(start.rotation, start.translation - np.array([0.0, 0.0, 0.083]))
    motion = cartesian_motion(pr2, above_board, {FRAME: goal}, linear_speed=0.05, velocity_scale=0.5)
    assert len(motion.times) == 10  # 9 waypoints of at most 1 cm, plus the start
    assert np.all(np.diff(motion.times) > 0)
    for positions in motion.positions:
        pose = pr2.frame_pose(positions, FRAME)
        off_line = np.linalg.norm(pose.translation[:2] - start.translation[:2])
        assert off_line < 2e-4
        assert np.linalg.norm(pin.log3(pose.rotation.T @ start.rotation)) < 2e-3
    assert pr2.frame_pose(motion.final, FRAME).isApprox(goal, 1e-3)
    # the Cartesian speed is respected: 8.3 cm at 5 cm/s takes at least 1.66 s
    assert motion.duration >= 0.083 / 0.05 - 1e-9


def test_joints_stay_continuous_and_within_velocity_limits(pr2: RobotModel, above_board: np.ndarray) -> None:
    start = pr2.frame_pose(above_board, FRAME)
    turn = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 1.2), np.zeros(3))
    goal = pin.SE3(start.rotation @ turn.rotation, start.translation + np.array([-0.1, -0.1, 0.05]))
    motion = cartesian_motion(pr2, above_board, {FRAME: goal}, velocity_scale=0.4, max_joint_step_rad=0.25)
    steps = np.abs(np.diff(motion.positions, axis=0))
    assert steps.max() <= 0.25
    speeds = np.abs(motion.velocities())
    assert np.all(speeds <= 0.4 * pr2.velocity_limit + 1e-9)
    assert np.all([pr2.within_limits(p) for p in motion.positions])
    np.testing.assert_allclose(motion.sample(0.0), motion.positions[0])
    np.testing.assert_allclose(motion.sample(motion.duration + 1.0), motion.final)
    mid = motion.sample(0.5 * (motion.times[1] + motion.times[2]))
    np.testing.assert_allclose(mid, 0.5 * (motion.positions[1] + motion.positions[2]))


def test_other_arm_and_torso_do_not_move(pr2: RobotModel, above_board: np.ndarray) -> None:
    start = pr2.frame_pose(above_board, FRAME)
    goal = pin.SE3(start.rotation, start.translation + np.array([0.05, 0.0, 0.0]))
    motion = cartesian_motion(pr2, above_board, {FRAME: goal})
    right = np.array([n.startswith("r_") for n in pr2.joint_names])
    assert np.all(motion.positions[:, ~right] == above_board[~right])


def test_unreachable_waypoint_fails_with_its_index(pr2: RobotModel, above_board: np.ndarray) -> None:
    start = pr2.frame_pose(above_board, FRAME)
    goal = pin.SE3(start.rotation, start.translation + np.array([1.2, 0.0, 0.0]))
    with pytest.raises(MotionError) as caught:
        cartesian_motion(pr2, above_board, {FRAME: goal})
    error = caught.value
    assert error.waypoints == 120 and 1 < error.waypoint < 120
    assert f"waypoint {error.waypoint}/120" in str(error) and "out of reach" in str(error)
    assert error.position_error_m > 1e-4


def test_a_jump_is_refused(pr2: RobotModel, above_board: np.ndarray) -> None:
    """With one coarse waypoint, turning the gripper 30 deg needs the wrist to jump: the motion says so."""
    start = pr2.frame_pose(above_board, FRAME)
    goal = start * pin.SE3(pin.rpy.rpyToMatrix(math.radians(30), 0.0, 0.0), np.zeros(3))
    with pytest.raises(MotionError, match=r"joint r_wrist_roll_joint would jump by 0\.\d+ \(more than 0\.200\)") as jump:
        cartesian_motion(pr2, above_board, {FRAME: goal}, max_angular_step_rad=math.radians(40), max_joint_step_rad=0.2)
    assert jump.value.jump
    fine = cartesian_motion(pr2, above_board, {FRAME: goal}, max_joint_step_rad=0.2)  # 3 deg steps pass
    assert len(fine.times) == 11


def test_a_line_on_which_a_joint_would_jump_is_tried_again_in_finer_steps(pr2: RobotModel,
                                                                           above_board: np.ndarray) -> None:
    """The arm planner's straight line whose steps are too coarse for a joint (near a singularity a joint
    turns fast for a little of the line: a tilt of pour_sink case 123 of seed 7 stopped so) is
    planned again with steps LINE_REFINE times finer; one out of reach still fails, saying so."""
    from types import SimpleNamespace

    from cutpour.planning.arm import LINE_REFINE, ArmPlanner, Carrying
    from cutpour.planning.failure import NodeFailure
    from cutpour.planning.state import Memory, PlanningState

    state = PlanningState(pr2, SimpleNamespace(base=pin.SE3.Identity()), Memory())
    planner = ArmPlanner(state, Carrying(state, pours=True))
    clear = SimpleNamespace(constraints=None, check=lambda q: SimpleNamespace(collision=None), allowed=None,
                            moving=None, scene=SimpleNamespace(proximities=lambda *args, **kwargs: []))
    planner.guard = lambda arm, contacts=None: clear
    start = pr2.frame_pose(above_board, FRAME)
    goal = start * pin.SE3(pin.rpy.rpyToMatrix(math.radians(30), 0.0, 0.0), np.zeros(3))
    coarse = {"max_angular_step_rad": math.radians(40), "max_joint_step_rad": 0.2}
    trajectory = planner.line("right", FRAME, goal, above_board, "turn", **coarse)
    assert len(trajectory.times) == 1 + math.ceil(30 / (40 / LINE_REFINE))
    assert pose_error(pr2.frame_pose(trajectory.final, FRAME), goal)[0] < 1e-3
    far = pin.SE3(start.rotation, start.translation + np.array([2.0, 0.0, 0.0]))
    with pytest.raises(NodeFailure, match="out of reach"):
        planner.line("right", FRAME, far, above_board, "reach", **coarse)


def test_both_grippers_move_together(pr2: RobotModel) -> None:
    truth = pr2.neutral()
    frames = ["l_gripper_tool_frame", "r_gripper_tool_frame"]
    goals = {f: pr2.frame_pose(truth, f) * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.04])) for f in frames}
    motion = cartesian_motion(pr2, truth, goals, use_torso=True)
    for f, goal in goals.items():
        assert np.linalg.norm(pr2.frame_pose(motion.final, f).translation - goal.translation) < 1e-4


def test_a_joint_motion_turns_a_continuous_joint_the_short_way(pr2: RobotModel) -> None:
    """An IK solution from a random seed can put the wrist roll a whole turn from where it is
    at the same pose: the move there turns it the short way, to the same gripper pose, instead
    of spinning what the gripper holds through 360 degrees."""
    a = pr2.neutral()
    b = a.copy()
    roll, flex = pr2.joint_index("r_wrist_roll_joint"), pr2.joint_index("r_elbow_flex_joint")
    b[roll] += 2 * np.pi + 0.3
    b[flex] -= 0.2  # a bounded joint goes where it is told
    motion = joint_motion(pr2, a, b)
    assert motion.final[roll] == pytest.approx(a[roll] + 0.3)
    assert motion.final[flex] == pytest.approx(b[flex])
    assert np.abs(np.diff(motion.positions[:, roll])).sum() == pytest.approx(0.3)
    gripper = "r_gripper_tool_frame"
    assert np.allclose(pr2.frame_pose(motion.final, gripper).homogeneous, pr2.frame_pose(b, gripper).homogeneous)


def test_joint_motion_is_timed_by_the_slowest_joint(pr2: RobotModel) -> None:
    a = pr2.neutral()
    b = a.copy()
    b[pr2.joint_index("r_shoulder_pan_joint")] += 1.0
    b[pr2.joint_index("torso_lift_joint")] += 0.013
    motion = joint_motion(pr2, a, b, velocity_scale=0.5)
    assert motion.duration == pytest.approx(2.0)  # torso: 0.013 m at 0.0065 m/s
    assert np.all(np.abs(motion.velocities()) <= 0.5 * pr2.velocity_limit + 1e-9)
