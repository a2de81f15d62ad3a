"""The reduced PR2 model: joints, limits, continuous joints, and FK against PyBullet."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import PR2_TASK_JOINTS, RobotModel, ShapeError, UnknownNameError
from cutpour.world import connect, load_pr2

FRAMES = ["l_gripper_tool_frame", "r_gripper_tool_frame", "l_wrist_roll_link", "r_wrist_roll_link"]


def test_reduced_to_torso_and_arms(pr2: RobotModel) -> None:
    assert pr2.joint_names == PR2_TASK_JOINTS
    assert pr2.nv == 15
    # forearm and wrist roll of both arms are continuous: cos/sin pairs in Pinocchio's q
    assert pr2.nq == 19
    continuous = {n for n, c in zip(pr2.joint_names, pr2.continuous) if c}
    assert continuous == {f"{s}_{j}_roll_joint" for s in "lr" for j in ("forearm", "wrist")}
    assert np.all(np.isinf(pr2.lower[pr2.continuous])) and np.all(np.isinf(pr2.upper[pr2.continuous]))
    torso = pr2.joint_index("torso_lift_joint")
    assert (pr2.lower[torso], pr2.upper[torso]) == (0.0, 0.31)
    assert pr2.velocity_limit[torso] == pytest.approx(0.013)
    elbow = pr2.joint_index("r_elbow_flex_joint")
    assert pr2.lower[elbow] == pytest.approx(-2.3213) and pr2.upper[elbow] == 0.0


def test_positions_round_trip_and_unwrap(pr2: RobotModel, rng: np.random.Generator) -> None:
    p = pr2.random_positions(rng)
    p[pr2.continuous] += 4 * math.pi  # far from [-pi, pi]
    q = pr2.to_q(p)
    assert q.shape == (pr2.nq,)
    back = pr2.to_positions(q, near=p)
    np.testing.assert_allclose(back, p, atol=1e-12)
    wrapped = pr2.to_positions(q)
    assert np.all(np.abs(wrapped[pr2.continuous]) <= math.pi)


def test_locked_joints_take_their_values() -> None:
    up = RobotModel.pr2(joints=["r_shoulder_pan_joint"], locked={"torso_lift_joint": 0.2})
    down = RobotModel.pr2(joints=["r_shoulder_pan_joint"])
    lift = up.frame_pose(np.zeros(1), "r_gripper_tool_frame").translation - down.frame_pose(
        np.zeros(1), "r_gripper_tool_frame"
    ).translation
    np.testing.assert_allclose(lift, [0, 0, 0.2], atol=1e-12)


def test_bad_names_and_shapes_are_input_errors(pr2: RobotModel) -> None:
    with pytest.raises(UnknownNameError, match="did you mean 'r_gripper_tool_frame'"):
        pr2.frame_pose(pr2.neutral(), "r_griper_tool_frame")
    with pytest.raises(UnknownNameError, match="r_elbow_flex_joint"):
        RobotModel.pr2(joints=["r_elbow_flex"])
    with pytest.raises(ShapeError, match="15 finite numbers"):
        pr2.frame_pose(np.zeros(7), "r_gripper_tool_frame")
    with pytest.raises(ShapeError):
        pr2.frame_pose(np.full(15, np.nan), "r_gripper_tool_frame")


def test_frame_jacobian_matches_finite_differences(pr2: RobotModel, rng: np.random.Generator) -> None:
    p = pr2.random_positions(rng)
    jac = pr2.frame_jacobian(p, "r_gripper_tool_frame", world_aligned=True)
    h = 1e-6
    for i in range(pr2.nv):
        d = np.zeros(pr2.nv)
        d[i] = h
        plus, minus = pr2.frame_pose(p + d, "r_gripper_tool_frame"), pr2.frame_pose(p - d, "r_gripper_tool_frame")
        np.testing.assert_allclose((plus.translation - minus.translation) / (2 * h), jac[:3, i], atol=1e-6)
        omega = pin.log3(minus.rotation.T @ plus.rotation) / (2 * h)  # local axes
        np.testing.assert_allclose(minus.rotation @ omega, jac[3:, i], atol=1e-6)


def test_tool_frame_offsets_a_gripper(pr2: RobotModel, rng: np.random.Generator) -> None:
    model = RobotModel.pr2()
    edge = pin.SE3(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3), np.array([0.0, 0.06, -0.015]))
    model.add_tool_frame("knife_edge", "r_gripper_tool_frame", edge)
    p = model.random_positions(rng)
    expected = model.frame_pose(p, "r_gripper_tool_frame") * edge
    assert model.frame_pose(p, "knife_edge").isApprox(expected, 1e-12)
    moved = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.2]))
    model.add_tool_frame("knife_edge", "r_gripper_tool_frame", moved)  # re-grasp moves it
    assert model.frame_pose(p, "knife_edge").isApprox(model.frame_pose(p, "r_gripper_tool_frame") * moved, 1e-12)
    with pytest.raises(ShapeError):
        model.add_tool_frame("r_gripper_palm_link", "r_gripper_tool_frame", moved)


def test_forward_kinematics_agrees_with_pybullet(pr2: RobotModel) -> None:
    """100 random configurations: every frame within 1e-6 m and 1e-6 rad of PyBullet's."""
    client = connect()
    try:
        body = load_pr2(client)
        offset = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.5, 0.0), np.array([0.02, 0.25, -0.01]))  # a blade tip
        rng = np.random.default_rng(7)
        worst_m = worst_rad = 0.0
        for _ in range(100):
            p = pr2.random_positions(rng)
            p[pr2.continuous] *= 3.0  # continuous joints beyond one turn
            body.set_joint_positions(pr2.joint_names, p)
            for frame in FRAMES:
                xyz, rot = body.link_pose(frame)
                pose = pr2.frame_pose(p, frame)
                worst_m = max(worst_m, float(np.abs(pose.translation - xyz).max()))
                worst_rad = max(worst_rad, float(np.linalg.norm(pin.log3(pose.rotation.T @ rot))))
            xyz, rot = body.link_pose("r_gripper_tool_frame")
            tool = pin.SE3(rot, xyz) * offset
            mine = pr2.frame_pose(p, "r_gripper_tool_frame") * offset
            worst_m = max(worst_m, float(np.abs(mine.translation - tool.translation).max()))
        assert worst_m < 1e-6 and worst_rad < 1e-6, (worst_m, worst_rad)
    finally:
        import pybullet

        pybullet.disconnect(client)
