"""Cartesian straight-line motions turned into timed joint trajectories.

A motion interpolates each goal frame from where it is to its goal: the origin along a
straight line, the orientation along the shortest rotation (slerp). Every waypoint is
solved by IK warm-started from the previous one, with no random restart (a restart would
make the arm jump), and the waypoints are timed so that no joint exceeds its velocity
limit and the frames keep to the Cartesian speed asked for. A waypoint that cannot be
reached, or that would need a joint to jump, makes the whole motion fail with a
:class:`MotionError` saying which waypoint and why: a motion never jumps.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .exceptions import MotionError, ShapeError
from .frame_task import FrameTask
from .inverse import solve_pose
from .robot import PR2_TORSO, RobotModel
from .se3 import interpolate_pose, pose_error

__all__ = ["JointTrajectory", "cartesian_motion", "joint_motion", "concatenate"]


@dataclass(frozen=True)
class JointTrajectory:
    """Joint waypoints and the times to reach them (``times[0] == 0``), linear in between.

    ``positions`` has one row per waypoint, one column per joint of ``joint_names``.
    """

    joint_names: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray

    @property
    def duration(self) -> float:
        """Seconds from the first waypoint to the last."""
        return float(self.times[-1])

    @property
    def final(self) -> np.ndarray:
        return self.positions[-1]

    def sample(self, t: float) -> np.ndarray:
        """Joint positions at time ``t`` (clamped to the start and the end)."""
        if t <= 0.0:
            return self.positions[0].copy()
        if t >= self.times[-1]:
            return self.positions[-1].copy()
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        span = self.times[k + 1] - self.times[k]
        s = (t - self.times[k]) / span if span > 0 else 1.0
        return self.positions[k] + s * (self.positions[k + 1] - self.positions[k])

    def velocities(self) -> np.ndarray:
        """Joint velocities of each segment (rows: segments), from the timing."""
        dt = np.diff(self.times)
        return np.diff(self.positions, axis=0) / np.where(dt > 0, dt, np.inf)[:, None]


def _default_active(robot: RobotModel, frames: list[str], use_torso: bool) -> np.ndarray:
    """The joints that move the goal frames (their kinematic support), torso only if asked."""
    active = np.zeros(robot.nv, dtype=bool)
    model = robot.model
    for frame in frames:
        joint = model.frames[robot.frame_id(frame)].parentJoint
        for jid in model.supports[joint]:
            if jid > 0:
                active[model.joints[jid].idx_v] = True
    if not use_torso and PR2_TORSO in robot.joint_names:
        active[robot.joint_index(PR2_TORSO)] = False
    return active


def cartesian_motion(
    robot: RobotModel,
    start: np.ndarray,
    goals: Mapping[str, pin.SE3 | FrameTask],
    *,
    hold: Mapping[str, pin.SE3] | None = None,
    active: np.ndarray | None = None,
    use_torso: bool = False,
    max_linear_step_m: float = 0.01,
    max_angular_step_rad: float = math.radians(3.0),
    linear_speed: float = 0.10,
    angular_speed: float = math.radians(45.0),
    velocity_scale: float = 0.5,
    tolerance_m: float = 1e-4,
    tolerance_rad: float = 1e-3,
    max_joint_step_rad: float = 0.25,
    avoid: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray] | None] | None = None,
    path_tolerance_m: float | None = None,
) -> JointTrajectory:
    """Move each frame of ``goals`` along a straight line to its goal, from joint positions ``start``.

    ``goals`` maps frame names to target poses, or to :class:`FrameTask` objects when
    rotation axes are left free (their ``target`` is the goal). ``hold`` keeps other frames
    where they are given (the gripper holding the bread while the torso moves).
    ``active`` masks the joints that may move; by default the arms that carry the goal
    frames (and the torso if ``use_torso``). Speeds are m/s and rad/s; ``velocity_scale``
    is the fraction of each joint's URDF velocity limit the motion may use.

    ``avoid`` adds distance constraints to every IK step (see :func:`solve_pose`).
    ``path_tolerance_m`` (default ``tolerance_m``) is how far a waypoint before the last may
    stay off the line: near the end of its reach an arm held by a joint limit can follow the
    line only to within a fraction of a millimetre.

    Raises :class:`MotionError` when a waypoint cannot be reached within tolerance or a
    joint would move more than ``max_joint_step_rad`` between two waypoints.
    """
    start = robot.check_positions(start, "motion start")
    if not goals:
        raise ShapeError("motion goals", "at least one frame", {})
    tasks = [  # private copies: their targets move along the line
        FrameTask(frame, g.target, g.position_cost, g.orientation_cost)
        if isinstance(g, FrameTask)
        else FrameTask(frame, g)
        for frame, g in goals.items()
    ]
    for frame in goals:
        robot.frame_id(frame)
    frames = [t.frame for t in tasks]
    if active is None:
        active = _default_active(robot, frames, use_torso)
    starts = [robot.frame_pose(start, f) for f in frames]
    ends = [t.target.copy() for t in tasks]
    holds = [FrameTask(f, pose) for f, pose in (hold or {}).items()]

    distances = [pose_error(a, b) for a, b in zip(starts, ends)]
    linear = [d for d, _ in distances]
    angular = [angle * float(t.orientation_cost.max() > 0) for (_, angle), t in zip(distances, tasks)]
    n = max(
        1,
        max(math.ceil(d / max_linear_step_m) for d in linear),
        max(math.ceil(a / max_angular_step_rad) for a in angular),
    )

    waypoints = [start]
    times = [0.0]
    limit = robot.velocity_limit * velocity_scale
    for k in range(1, n + 1):
        s = k / n
        for task, a, b in zip(tasks, starts, ends):
            task.set_target(interpolate_pose(a, b, s))
        result = solve_pose(
            robot, tasks + holds, waypoints[-1],
            tolerance_m=tolerance_m if k == n or path_tolerance_m is None else path_tolerance_m,
            tolerance_rad=tolerance_rad, max_iterations=60, restarts=False, active=active,
            max_step=max_joint_step_rad, avoid=avoid,
        )
        if not result.success:
            raise MotionError(
                f"waypoint {k}/{n} of the motion of {', '.join(frames)} is out of reach: {result.reason}",
                waypoint=k, waypoints=n,
                position_error_m=result.position_error_m, rotation_error_rad=result.rotation_error_rad,
                positions=result.positions,
            )
        delta = result.positions - waypoints[-1]
        worst = int(np.argmax(np.abs(delta)))
        if abs(delta[worst]) > max_joint_step_rad:
            raise MotionError(
                f"waypoint {k}/{n}: joint {robot.joint_names[worst]} would jump by "
                f"{abs(delta[worst]):.3f} (more than {max_joint_step_rad:.3f}) between waypoints",
                waypoint=k, waypoints=n, jump=True,
            )
        segment = max(
            float(np.max(np.abs(delta) / limit)),
            max(linear) / n / linear_speed,
            max(angular) / n / angular_speed,
        )
        waypoints.append(result.positions)
        times.append(times[-1] + segment)
    return JointTrajectory(robot.joint_names, np.array(times), np.array(waypoints))


def joint_motion(
    robot: RobotModel, start: np.ndarray, goal: np.ndarray, *, velocity_scale: float = 0.5, steps: int = 20
) -> JointTrajectory:
    """A straight line in joint space from ``start`` to ``goal`` (both clipped to the limits),
    timed so the slowest joint at ``velocity_scale`` of its limit sets the pace (parking an arm).
    A continuous joint turns the short way: an IK solution found from a random seed can be a
    whole turn of the forearm or wrist away from the same pose, a spin nothing held survives."""
    a = robot.clip(robot.check_positions(start, "motion start"))
    b = robot.nearest_turn(robot.clip(robot.check_positions(goal, "motion goal")), a)
    duration = float(np.max(np.abs(b - a) / (robot.velocity_limit * velocity_scale)))
    s = np.linspace(0.0, 1.0, steps + 1)
    return JointTrajectory(robot.joint_names, s * duration, a + s[:, None] * (b - a))


def concatenate(pieces: list[JointTrajectory]) -> JointTrajectory:
    """One trajectory through ``pieces`` in turn (each starts where the one before ends)."""
    times, positions = [pieces[0].times], [pieces[0].positions]
    for piece in pieces[1:]:
        times.append(times[-1][-1] + piece.times[1:])
        positions.append(piece.positions[1:])
    return JointTrajectory(pieces[0].joint_names, np.concatenate(times), np.concatenate(positions))
