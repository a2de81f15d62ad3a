"""QP inverse kinematics: reaching FK targets, limits, failure, free axes, backends."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import (
    FrameTask,
    PostureTask,
    RobotModel,
    available_solvers,
    pose_error,
    solve_ik,
    solve_pose,
)
from cutpour.kinematics.qp import solve_box_qp

TOL_M = 1e-5
TOL_RAD = 1e-5


def _reached(robot: RobotModel, positions: np.ndarray, frame: str, target: pin.SE3) -> tuple[float, float]:
    return pose_error(robot.frame_pose(positions, frame), target)


@pytest.mark.parametrize("side", ["left", "right"])
def test_each_arm_reaches_fk_targets(side: str, pr2: RobotModel, request: pytest.FixtureRequest) -> None:
    arm = request.getfixturevalue(f"{side}_arm")
    frame = f"{side[0]}_wrist_roll_link"
    rng = np.random.default_rng(1 if side == "left" else 2)
    for _ in range(60):
        target = arm.frame_pose(arm.random_positions(rng), frame)
        result = solve_pose(arm, [FrameTask(frame, target)])
        assert result.success, result.reason
        assert arm.within_limits(result.positions)
        pos, rot = _reached(arm, result.positions, frame, target)
        assert pos <= TOL_M * 1.01 and rot <= TOL_RAD * 1.01
        assert result.position_error_m == pytest.approx(pos, abs=1e-9)


def test_both_grippers_at_once_share_the_torso(pr2: RobotModel) -> None:
    rng = np.random.default_rng(3)
    frames = ["l_gripper_tool_frame", "r_gripper_tool_frame"]
    torso = pr2.joint_index("torso_lift_joint")
    torso_moves = 0
    for _ in range(25):
        truth = pr2.random_positions(rng)
        targets = {f: pr2.frame_pose(truth, f) for f in frames}
        seed = pr2.neutral()
        result = solve_pose(pr2, [FrameTask(f, t) for f, t in targets.items()], seed=seed)
        assert result.success, result.reason
        assert pr2.within_limits(result.positions)
        for f, t in targets.items():
            pos, rot = _reached(pr2, result.positions, f, t)
            assert pos <= 1.01 * TOL_M and rot <= 1.01 * TOL_RAD
        torso_moves += abs(result.positions[torso] - seed[torso]) > 1e-3
    assert torso_moves > 0  # the torso is part of the solution, not locked


def test_limits_hold_from_seeds_at_the_limits(pr2: RobotModel) -> None:
    rng = np.random.default_rng(4)
    frame = "r_gripper_tool_frame"
    at_lower = np.where(pr2.continuous, 0.0, pr2.lower)
    at_upper = np.where(pr2.continuous, 0.0, pr2.upper)
    for seed in (at_lower, at_upper):
        for _ in range(15):
            target = pr2.frame_pose(pr2.random_positions(rng), frame)
            result = solve_pose(pr2, [FrameTask(frame, target)], seed=seed)
            assert result.success, result.reason
            assert np.all(result.positions >= pr2.lower) and np.all(result.positions <= pr2.upper)


def test_seed_outside_the_limits_comes_back_inside(pr2: RobotModel) -> None:
    seed = np.where(pr2.continuous, 0.0, pr2.upper + 0.3)
    target = pr2.frame_pose(pr2.neutral(), "l_gripper_tool_frame")
    result = solve_pose(pr2, [FrameTask("l_gripper_tool_frame", target)], seed=seed)
    assert result.success and pr2.within_limits(result.positions)


def test_unreachable_target_fails_cleanly_with_its_error(pr2: RobotModel) -> None:
    far = pin.SE3(np.eye(3), np.array([2.5, -0.2, 0.9]))  # 2.5 m in front of the base
    result = solve_pose(pr2, [FrameTask("r_gripper_tool_frame", far)], max_iterations=120)
    assert not result.success
    assert pr2.within_limits(result.positions)
    assert result.position_error_m > 1.0 and result.position_error_m < 2.5
    assert "mm" in result.reason and "restarts" in result.reason
    pos, _ = _reached(pr2, result.positions, "r_gripper_tool_frame", far)
    assert pos == pytest.approx(result.position_error_m, abs=1e-9)  # the best try is what is returned


def test_same_query_same_answer(right_arm: RobotModel) -> None:
    rng = np.random.default_rng(5)
    target = right_arm.frame_pose(right_arm.random_positions(rng), "r_wrist_roll_link")
    a = solve_pose(right_arm, [FrameTask("r_wrist_roll_link", target)], rng=3)
    b = solve_pose(right_arm, [FrameTask("r_wrist_roll_link", target)], rng=3)
    np.testing.assert_array_equal(a.positions, b.positions)


def test_free_rotation_axis_is_left_free(pr2: RobotModel) -> None:
    """A cup can turn about its own axis: with orientation cost 0 on local z, any yaw does."""
    frame = "r_gripper_tool_frame"
    base = pr2.frame_pose(pr2.random_positions(np.random.default_rng(6)), frame)
    spun = base * pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 1.0), np.zeros(3))  # 1 rad about local z
    result = solve_pose(pr2, [FrameTask(frame, spun, orientation_cost=[1.0, 1.0, 0.0])])
    assert result.success, result.reason
    pose = pr2.frame_pose(result.positions, frame)
    np.testing.assert_allclose(pose.translation, spun.translation, atol=1e-5)
    np.testing.assert_allclose(pose.rotation[:, 2], spun.rotation[:, 2], atol=1e-5)  # the axis matches
    # ...and the solver used the freedom: the spin about z differs from the target's (0.65 rad here)
    assert np.linalg.norm(pin.log3(pose.rotation.T @ spun.rotation)) > 0.1
    assert result.rotation_error_rad < 1e-5  # measured over the constrained axes only


def test_inactive_joints_do_not_move(pr2: RobotModel) -> None:
    rng = np.random.default_rng(8)
    seed = pr2.neutral()
    right = np.array([n.startswith("r_") for n in pr2.joint_names])
    truth = np.where(right, pr2.random_positions(rng), seed)
    target = pr2.frame_pose(truth, "r_gripper_tool_frame")
    result = solve_pose(pr2, [FrameTask("r_gripper_tool_frame", target)], seed=seed, active=right)
    assert result.success
    np.testing.assert_array_equal(result.positions[~right], seed[~right])


def test_differential_steps_decrease_the_error(pr2: RobotModel) -> None:
    frame = "l_gripper_tool_frame"
    p = pr2.neutral()
    target = pr2.frame_pose(p, frame) * pin.SE3(pin.rpy.rpyToMatrix(0.2, -0.1, 0.3), np.array([0.05, -0.04, 0.03]))
    task = FrameTask(frame, target)
    errors = []
    dt = 0.05
    for _ in range(12):
        pose = pr2.frame_pose(p, frame)
        errors.append(float(np.linalg.norm(pose.translation - target.translation)))
        v = solve_ik(pr2, p, [task, PostureTask(pr2.neutral(), 1e-6)], dt, gain=0.5)
        assert np.all(np.abs(v) <= pr2.velocity_limit + 1e-9)  # velocity limits are hard
        p = p + v * dt
        assert pr2.within_limits(p, tol=1e-9)
    assert all(b < a for a, b in zip(errors, errors[1:]))
    assert errors[-1] < 0.1 * errors[0]


def test_velocity_limit_binds_the_slow_torso(pr2: RobotModel) -> None:
    frame = "r_gripper_tool_frame"
    p = pr2.neutral()
    up = pr2.frame_pose(p, frame) * pin.SE3(np.eye(3), np.zeros(3))
    up.translation = up.translation + np.array([0.0, 0.0, 0.3])
    only_torso = pr2.joint_mask(["torso_lift_joint"])
    v = solve_ik(pr2, p, [FrameTask(frame, up, orientation_cost=0.0)], dt=0.1, active=only_torso)
    assert v[pr2.joint_index("torso_lift_joint")] == pytest.approx(0.013, rel=1e-6)
    assert np.count_nonzero(v) == 1


@pytest.mark.parametrize("solver", [s for s in available_solvers() if s != "daqp-box"])
def test_qp_backends_agree(solver: str) -> None:
    rng = np.random.default_rng(9)
    jac = rng.normal(size=(6, 7))
    hessian = jac.T @ jac + 1e-3 * np.eye(7)
    linear = rng.normal(size=7)
    lower, upper = -0.1 * np.ones(7), 0.1 * np.ones(7)
    reference = solve_box_qp(hessian, linear, lower, upper, "daqp-box")
    assert np.any(np.isclose(np.abs(reference), 0.1))  # some bounds are active
    x = solve_box_qp(hessian, linear, lower, upper, solver)
    np.testing.assert_allclose(x, reference, atol=1e-5)


def test_osqp_backend_solves_ik_within_limits(right_arm: RobotModel) -> None:
    rng = np.random.default_rng(10)
    for _ in range(5):
        target = right_arm.frame_pose(right_arm.random_positions(rng), "r_wrist_roll_link")
        result = solve_pose(right_arm, [FrameTask("r_wrist_roll_link", target)], solver="osqp")
        assert result.success, result.reason
        assert right_arm.within_limits(result.positions)


def test_unknown_solver_is_named(right_arm: RobotModel) -> None:
    from cutpour.kinematics import UnknownNameError

    with pytest.raises(UnknownNameError, match="did you mean 'osqp'"):
        solve_box_qp(np.eye(2), np.zeros(2), -np.ones(2), np.ones(2), "oqsp")
