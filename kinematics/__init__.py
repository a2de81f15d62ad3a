"""Kinematics of the PR2 (``cutpour.kinematics``): Pinocchio model, QP inverse kinematics,
Cartesian motions. No PyBullet and no py_trees here: pure functions over numpy arrays.

A node developer needs five names::

    from cutpour.kinematics import RobotModel, FrameTask, solve_pose, cartesian_motion

    robot = RobotModel.pr2()                      # torso + both arms; the rest locked
    pose = robot.frame_pose(positions, "r_gripper_tool_frame")   # pinocchio.SE3
    result = solve_pose(robot, [FrameTask("r_gripper_tool_frame", target)], seed=positions)
    if not result.success:
        fail(result.reason)                      # "... 12.0 mm and 3.10 deg remain ..."
    motion = cartesian_motion(robot, positions, {"r_gripper_tool_frame": goal})
    motion.times, motion.positions               # timed joint waypoints within limits

Joint positions are one number per degree of freedom in ``robot.joint_names`` order
(radians; metres for the torso). Poses are ``pinocchio.SE3`` in the robot's root frame.
"""

from .exceptions import KinematicsError, MotionError, QPSolverError, ShapeError, UnknownNameError
from .frame_task import FrameTask
from .inverse import IKResult, solve_pose
from .limits import ConfigurationLimit, StepLimit, VelocityLimit
from .posture_task import PostureTask
from .qp import DEFAULT_SOLVER, available_solvers
from .robot import (
    PR2_ARM_JOINTS,
    PR2_GRIPPER_FRAMES,
    PR2_TASK_JOINTS,
    PR2_TORSO,
    PR2_WRIST_FRAMES,
    RobotModel,
    pr2_urdf_path,
)
from .solve_ik import solve_ik
from .se3 import interpolate_pose, pose_error, pose_from_xyz_rpy
from .trajectory import JointTrajectory, cartesian_motion, concatenate, joint_motion

__all__ = [
    "RobotModel",
    "pr2_urdf_path",
    "PR2_TORSO",
    "PR2_ARM_JOINTS",
    "PR2_TASK_JOINTS",
    "PR2_GRIPPER_FRAMES",
    "PR2_WRIST_FRAMES",
    "FrameTask",
    "PostureTask",
    "ConfigurationLimit",
    "VelocityLimit",
    "StepLimit",
    "solve_ik",
    "solve_pose",
    "IKResult",
    "JointTrajectory",
    "cartesian_motion",
    "joint_motion",
    "concatenate",
    "interpolate_pose",
    "pose_error",
    "pose_from_xyz_rpy",
    "DEFAULT_SOLVER",
    "available_solvers",
    "KinematicsError",
    "MotionError",
    "QPSolverError",
    "ShapeError",
    "UnknownNameError",
]
