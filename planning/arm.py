"""The arm planner: a collision-free motion of one arm to a pose, its ways tried in order.

A motion leaf asks :class:`ArmPlanner` for a trajectory and runs it. The planner plans on a
:class:`~cutpour.planning.state.PlanningState` (the robot as it senses itself now), with the
collision rules of :mod:`.scene`, and keeps what it may not do with what a gripper carries
(:class:`Carrying`: a container with contents stays upright and is carried slowly).

A move from one configuration to another tries, in order, the ways of :data:`WAYS`: straight in
joint space; the frame along its straight line; up, across and down (over the top); in level
from beside the goal (in from the side); a joint move to near the goal and a line in (a
swing); a path a sampling planner found. Each way is a small class; the first clear one wins.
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
from cutpour.kinematics.inverse import IKResult
from cutpour.kinematics.joint_planner import plan_joint_path
from cutpour.kinematics.reproducible import arccos, matmul

from .failure import NodeFailure
from .poses import level_axes, level_unit
from .reach import REACH_TOLERANCE
from .scene import Contacts, Guard
from .state import HeldThing

if TYPE_CHECKING:
    from cutpour.kinematics.collision import PathCheck

    from .state import PlanningState

__all__ = ["ArmPlanner", "Carrying", "Move", "Reach", "WAYS", "JointMove", "AlongTheLine", "OverTheTop",
           "InFromTheSide", "Swing", "Sampled", "SPEED", "PATH_TOLERANCE_M", "CARRY_TILT_MAX_DEG", "held_back"]

#: The fraction of the URDF velocity limits motions use, and their Cartesian speeds.
SPEED = {"velocity_scale": 0.8, "linear_speed": 0.25}
#: How far a straight motion may stray from its line before its end (m): a millimetre, what
#: a real arm's controller tracks to, so that an arm near a joint limit can still follow it.
PATH_TOLERANCE_M = 1e-3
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
UPRIGHT_SAMPLES = 60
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


@dataclass(frozen=True)
class Carrying:
    """What a motion may not do with a container that has contents in it, held by an arm: tip
    it more than CARRY_TILT_MAX_DEG from upright, or carry it faster than CARRY_SPEED_MAX_M_S.
    ``pours``: the motion is a pour's, meant to tip and move it (no rule applies)."""

    state: PlanningState
    pours: bool = False

    def carried(self) -> list[tuple[str, HeldThing]]:
        """The arms holding a container with contents in it, and their grasps."""
        if self.pours:
            return []
        senses, carried = self.state.senses, []
        for arm in ("left", "right"):
            held = self.state.holds(arm)
            if held is None:
                continue
            seen = senses.perceive(held.name)
            if seen is not None and seen.knowledge.shape.container is not None and senses.beads_seen(held.name) > 0:
                carried.append((arm, held))
        return carried

    def tipping(self, positions: np.ndarray) -> str | None:
        """Why a trajectory (its configurations, one per row) must not run: it turns a held
        container that has contents in it more than CARRY_TILT_MAX_DEG from upright (or further
        than it starts, if it starts beyond); None when it does not."""
        robot = self.state.robot
        for arm, held in self.carried():
            rows = positions[np.unique(np.linspace(0, len(positions) - 1, UPRIGHT_SAMPLES).round().astype(int))]
            # the base only turns about the vertical: the tilt in its frame is the tilt
            ups = [matmul(robot.frame_pose(q, PR2_GRIPPER_FRAMES[arm]).rotation, held.in_gripper.rotation)[2, 2]
                   for q in rows]
            tilts = np.degrees(arccos(np.clip(ups, -1.0, 1.0)))
            if tilts.max() > max(CARRY_TILT_MAX_DEG, tilts[0] + 1.0):
                return (f"it would tip the {held.name} {tilts.max():.0f} deg with "
                        f"{self.state.senses.beads_seen(held.name)} beads in it (at most {CARRY_TILT_MAX_DEG:.0f} deg "
                        "while carried)")
        return None

    def gently(self, trajectory: JointTrajectory) -> JointTrajectory:
        """``trajectory`` timed so that no held container with contents in it moves faster than
        CARRY_SPEED_MAX_M_S (its waypoints kept; only slower where it would be faster)."""
        carried = self.carried()
        if not carried or len(trajectory.times) < 2:
            return trajectory
        robot = self.state.robot
        spans = np.diff(trajectory.times)
        for arm, held in carried:
            where = np.array([(robot.frame_pose(q, PR2_GRIPPER_FRAMES[arm]) * held.in_gripper).translation
                              for q in trajectory.positions])
            spans = np.maximum(spans, np.linalg.norm(np.diff(where, axis=0), axis=1) / CARRY_SPEED_MAX_M_S)
        times = np.concatenate([[0.0], np.cumsum(spans)])
        if np.allclose(times, trajectory.times):
            return trajectory
        return dataclasses.replace(trajectory, times=times)


@dataclass(frozen=True)
class Move:
    """One motion asked of the planner: ``arm`` from ``start`` to ``goal`` (joint positions at
    which ``frame`` is at ``goal_world``), under ``guard``'s rules; ``what`` names it in a
    failure."""

    arm: str
    frame: str
    goal_world: pin.SE3
    start: np.ndarray
    goal: np.ndarray
    guard: Guard
    what: str
    velocity_scale: float

    @property
    def options(self) -> dict[str, float]:
        return {**SPEED, "velocity_scale": self.velocity_scale}


@dataclass(frozen=True)
class Reach:
    """A reach for a pose from which the next motion exists: ``frame`` of ``arm`` to
    ``goal_world`` (``what`` names it), ``then_possible`` asked of each configuration found,
    ``failure`` said when none qualifies; ``starts`` the arm's joints to solve from after where
    it is (configurations a resolver rehearsed), then random ones drawn with ``seed``."""

    arm: str
    frame: str
    goal_world: pin.SE3
    what: str
    then_possible: Callable[[np.ndarray], bool]
    failure: str
    seed: int
    velocity_scale: float
    contacts: Contacts | None = None
    starts: tuple[np.ndarray, ...] = ()


class Way:
    """One way for a move that cannot go straight in joint space; ``sideways``: tried only when
    the move may come in from beside its goal."""

    sideways = False

    def plan(self, planner: "ArmPlanner", move: Move) -> JointTrajectory | None:
        raise NotImplementedError


class _Lines(Way):
    """Ways made of straight lines of the frame through poses (routes), the last at the goal."""

    def routes(self, planner: "ArmPlanner", move: Move) -> list[list[pin.SE3]]:
        raise NotImplementedError

    def plan(self, planner: "ArmPlanner", move: Move) -> JointTrajectory | None:
        for route in self.routes(planner, move):
            try:
                pieces, start = [], move.start
                for pose in route:
                    piece = cartesian_motion(planner.robot, start, {move.frame: planner.to_base(pose)},
                                             active=planner.arm_mask(move.arm), avoid=move.guard.constraints,
                                             **move.options)
                    pieces.append(piece)
                    start = piece.final
            except MotionError:
                continue
            clear = planner.clear(pieces, move.guard, type(self).__name__)
            if clear is not None:
                return clear
        return None


def _over(planner: "ArmPlanner", move: Move) -> tuple[pin.SE3, float]:
    """Where the frame is at the start, and the height VIA_HEIGHT_M over the higher end."""
    here = planner.frame_pose(move.frame, move.start)
    return here, max(here.translation[2], move.goal_world.translation[2]) + VIA_HEIGHT_M


class AlongTheLine(_Lines):
    """The frame along its straight line to the goal, the arm kept off obstacles."""

    def routes(self, planner: "ArmPlanner", move: Move) -> list[list[pin.SE3]]:
        return [[move.goal_world]]


class OverTheTop(_Lines):
    """Up to VIA_HEIGHT_M over the higher end, across above both ends, and down."""

    def routes(self, planner: "ArmPlanner", move: Move) -> list[list[pin.SE3]]:
        here, height = _over(planner, move)
        goal = move.goal_world
        return [[pin.SE3(here.rotation, np.array([*here.translation[:2], height])),
                 pin.SE3(goal.rotation, np.array([*goal.translation[:2], height])), goal]]


class InFromTheSide(_Lines):
    """To SIDE_IN_M beside the goal along one of its frame's level axes (each way), straight or
    over the top, and in level from there."""

    sideways = True

    def routes(self, planner: "ArmPlanner", move: Move) -> list[list[pin.SE3]]:
        here, height = _over(planner, move)
        goal, routes = move.goal_world, []
        for level in level_axes(goal):
            for side in (level, -level):
                beside = goal.translation + SIDE_IN_M * side
                routes.append([pin.SE3(goal.rotation, beside), goal])
                routes.append([pin.SE3(here.rotation, np.array([*here.translation[:2], height])),
                               pin.SE3(goal.rotation, np.array([*beside[:2], height])),
                               pin.SE3(goal.rotation, beside), goal])
        return routes


class Swing(Way):
    """A joint move to a configuration near the goal, solved from the goal's, then the frame in
    a line from there: over the goal (SWING_OVER_M, the lowest first), or SIDE_IN_M beside it,
    nearer the robot first; each from here, then after the frame goes up and away from the
    other gripper by SWING_LIFT_M. The way for a long move that no line can follow (both ends
    near the end of the reach) and that a joint move between the two ends sweeps through the
    other hand near the goal."""

    sideways = True

    def plan(self, planner: "ArmPlanner", move: Move) -> JointTrajectory | None:
        kin, mask, guard, frame, goal_world = planner.robot, planner.arm_mask(move.arm), move.guard, move.frame, \
            move.goal_world
        options = move.options
        to_robot = planner.state.base.translation - goal_world.translation
        sides = [level for axis in level_axes(goal_world) for level in (axis, -axis)]
        sides.sort(key=lambda side: -float(matmul(side, to_robot)))
        vias = [goal_world.translation + [0.0, 0.0, h] for h in SWING_OVER_M]
        vias += [goal_world.translation + SIDE_IN_M * side for side in sides]

        def through(lead: list[JointTrajectory], via: np.ndarray) -> JointTrajectory | None:
            try:
                swing = joint_motion(kin, lead[-1].final if lead else move.start, via,
                                     velocity_scale=options["velocity_scale"])
                line = cartesian_motion(kin, swing.final, {frame: planner.to_base(goal_world)}, active=mask,
                                        avoid=guard.constraints, **options)
            except MotionError:
                return None
            return planner.clear([*lead, swing, line], guard, "Swing")

        found = []  # the configurations near the goal that are clear, solved once for both passes
        for at in vias:
            via = planner.clear_solution(move.arm, FrameTask(frame, planner.to_base(pin.SE3(goal_world.rotation, at))),
                                         move.goal, guard, avoid=False)
            if via.success:
                found.append(via.positions)
                swung = through([], via.positions)
                if swung is not None:
                    return swung
        if not found:
            return None
        here = planner.frame_pose(frame, move.start)
        other = planner.frame_pose(PR2_GRIPPER_FRAMES["left" if move.arm == "right" else "right"], move.start).translation
        away = level_unit(here.translation - other)
        up = here.translation + [0.0, 0.0, SWING_LIFT_M] + (SWING_LIFT_M * away if away is not None else 0.0)
        try:
            # turned any way: at the end of the reach the frame may rise only so
            lifting = FrameTask(frame, planner.to_base(pin.SE3(here.rotation, up)), orientation_cost=0.0)
            lead = [cartesian_motion(kin, move.start, {frame: lifting}, active=mask, avoid=guard.constraints,
                                     **options)]
        except MotionError:
            return None
        for via in found:
            swung = through(lead, via)
            if swung is not None:
                return swung
        return None


class Sampled(Way):
    """Joint moves through the corners of a path that a sampling planner found round what is
    in the way (kinematics.joint_planner), nothing held tipped on it: the last way tried, for a
    passage too narrow for the others (a knife brought down beside the fingers holding the
    food)."""

    sideways = True

    def plan(self, planner: "ArmPlanner", move: Move) -> JointTrajectory | None:
        kin, guard = planner.robot, move.guard

        def clear(q: np.ndarray) -> bool:
            return guard.clear(q) and planner.carrying.tipping(np.stack([move.start, q])) is None

        corners = plan_joint_path(kin, move.start, move.goal, planner.arm_mask(move.arm), clear, seed=PLANNER_SEED)
        if corners is None:
            return None
        return planner.clear([joint_motion(kin, a, b, velocity_scale=move.velocity_scale)
                              for a, b in zip(corners, corners[1:])], guard, "Sampled")


#: The ways a move that cannot go straight in joint space tries, in order.
WAYS: tuple[Way, ...] = (AlongTheLine(), OverTheTop(), InFromTheSide(), Swing(), Sampled())


class JointMove:
    """Straight in joint space: the first way, and the one whose collision a failure names."""

    @staticmethod
    def plan(planner: "ArmPlanner", move: Move) -> tuple[JointTrajectory | None, str]:
        """The joint move when it is clear and tips nothing, else None and why not."""
        trajectory = joint_motion(planner.robot, move.start, move.goal, velocity_scale=move.velocity_scale)
        check = move.guard.check(trajectory.positions, deepest=True)
        tips = planner.carrying.tipping(trajectory.positions)
        if check.collision is None and tips is None:
            return planner.checked(trajectory, check, move.guard, "JointMove"), ""
        return None, check.collision.describe() if check.collision is not None else tips


class ArmPlanner:
    """Collision-free motions of the arms from ``state``: ``contacts`` those every motion it
    plans may make besides the standing ones (a blade in its food), ``carrying`` the rules for
    what the grippers hold, and ``checks`` where the collision check of each trajectory it
    returns is kept (by id), so that the leaf that runs it does not check it again."""

    def __init__(self, state: PlanningState, carrying: Carrying, contacts: Contacts | None = None,
                 checks: dict[int, tuple[JointTrajectory, Any, Guard]] | None = None):
        self.state, self.robot, self.carrying, self.contacts = state, state.robot, carrying, contacts
        self.checks = {} if checks is None else checks
        #: the name of the way the last :meth:`path_to` found (None: none was clear)
        self.way: str | None = None

    # -- small things ------------------------------------------------------------------------

    def arm_mask(self, arm: str) -> np.ndarray:
        return self.robot.joint_mask(PR2_ARM_JOINTS[arm])

    def to_base(self, pose_world: pin.SE3) -> pin.SE3:
        return self.state.base.actInv(pose_world)

    def frame_pose(self, frame: str, positions: np.ndarray | None = None) -> pin.SE3:
        return self.state.frame_pose(frame, positions)

    def guard(self, arms: str | list[str], contacts: Contacts | None = None) -> Guard:
        """The collision rules of a motion of ``arms`` now, with the planner's and
        ``contacts``'s allowed contacts."""
        own = self.contacts

        def both(state: PlanningState, poses: dict) -> dict:
            return {**own(state, poses), **contacts(state, poses)}

        merged = both if own is not None and contacts is not None else own or contacts
        return Guard.for_arms(self.state, [arms] if isinstance(arms, str) else arms, merged)

    def checked(self, trajectory: JointTrajectory, check: PathCheck, guard: Guard, way: str) -> JointTrajectory:
        """Keep the check of a trajectory planned here (so it is not checked twice), and the
        way it goes (the leaf that runs it says so in its trace)."""
        self.checks[id(trajectory)] = (trajectory, check, guard, way)
        return trajectory

    def clear(self, pieces: list[JointTrajectory], guard: Guard, way: str) -> JointTrajectory | None:
        """The pieces as one motion, going ``way``, when it is clear of everything and tips
        nothing held."""
        trajectory = concatenate(pieces)
        check = guard.check(trajectory.positions)
        if check.collision is None and self.carrying.tipping(trajectory.positions) is None:
            return self.checked(trajectory, check, guard, way)
        return None

    # -- IK ----------------------------------------------------------------------------------

    def clear_solution(self, arm: str, task: FrameTask, seed: np.ndarray, guard: Guard, avoid: bool = True
                       ) -> IKResult:
        """IK of ``task`` for ``arm`` from ``seed`` to joint positions clear of obstacles: the
        plain solution when it is clear, else (``avoid``) one whose iterates kept off obstacles
        (slower, and it may stall behind one). A solution that collides is no success."""
        kin, mask = self.robot, self.arm_mask(arm)
        result = solve_pose(kin, [task], seed, active=mask, max_iterations=400, **REACH_TOLERANCE)
        if result.success and guard.clear(result.positions):
            return result
        if avoid:
            avoided = guard.solve(kin, task, seed, active=mask)
            if avoided.success and guard.clear(avoided.positions):
                return avoided
        if result.success:  # it reaches, but only through something
            return dataclasses.replace(result, success=False, collision=guard.first_collision(result.positions))
        return result

    # -- motions -----------------------------------------------------------------------------

    def path_to(self, move: Move, sideways: bool = True) -> JointTrajectory:
        """A collision-free motion for ``move``: straight in joint space when that is free, else
        the first of WAYS that is (those that come in from the side only when ``sideways``).
        NodeFailure naming the joint move's collision when none is free."""
        trajectory, first = JointMove.plan(self, move)
        self.way = JointMove.__name__
        if trajectory is not None:
            return trajectory
        for way in WAYS:
            if way.sideways and not sideways:
                continue
            trajectory = way.plan(self, move)
            if trajectory is not None:
                self.way = type(way).__name__
                return trajectory
        self.way = None
        raise NodeFailure(f"{move.what}: {first}")

    def move(self, arm: str, frame: str, goal_world: pin.SE3, positions: np.ndarray, what: str,
             velocity_scale: float, contacts: Contacts | None = None) -> JointTrajectory:
        """A move of ``arm`` to where ``frame`` is at ``goal_world``: to an IK solution clear of
        obstacles, by :meth:`path_to`."""
        guard = self.guard(arm, contacts)
        result = self.clear_solution(arm, FrameTask(frame, self.to_base(goal_world)), positions, guard)
        if not result.success:
            raise NodeFailure(f"{what}: unreachable with the {arm} arm ({result.reason})")
        return self.path_to(Move(arm, frame, goal_world, positions, result.positions, guard, what, velocity_scale))

    def line(self, arm: str, frame: str, goal_world: pin.SE3, positions: np.ndarray, what: str,
             contacts: Contacts | None = None, **options: Any) -> JointTrajectory:
        """A straight line of ``frame`` to ``goal_world``, only ``arm`` moving, the rest of the
        arm kept off obstacles; once more in finer steps where a joint would jump."""
        guard = self.guard(arm, contacts)
        asked = {**SPEED, "path_tolerance_m": PATH_TOLERANCE_M, **options}
        # near a singularity a joint turns fast for a little of the line: the same line in
        # finer steps keeps each of them within the step
        finer = {**asked, **{key: asked.get(key, default) / LINE_REFINE for key, default in LINE_STEPS.items()}}
        for steps in (asked, finer):
            try:
                trajectory = cartesian_motion(self.robot, positions, {frame: self.to_base(goal_world)},
                                              active=self.arm_mask(arm), avoid=guard.constraints, **steps)
                break
            except MotionError as error:
                if not error.jump or steps is finer:
                    raise NodeFailure(f"{what}: {error.reason}{held_back(guard, error)}") from None
        check = guard.check(trajectory.positions)
        if check.collision is not None:
            raise NodeFailure(f"{what}: {check.collision.describe()}")
        return self.checked(trajectory, check, guard, "Line")

    def reach(self, reach: Reach, positions: np.ndarray) -> JointTrajectory:
        """Joint moves to IK solutions of ``reach`` found from the arm's joints now, then from
        its ``starts``, then from random ones (seeded: reproducible), until one from which
        ``then_possible`` holds has a clear way there."""
        kin, arm, mask = self.robot, reach.arm, self.arm_mask(reach.arm)
        rng = np.random.default_rng(reach.seed)
        last = None
        guard = self.guard(arm, reach.contacts)
        task = FrameTask(reach.frame, self.to_base(reach.goal_world))
        given = []
        for joints in reach.starts:
            given.append(positions.copy())
            given[-1][mask] = joints
        for attempt in range(REACH_ATTEMPTS + len(given)):
            start = positions if attempt == 0 else given[attempt - 1] if attempt <= len(given) else \
                np.where(mask, kin.random_positions(rng), positions)
            result = self.clear_solution(arm, task, start, guard, avoid=attempt <= len(given))
            if not result.success:
                last = NodeFailure(f"{reach.what}: unreachable with the {arm} arm ({result.reason})")
                continue
            if not reach.then_possible(result.positions):
                continue
            try:
                # the ways round (beside the goal) only to configurations found near where the
                # arm is or as rehearsed: tried for every random one, they would multiply the
                # time a reach that cannot be made takes
                trajectory = self.path_to(Move(arm, reach.frame, reach.goal_world, positions, result.positions, guard,
                                               reach.what, reach.velocity_scale), sideways=attempt <= len(given))
            except NodeFailure as problem:
                last = problem
                continue
            # a way round may arrive in another configuration of the same pose (the joint move
            # arrives in the one just checked: not planned again)
            if np.allclose(trajectory.final[mask], result.positions[mask]) or reach.then_possible(trajectory.final):
                return trajectory
        raise NodeFailure(reach.failure + (f" ({last})" if last else ""))
