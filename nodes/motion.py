"""The base of every leaf that moves an arm: plan in ``initialise``, move while RUNNING.

A motion leaf is a list of segments, each planned when the previous one has finished (so
it starts from where the arm really is): a joint-space move to an IK solution, or a
Cartesian straight line. ``update`` never blocks: it returns RUNNING while the world
follows the trajectory, and FAILURE with a readable reason when a segment cannot be planned
or its check fails. An interrupted motion is stopped in ``terminate``.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
from py_trees.common import Status

from cutpour.kinematics import (
    PR2_ARM_JOINTS,
    PR2_GRIPPER_FRAMES,
    FrameTask,
    JointTrajectory,
    MotionError,
    cartesian_motion,
    concatenate,
    joint_motion,
    solve_pose,
)

from .base import HeldThing, Leaf, MissingInput
from .collisions import Contacts, Guard
from cutpour.kinematics.joint_planner import plan_joint_path
from cutpour.context import MotionUnderWay
from cutpour.kinematics.reproducible import arccos, dot, matmul, norm

if TYPE_CHECKING:
    from cutpour.robot_interface import RobotInterface

__all__ = ["MotionLeaf", "ResolverLeaf", "Segment", "NodeFailure", "down_pose", "scene_object", "gripper_reach",
           "level_unit", "level_axes", "looked_at", "first_that_plans", "reach_each", "frame_pose", "held_pose", "close_on", "SPEED", "REACH_TOLERANCE",
           "TRACKING_TOLERANCE_RAD", "CARRY_TILT_MAX_DEG"]

#: The fraction of the URDF velocity limits motions use, and their Cartesian speeds.
SPEED = {"velocity_scale": 0.8, "linear_speed": 0.25}
#: How many detections a resolver averages.
LOOKS = 4
#: How many arm configurations (IK from seeded random starts) a reach tries before it gives up.
REACH_ATTEMPTS = 24
#: How high above the higher end a motion that cannot go straight goes over obstacles (m).
VIA_HEIGHT_M = 0.12
#: How far beside its goal a motion that can come neither straight nor down from above comes
#: down, to go in level from there (m): a knife over a slice beside the hand holding the food
#: meets that hand's palm coming down, not coming in along its own blade.
SIDE_IN_M = 0.12
#: How far over its goal a joint move that sweeps through something near the goal may end,
#: to come down in a line from there (m), the lowest tried first: the hand holding the food
#: reaches up beside a slice, its elbow 12 cm over it.
SWING_OVER_M = (0.04, 0.08)
#: How far a frame goes up, and away from the other gripper, before such a joint move when the
#: move from where it is passes too near something (m): a knife lifted beside the fingers
#: holding the food.
SWING_LIFT_M = 0.05
#: The seed of the sampling planner's random numbers: a run plans the same every time.
PLANNER_SEED = 5
#: How far from upright a motion that is not a pour's tilt may turn a container that has
#: contents in it (deg): a joint move between two upright poses can swing the gripper through
#: anything on the way, and a full cup spills from about 30 degrees.
CARRY_TILT_MAX_DEG = 20.0
#: How many configurations of a trajectory the upright rule checks at most.
_UPRIGHT_SAMPLES = 60
#: The fastest a held container that has contents in it is carried (m/s), as a person carries
#: a part-full cup: an arm's joint move at its pace swings it at 2 m/s, and a turn about at
#: that speed throws the beads out over the rim.
CARRY_SPEED_MAX_M_S = 0.25
#: A line on which a joint would jump between two waypoints is tried once more with its
#: steps this many times finer.
LINE_REFINE = 4
#: The steps of a line (m and rad), as cartesian_motion takes them by default.
LINE_STEPS = {name: inspect.signature(cartesian_motion).parameters[name].default
              for name in ("max_linear_step_m", "max_angular_step_rad")}
#: How far a joint may be from where its trajectory commands it before the motion has failed
#: (rad; metres for the torso): an arm that does not follow its commands is found out by it.
TRACKING_TOLERANCE_RAD = 0.01


@dataclass
class _Command:
    """A trajectory the leaf commanded, when (the robot's clock), and which joints it moves."""

    trajectory: JointTrajectory
    started: float

    def __post_init__(self) -> None:
        positions = self.trajectory.positions
        self.moving = np.flatnonzero(np.any(np.abs(positions - positions[0]) > 1e-12, axis=0))


class NodeFailure(Exception):
    """A node cannot do what it was asked; the message is its feedback."""


@dataclass
class Segment:
    """One part of a motion: ``plan`` makes its trajectory from the current joint positions
    (None: nothing to move); ``then`` runs when it has finished (a grasp, a check); ``until``,
    asked every tick while it runs, ends it early when it says so (the flow has stopped)."""

    what: str
    plan: Callable[[np.ndarray], JointTrajectory | None]
    then: Callable[[], None] | None = None
    until: Callable[[], bool] | None = None
    contacts: Contacts | None = None  # contacts it may make beyond the standing ones
    target: tuple[str, pin.SE3] | None = None  # the frame a move brings to a world pose, and the pose


def down_pose(point: np.ndarray, closing: np.ndarray) -> pin.SE3:
    """A gripper pose pointing straight down at ``point``, fingers closing along ``closing``."""
    x = np.array([0.0, 0.0, -1.0])
    y = np.asarray(closing, dtype=float)
    y = y - dot(y, x) * x
    y /= norm(y)
    return pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.asarray(point, dtype=float))


#: How close a motion's IK must get (the world's, not the benchmark's 1e-5): m and rad.
REACH_TOLERANCE = {"tolerance_m": 1e-4, "tolerance_rad": 1e-3}
#: How far a straight motion may stray from its line before its end (m): a millimetre, what
#: a real arm's controller tracks to, so that an arm near a joint limit can still follow it.
PATH_TOLERANCE_M = 1e-3


def level_unit(vector: np.ndarray) -> np.ndarray | None:
    """``vector`` made level (its z dropped) and of unit length; None when it is (nearly) vertical."""
    level = np.array([vector[0], vector[1], 0.0])
    length = norm(level)
    return level / length if length > 1e-6 else None


def level_axes(pose: pin.SE3) -> list[np.ndarray]:
    """The axes of ``pose``'s frame that a motion can come in level along (unit, level): not
    those within 30 degrees of vertical."""
    axes = [np.array([axis[0], axis[1], 0.0]) for axis in pose.rotation.T]
    return [axis / norm(axis) for axis in axes if norm(axis) >= 0.5]


def gripper_reach(leaf: Leaf, arm: str, pose_world: pin.SE3, iterations: int = 300) -> Any:
    """IK of ``arm``'s gripper to a world pose from the arm's current joints, only that arm
    moving: the ``IKResult`` tells whether the arm can get there (resolvers check key poses)."""
    kin = leaf.robot
    return solve_pose(kin, [FrameTask(PR2_GRIPPER_FRAMES[arm], leaf.world.base.actInv(pose_world))],
                      leaf.world.joint_positions(), active=kin.joint_mask(PR2_ARM_JOINTS[arm]),
                      max_iterations=iterations, **REACH_TOLERANCE)


def reach_each(leaf: Leaf, arm: str, poses: list[tuple[str, pin.SE3]]) -> tuple[list[tuple], str | None]:
    """Each named world pose reached by ``arm`` (:func:`gripper_reach`): (what, pose, joint
    positions) for each, and None; or those before it and why the first it does not reach
    ("cannot reach the source (26 mm short)")."""
    reached = []
    for what, pose in poses:
        result = gripper_reach(leaf, arm, pose)
        if not result.success:
            return reached, f"cannot reach {what} ({result.position_error_m * 1000:.0f} mm short)"
        reached.append((what, pose, result.positions))
    return reached, None


def frame_pose(leaf: Leaf, frame: str, positions: np.ndarray | None = None) -> pin.SE3:
    """Where a frame of the robot (a gripper, a held tool's edge) is in the world, from the
    planner's model at the joint states read back (or at ``positions``)."""
    joints = leaf.world.joint_positions() if positions is None else positions
    return leaf.world.base * leaf.robot.frame_pose(joints, frame)


def held_pose(leaf: Leaf, arm: str) -> pin.SE3:
    """Where the object ``arm`` holds is, by the robot's own record of its grasp."""
    held = leaf.memory.grasps.get(arm)
    if held is None or leaf.world.holding(arm) != held.name:
        raise NodeFailure(f"the {arm} gripper holds no {held.name if held else 'object'}")
    return frame_pose(leaf, PR2_GRIPPER_FRAMES[arm]) * held_now(leaf, arm).in_gripper


def held_now(leaf: Leaf, arm: str) -> HeldThing:
    """The record of ``arm``'s grasp, brought up to date with the held object's size as seen
    now: a loaf held while slices are cut off it is shorter, and its centre nearer the hand."""
    held = leaf.memory.grasps[arm]
    seen = leaf.world.perceive(held.name)
    if seen is not None:
        held = leaf.memory.grasps[arm] = held.shortened(seen.half)
    return held


def close_on(leaf: Leaf, arm: str, name: str) -> None:
    """Close ``arm``'s fingers on ``name``: a NodeFailure (the gripper open again) when they
    close on nothing or on something else; else note where it sits in the gripper, as seen
    now (a few looks, averaged)."""
    took = leaf.world.grasp(arm)
    if took != name:
        if took is not None:
            leaf.world.release(arm)
        raise NodeFailure(f"the {name} is not between the {arm} fingers"
                          + (f" (they closed on the {took})" if took else ""))
    gripper = frame_pose(leaf, PR2_GRIPPER_FRAMES[arm])
    seen = leaf.world.perceive(name)
    leaf.memory.grasps[arm] = HeldThing(name, gripper.actInv(looked_at(leaf.world, name)),
                                        None if seen is None else seen.half.copy())


def looked_at(world: RobotInterface, name: str, looks: int = LOOKS) -> pin.SE3:
    """An object's pose from ``looks`` detections, averaged (position and yaw): what a plan
    that lasts, like the slices of a loaf, is made from."""
    poses = [world.detect(name) for _ in range(looks)]
    position = np.mean([p.translation for p in poses], axis=0)
    yaw = np.mean(np.unwrap([math.atan2(p.rotation[1, 0], p.rotation[0, 0]) for p in poses]))
    first = poses[0].rotation
    turn = pin.rpy.rpyToMatrix(0.0, 0.0, yaw - math.atan2(first[1, 0], first[0, 0]))
    return pin.SE3(matmul(turn, first), position)


def first_that_plans(segments: list["Segment"]) -> Callable[[np.ndarray], Any]:
    """A plan that is the first of ``segments``' plans that exists (the first one's failure
    when none does): other ways to the same place, tried in order."""

    def plan(positions: np.ndarray) -> Any:
        first = None
        for segment in segments:
            try:
                return segment.plan(positions)
            except NodeFailure as problem:
                first = first or problem
        raise first

    return plan


def scene_object(leaf: Leaf, name: str) -> Any:
    """What detection knows of object ``name`` (:class:`~cutpour.robot_interface.Seen`), or a
    NodeFailure saying it is not there."""
    seen = leaf.world.perceive(name)
    if seen is None:
        raise NodeFailure(f"no {name} in the scene")
    return seen


#: A pair this near its floor where a line's IK stopped held the IK back (m).
HELD_BACK_M = 0.001


def held_back(guard: Guard, error: MotionError) -> str:
    """What kept a straight line's IK from its waypoint, in words (" (held back keeping clear:
    the right upper arm is 5 mm from the island (it keeps 5 mm))"): the pair nearest its floor where the IK
    stopped, when within HELD_BACK_M of it; "" when nothing was that near (a joint limit, or
    the end of the reach)."""
    if error.positions is None:
        return ""
    found = [p for p in guard.scene.proximities(np.asarray(error.positions, dtype=float), guard.allowed, guard.moving,
                                                 within=HELD_BACK_M) if math.isfinite(p.floor_m)]
    near = min(found, key=lambda p: p.distance_m - p.floor_m, default=None)
    if near is None or near.distance_m - near.floor_m > HELD_BACK_M:
        return ""
    return f" (held back keeping clear: {near.describe('is')})"


class ResolverLeaf(Leaf):
    """A leaf that decides in one tick (fills in what a description leaves open): subclasses
    implement :meth:`resolve`, which writes its outputs or raises NodeFailure."""

    def resolve(self) -> None:
        raise NotImplementedError

    def update(self) -> Status:
        try:
            self.resolve()
        except (NodeFailure, MissingInput) as failure:
            self.feedback_message = str(failure)
            return Status.FAILURE
        return Status.SUCCESS


class MotionLeaf(Leaf):
    """Subclasses implement :meth:`segments`. Every trajectory is checked for collisions
    before it runs (see :mod:`cutpour.nodes.collisions` for what it may touch); the IK of
    :meth:`move_to` and :meth:`line_to` keeps away from obstacles, and a joint move that would
    collide goes along the straight line or over the top instead."""

    #: Whether this leaf's motions may tip a held container with contents (a pour's tilt).
    TIPS_CONTENTS: bool = False

    def segments(self) -> list[Segment]:
        raise NotImplementedError

    def tipping(self, positions: np.ndarray) -> str | None:
        """Why a trajectory (its configurations, one per row) must not run: it turns a held
        container that has contents in it more than CARRY_TILT_MAX_DEG from upright (or further
        than it starts, if it starts beyond); None when it does not, or when this leaf pours."""
        world = self.world
        for arm, held in self._carried_with_contents():
            rows = positions[np.unique(np.linspace(0, len(positions) - 1, _UPRIGHT_SAMPLES).round().astype(int))]
            # the base only turns about the vertical: the tilt in its frame is the tilt
            ups = [matmul(self.robot.frame_pose(q, PR2_GRIPPER_FRAMES[arm]).rotation, held.in_gripper.rotation)[2, 2]
                   for q in rows]
            tilts = np.degrees(arccos(np.clip(ups, -1.0, 1.0)))
            if tilts.max() > max(CARRY_TILT_MAX_DEG, tilts[0] + 1.0):
                return (f"it would tip the {held.name} {tilts.max():.0f} deg with {world.beads_seen(held.name)} beads "
                        f"in it (at most {CARRY_TILT_MAX_DEG:.0f} deg while carried)")
        return None

    def gently(self, trajectory: JointTrajectory) -> JointTrajectory:
        """``trajectory`` timed so that no held container with contents in it moves faster than
        CARRY_SPEED_MAX_M_S (its waypoints kept; only slower where it would be faster); a pour's
        tilt and tilt-back set their own pace."""
        carried = self._carried_with_contents()
        if not carried or len(trajectory.times) < 2:
            return trajectory
        spans = np.diff(trajectory.times)
        for arm, held in carried:
            where = np.array([(self.robot.frame_pose(q, PR2_GRIPPER_FRAMES[arm]) * held.in_gripper).translation
                              for q in trajectory.positions])
            spans = np.maximum(spans, np.linalg.norm(np.diff(where, axis=0), axis=1) / CARRY_SPEED_MAX_M_S)
        times = np.concatenate([[0.0], np.cumsum(spans)])
        if np.allclose(times, trajectory.times):
            return trajectory
        return dataclasses.replace(trajectory, times=times)

    def _carried_with_contents(self) -> list[tuple[str, Any]]:
        """The arms holding a container with contents in it, and their grasps (none for a leaf
        that pours: its motions are meant to tip and move them)."""
        if self.TIPS_CONTENTS:
            return []
        world, carried = self.world, []
        for arm in ("left", "right"):
            held = self.memory.grasps.get(arm)
            if held is None or world.holding(arm) != held.name:
                continue
            seen = world.perceive(held.name)
            if seen is not None and seen.knowledge.shape.container is not None and world.beads_seen(held.name) > 0:
                carried.append((arm, held))
        return carried

    def contacts(self) -> Contacts | None:
        """Contacts every segment of this leaf may make (a blade in its food): none by default."""
        return None

    # -- helpers for subclasses ---------------------------------------------------------

    def arm_mask(self, arm: str) -> np.ndarray:
        return self.robot.joint_mask(PR2_ARM_JOINTS[arm])

    def to_base(self, pose_world: pin.SE3) -> pin.SE3:
        return self.world.base.actInv(pose_world)

    def frame_pose(self, frame: str) -> pin.SE3:
        return frame_pose(self, frame)

    def guard(self, arms: str | list[str], contacts: Contacts | None = None) -> Guard:
        """The collision rules of a motion of ``arms`` now, with the leaf's and ``contacts``'s
        allowed contacts."""
        own = self.contacts()

        def both(leaf: Leaf, poses: dict) -> dict:
            return {**own(leaf, poses), **contacts(leaf, poses)}

        merged = both if own is not None and contacts is not None else own or contacts
        return Guard.for_arms(self, [arms] if isinstance(arms, str) else arms, merged)

    def move_to(self, arm: str, frame: str, goal_world: pin.SE3, what: str, velocity_scale: float | None = None,
                contacts: Contacts | None = None) -> Segment:
        """A move of ``arm`` to where ``frame`` is at ``goal_world``: to an IK solution clear
        of obstacles, straight in joint space when that is free (see :meth:`path_to`)."""

        def plan(positions: np.ndarray) -> JointTrajectory:
            guard = self.guard(arm, contacts)
            result = self.clear_solution(arm, FrameTask(frame, self.to_base(goal_world)), positions, guard)
            if not result.success:
                raise NodeFailure(f"{what}: unreachable with the {arm} arm ({result.reason})")
            return self.path_to(arm, frame, goal_world, positions, result.positions, guard, what,
                                velocity_scale or SPEED["velocity_scale"])

        return Segment(what, plan, contacts=contacts, target=(frame, goal_world))

    def clear_solution(self, arm: str, task: FrameTask, seed: np.ndarray, guard: Guard, avoid: bool = True) -> Any:
        """IK of ``task`` for ``arm`` from ``seed`` to joint positions clear of obstacles: the
        plain solution when it is clear, else (``avoid``) one whose iterates kept off obstacles
        (slower, and it may stall behind one). A solution that collides is no success."""
        kin, mask = self.robot, self.arm_mask(arm)
        result = solve_pose(kin, [task], seed, active=mask, max_iterations=400, **REACH_TOLERANCE)
        if result.success and guard.clear(result.positions):
            return result
        if avoid:
            avoided = solve_pose(kin, [task], seed, active=mask, max_iterations=400, avoid=guard.constraints,
                                 **REACH_TOLERANCE)
            if avoided.success and guard.clear(avoided.positions):
                return avoided
        if result.success:  # it reaches, but only through something
            return dataclasses.replace(result, success=False, collision=guard.first_collision(result.positions))
        return result

    def path_to(self, arm: str, frame: str, goal_world: pin.SE3, positions: np.ndarray, goal: np.ndarray,
                guard: Guard, what: str, velocity_scale: float, sideways: bool = True) -> JointTrajectory:
        """A collision-free motion of ``arm`` from ``positions`` to ``goal`` (where ``frame`` is
        at ``goal_world``): straight in joint space when that is free; else ``frame`` along its
        straight line with the arm kept off obstacles; else up, across above both ends and down;
        else (``sideways``) to SIDE_IN_M beside the goal along one of its frame's level axes,
        straight or up, across and down, and in level from there; else (``sideways``) a joint
        move to near the goal and a line in (:meth:`_swing`); else (``sideways``) a path a
        sampling planner found (:meth:`_sampled`). NodeFailure naming the collision when none
        is free."""
        kin, mask = self.robot, self.arm_mask(arm)
        trajectory = joint_motion(kin, positions, goal, velocity_scale=velocity_scale)
        check = guard.check(trajectory.positions, deepest=True)
        tips = self.tipping(trajectory.positions)
        if check.collision is None and tips is None:
            return self._checked(trajectory, check, guard)
        first = check.collision.describe() if check.collision is not None else tips
        options = {**SPEED, "velocity_scale": velocity_scale}
        here = frame_pose(self, frame, positions)
        height = max(here.translation[2], goal_world.translation[2]) + VIA_HEIGHT_M
        routes = [
            [goal_world],
            [pin.SE3(here.rotation, np.array([*here.translation[:2], height])),
             pin.SE3(goal_world.rotation, np.array([*goal_world.translation[:2], height])), goal_world],
        ]
        if sideways:
            for level in level_axes(goal_world):
                for side in (level, -level):
                    beside = goal_world.translation + SIDE_IN_M * side
                    routes.append([pin.SE3(goal_world.rotation, beside), goal_world])
                    routes.append([pin.SE3(here.rotation, np.array([*here.translation[:2], height])),
                                   pin.SE3(goal_world.rotation, np.array([*beside[:2], height])),
                                   pin.SE3(goal_world.rotation, beside), goal_world])
        for route in routes:
            try:
                pieces, start = [], positions
                for pose in route:
                    piece = cartesian_motion(kin, start, {frame: self.to_base(pose)}, active=mask,
                                             avoid=guard.constraints, **options)
                    pieces.append(piece)
                    start = piece.final
            except MotionError:
                continue
            clear = self._clear(pieces, guard)
            if clear is not None:
                return clear
        if sideways:
            way = self._swing(arm, frame, goal_world, positions, goal, guard, options)
            if way is None:
                way = self._sampled(arm, positions, goal, guard, velocity_scale)
            if way is not None:
                return way
        raise NodeFailure(f"{what}: {first}")

    def _sampled(self, arm: str, positions: np.ndarray, goal: np.ndarray, guard: Guard,
                 velocity_scale: float) -> JointTrajectory | None:
        """Joint moves through the corners of a path that a sampling planner found round what is
        in the way (kinematics.joint_planner), nothing held tipped on it: the last way tried,
        for a passage too narrow for the others (a knife brought down beside the fingers
        holding the food). None when none is found or its dense check fails."""
        kin = self.robot

        def clear(q: np.ndarray) -> bool:
            return guard.clear(q) and self.tipping(np.stack([positions, q])) is None

        corners = plan_joint_path(kin, positions, goal, self.arm_mask(arm), clear, seed=PLANNER_SEED)
        if corners is None:
            return None
        return self._clear([joint_motion(kin, a, b, velocity_scale=velocity_scale)
                            for a, b in zip(corners, corners[1:])], guard)

    def _swing(self, arm: str, frame: str, goal_world: pin.SE3, positions: np.ndarray, goal: np.ndarray,
               guard: Guard, options: dict[str, Any]) -> JointTrajectory | None:
        """A joint move to a configuration near the goal, solved from ``goal``'s, then ``frame``
        in a line from there: over the goal (SWING_OVER_M, the lowest first), or SIDE_IN_M
        beside it, nearer the robot first; each from here, then after ``frame`` goes up and
        away from the other gripper by SWING_LIFT_M. The way for a long move that no line can
        follow (both ends near the end of the reach) and that a joint move between the two
        ends sweeps through the other hand near the goal. None when no such way is clear."""
        kin, mask = self.robot, self.arm_mask(arm)
        to_robot = self.world.base.translation - goal_world.translation
        sides = [level for axis in level_axes(goal_world) for level in (axis, -axis)]
        sides.sort(key=lambda side: -float(matmul(side, to_robot)))
        vias = [goal_world.translation + [0.0, 0.0, h] for h in SWING_OVER_M]
        vias += [goal_world.translation + SIDE_IN_M * side for side in sides]

        def through(lead: list[JointTrajectory], via: np.ndarray) -> JointTrajectory | None:
            try:
                swing = joint_motion(kin, lead[-1].final if lead else positions, via,
                                     velocity_scale=options["velocity_scale"])
                line = cartesian_motion(kin, swing.final, {frame: self.to_base(goal_world)}, active=mask,
                                        avoid=guard.constraints, **options)
            except MotionError:
                return None
            return self._clear([*lead, swing, line], guard)

        found = []  # the configurations near the goal that are clear, solved once for both passes
        for at in vias:
            via = self.clear_solution(arm, FrameTask(frame, self.to_base(pin.SE3(goal_world.rotation, at))),
                                      goal, guard, avoid=False)
            if via.success:
                found.append(via.positions)
                swung = through([], via.positions)
                if swung is not None:
                    return swung
        if not found:
            return None
        here = frame_pose(self, frame, positions)
        other = frame_pose(self, self.gripper("left" if arm == "right" else "right"), positions).translation
        away = level_unit(here.translation - other)
        up = here.translation + [0.0, 0.0, SWING_LIFT_M] + (SWING_LIFT_M * away if away is not None else 0.0)
        try:
            # turned any way: at the end of the reach the frame may rise only so
            lifting = FrameTask(frame, self.to_base(pin.SE3(here.rotation, up)), orientation_cost=0.0)
            lead = [cartesian_motion(kin, positions, {frame: lifting}, active=mask, avoid=guard.constraints,
                                     **options)]
        except MotionError:
            return None
        for via in found:
            swung = through(lead, via)
            if swung is not None:
                return swung
        return None

    def _clear(self, pieces: list[JointTrajectory], guard: Guard) -> JointTrajectory | None:
        """The pieces as one motion when it is clear of everything and tips nothing held."""
        trajectory = concatenate(pieces)
        check = guard.check(trajectory.positions)
        if check.collision is None and self.tipping(trajectory.positions) is None:
            return self._checked(trajectory, check, guard)
        return None

    def line_to(self, arm: str, frame: str, goal_world: pin.SE3, what: str, contacts: Contacts | None = None,
                **options: Any) -> Segment:
        """A straight line of ``frame`` to ``goal_world``, only ``arm`` moving, the rest of the
        arm kept off obstacles."""

        def plan(positions: np.ndarray) -> JointTrajectory:
            kin = self.robot
            guard = self.guard(arm, contacts)
            asked = {**SPEED, "path_tolerance_m": PATH_TOLERANCE_M, **options}
            # near a singularity a joint turns fast for a little of the line: the same line in
            # finer steps keeps each of them within the step
            finer = {**asked, **{key: asked.get(key, default) / LINE_REFINE for key, default in LINE_STEPS.items()}}
            for steps in (asked, finer):
                try:
                    trajectory = cartesian_motion(kin, positions, {frame: self.to_base(goal_world)},
                                                  active=self.arm_mask(arm), avoid=guard.constraints, **steps)
                    break
                except MotionError as error:
                    if not error.jump or steps is finer:
                        raise NodeFailure(f"{what}: {error.reason}{held_back(guard, error)}") from None
            check = guard.check(trajectory.positions)
            if check.collision is not None:
                raise NodeFailure(f"{what}: {check.collision.describe()}")
            return self._checked(trajectory, check, guard)

        return Segment(what, plan, contacts=contacts)

    def _checked(self, trajectory: JointTrajectory, check: Any, guard: Guard) -> JointTrajectory:
        """Remember the check of a trajectory this leaf planned (so it is not checked twice)."""
        self._checks[id(trajectory)] = (trajectory, check, guard)
        return trajectory

    def line_or_move(self, arm: str, frame: str, goal_world: pin.SE3, what: str, contacts: Contacts | None = None,
                     **options: Any) -> Segment:
        """A straight line when one exists, else a joint-space move (a retreat need not be straight)."""
        line = self.line_to(arm, frame, goal_world, what, contacts, **options)
        move = self.move_to(arm, frame, goal_world, what, contacts=contacts)

        def plan(positions: np.ndarray) -> JointTrajectory:
            try:
                return line.plan(positions)
            except NodeFailure:
                return move.plan(positions)

        return Segment(what, plan, contacts=contacts)

    def reach_for(
        self,
        arm: str,
        line: Segment,
        move: Segment,
        then_possible: Callable[[np.ndarray], bool],
        failure: str,
        *,
        seed: int,
        velocity_scale: float,
        try_line: Callable[[], bool] = lambda: True,
        starts: list[np.ndarray] = (),
    ) -> Callable[[np.ndarray], JointTrajectory]:
        """A plan to a pose from which the next motion exists (``then_possible`` at the end):
        the straight ``line`` when ``try_line()`` and it qualifies, else joint moves to IK
        solutions found from the arm's joints now, then from ``starts`` (each the arm's joints
        in a configuration a resolver rehearsed), then from random ones (seeded:
        reproducible), until one qualifies."""
        kin = self.robot
        mask = self.arm_mask(arm)

        def plan(positions: np.ndarray) -> JointTrajectory:
            if try_line():
                try:
                    trajectory = line.plan(positions)
                    if then_possible(trajectory.final):
                        return trajectory
                except NodeFailure:
                    pass
            rng = np.random.default_rng(seed)
            last = None
            frame, goal = move.target
            guard = self.guard(arm, move.contacts)
            task = FrameTask(frame, self.to_base(goal))
            given = []
            for joints in starts:
                given.append(positions.copy())
                given[-1][mask] = joints
            for attempt in range(REACH_ATTEMPTS + len(given)):
                start = positions if attempt == 0 else given[attempt - 1] if attempt <= len(given) else \
                    np.where(mask, kin.random_positions(rng), positions)
                result = self.clear_solution(arm, task, start, guard, avoid=attempt <= len(given))
                if not result.success:
                    last = NodeFailure(f"{move.what}: unreachable with the {arm} arm ({result.reason})")
                    continue
                if not then_possible(result.positions):
                    continue
                try:
                    # the ways round (beside the goal) only to configurations found near
                    # where the arm is or as rehearsed: tried for every random one, they
                    # would multiply the time a reach that cannot be made takes
                    trajectory = self.path_to(arm, frame, goal, positions, result.positions, guard, move.what,
                                              velocity_scale, sideways=attempt <= len(given))
                except NodeFailure as problem:
                    last = problem
                    continue
                # a way round may arrive in another configuration of the same pose (the joint
                # move arrives in the one just checked: not planned again)
                if np.allclose(trajectory.final[mask], result.positions[mask]) or then_possible(trajectory.final):
                    return trajectory
            raise NodeFailure(failure + (f" ({last})" if last else ""))

        return plan

    def move_above(self, arm: str, frame: str, above: pin.SE3, then: Segment, what: str, seed: int = 0,
                   starts: list[np.ndarray] = ()) -> Segment:
        """A move of ``arm`` to where ``frame`` is at ``above``, in an arm configuration from
        which the motion ``then`` (a grasp's straight way in) can be planned: near the end of
        the arm's reach, not every configuration over it can go straight down. ``starts``: the
        arm's joints to solve from first (a configuration a resolver found can go on)."""
        move = self.move_to(arm, frame, above, what)

        def can_go_on(positions: np.ndarray) -> bool:
            try:
                then.plan(positions)
                return True
            except NodeFailure:
                return False

        plan = self.reach_for(arm, move, move, can_go_on, f"{what}: no arm configuration there can go on to "
                              f"{then.what}", seed=seed, velocity_scale=SPEED["velocity_scale"], try_line=lambda: False,
                              starts=starts)
        return Segment(what, plan, target=move.target)

    def gripper(self, arm: str) -> str:
        return PR2_GRIPPER_FRAMES[arm]

    # -- lifecycle ------------------------------------------------------------------------

    def initialise(self) -> None:
        self.failure = ""
        self.done = "done"  # what the leaf says when it succeeds (a segment's plan may say more)
        self.motion_key = self.name
        self._checks: dict[int, tuple[JointTrajectory, Any, Guard]] = {}
        self._held = self._grasped()
        self.commanded: _Command | None = None
        try:
            self.queue = self.segments()
        except (NodeFailure, MissingInput) as failure:
            self.queue = []
            self.failure = str(failure)
        self.running: Segment | None = None

    def update(self) -> Status:
        if self.failure:
            self.feedback_message = self.failure
            return Status.FAILURE
        world = self.world
        lost = self._lost() or self._not_following()
        if lost:
            world.stop(self.motion_key)
            self.feedback_message = self.failure = lost
            return Status.FAILURE
        if self.running is not None:
            if self.running.until is not None and world.moving(self.motion_key) and self.running.until():
                world.stop(self.motion_key)
                self.commanded = None  # stopped on purpose: where it is now is where it should be
            if world.moving(self.motion_key):
                self.feedback_message = f"{self.running.what}"
                return Status.RUNNING
            done, self.running = self.running, None
            self.commanded = None
            if not self._finish(done):
                return Status.FAILURE
        while self.queue:
            segment = self.queue.pop(0)
            try:
                trajectory = segment.plan(world.joint_positions())
                if trajectory is not None and trajectory.duration > 0:
                    self._verify(segment, trajectory)
                    trajectory = self.gently(trajectory)
            except NodeFailure as failure:
                self.feedback_message = self.failure = str(failure)
                return Status.FAILURE
            if trajectory is not None and trajectory.duration > 0:
                world.execute(self.motion_key, trajectory)
                self.commanded = _Command(trajectory, world.time)
                self.running = segment
                self.feedback_message = segment.what
                return Status.RUNNING
            if not self._finish(segment):
                return Status.FAILURE
        self.feedback_message = self.done
        return Status.SUCCESS

    def _verify(self, segment: Segment, trajectory: JointTrajectory) -> None:
        """Check a trajectory for collisions before it runs (unless its plan did already):
        NodeFailure naming the bodies and the depth; the leaf's least clearance kept."""
        tips = self.tipping(trajectory.positions)
        if tips is not None:
            raise NodeFailure(f"{segment.what}: {tips}")
        checked = self._checks.pop(id(trajectory), None)
        if checked is not None and checked[0] is trajectory:
            _, check, guard = checked
        else:
            moving = np.any(np.abs(trajectory.positions - trajectory.positions[0]) > 1e-12, axis=0)
            arms = [arm for arm in ("left", "right") if np.any(moving & self.arm_mask(arm))]
            guard = self.guard(arms, segment.contacts)
            check = guard.check(trajectory.positions)
            if check.collision is not None:
                raise NodeFailure(f"{segment.what}: {check.collision.describe()}")
        # the motion under way, by whose rules each tick's clearance is measured (cutpour.clearance)
        self.context.motion = MotionUnderWay(guard, self.name)

    def _not_following(self) -> str:
        """Why the arm is not where its running trajectory commands it (the joint states read
        back against the command), or "" while it follows. A motion the controller stopped
        early (a blade stuck in a food) is judged by its segment's own check instead."""
        command = self.commanded
        if command is None:
            return ""
        trajectory = command.trajectory
        elapsed = self.world.time - command.started
        if not self.world.moving(self.motion_key) and elapsed < trajectory.duration - 1e-6:
            return ""
        wanted = trajectory.sample(min(elapsed, trajectory.duration))
        error = np.abs(self.world.joint_positions()[command.moving] - wanted[command.moving])
        if error.size == 0 or error.max() <= TRACKING_TOLERANCE_RAD:
            return ""
        joint = self.robot.joint_names[command.moving[int(np.argmax(error))]]
        arm = {"l": "left", "r": "right"}.get(joint[0], "")
        who, unit = (f"the {arm} arm", "rad") if arm else ("the torso", "m")
        return f"{who} does not move: {joint} is {error.max():.2f} {unit} from where it was commanded"

    def _finish(self, segment: Segment) -> bool:
        """Run the segment's ``then`` (a grasp, a check); False, with the reason kept, if it fails."""
        if segment.then is None:
            return True
        try:
            segment.then()
        except NodeFailure as failure:
            self.feedback_message = self.failure = str(failure)
            return False
        finally:
            self._held = self._grasped()  # a grasp or a release of its own
        return True

    def _grasped(self) -> dict[str, str]:
        world = self.context.world if self.context is not None else None
        if world is None:
            return {}
        return {arm: world.holding(arm) for arm in ("left", "right") if world.holding(arm) is not None}

    def _lost(self) -> str:
        """What a gripper held when this motion started (or since its own last grasp) and no
        longer holds: the fingers closed on nothing (the robot feels it)."""
        now = self._grasped()
        for arm, thing in self._held.items():
            if now.get(arm) != thing:
                return f"the {thing} slipped out of the {arm} gripper"
        return ""

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.context is not None and self.context.world is not None:
            self.world.stop(self.motion_key)
            self.commanded = None
