"""The manipulation leaves that cutting and pouring share: detect, resolve_pick_up, pick_up,
retract, park_arms, place, release, holding (thesis chapters 4-5, as atomic motions).

Poses come from object knowledge: a tool's grip and edge, an object's box (derived from the
shape when the YAML has none). Every motion is solved with cutpour.kinematics; every failure
says what could not be done and why.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from py_trees.common import Status

from cutpour.kinematics import (PR2_ARM_JOINTS, FrameTask, JointTrajectory, MotionError, cartesian_motion, concatenate,
                                joint_motion)
from cutpour.plans import PourPlan
from cutpour.language.registry import Param
from cutpour.kinematics.reproducible import norm

from cutpour.planning.arm import Move, Sampled
from cutpour.planning.retreat import plan_retreat, retreat_ways
from cutpour.planning.grasps import PLACE_HEIGHTS_M, edge_frame, edge_pose, pickup_poses
from cutpour.planning.pour_geometry import beside_target
from cutpour.planning.reach import gripper_reach, scene_object
from cutpour.planning.scene import closing_on, putting_down, surface_under
from cutpour.planning.spots import spots_beside
from cutpour.planning.standing import here_pose, stand_value
from cutpour.planning.take import where_to_take

from .base import Leaf
from .motion import SPEED, MotionLeaf, NodeFailure, ResolverLeaf, Segment, close_on, first_that_plans

__all__ = [
    "Detect", "ResolvePickUp", "PickUp", "Retract", "ParkArms", "Place", "Release", "Holding", "MANIPULATION_LEAVES",
]

ARM = Param("arm", "str", doc="left or right", choices=("left", "right"))
OBJECT = Param("object", "object", doc="the name of an object in the scene")


class Detect(Leaf):
    """Find an object in the scene and write its pose (fails when it is not there)."""

    NODE_TYPE = "detect"
    PARAMS = (OBJECT,)
    OUTPUTS = ("detected",)
    OUTPUT_TYPES = {"detected": "dict"}

    def update(self) -> Status:
        name = self.value("object")
        world = self.context.world
        if world.perceive(name) is None:
            self.feedback_message = f"no {name} in the scene"
            return Status.FAILURE
        pose = world.detect(name)
        self.write("detected", {"object": name, "xyz": pose.translation.round(4).tolist()})
        self.feedback_message = f"{name} at {pose.translation.round(3).tolist()}"
        return Status.SUCCESS


def let_go_of(leaf: Leaf, arm: str, name: str) -> None:
    """Open ``arm``'s gripper on ``name`` where it is now: its fingers are still around it
    until they move away, and it is no longer one to put back."""
    leaf.world.release(arm)
    leaf.memory.let_go[arm] = name
    leaf.memory.picked_from.pop(name, None)
    leaf.memory.picked_at.pop(name, None)


class ResolvePickUp(ResolverLeaf):
    """Where to stand to pick an object up with ``arm`` (``take_stand``, for ``move_base``):
    here when the arm reaches the grasp, its way in and the lift; else the nearest place along
    the worktop the object lies on from which it does. A tree that finds a thing out of reach
    where it stands (a knife that fell away) drives there. Fails before the robot moves, saying
    what is out of reach from where."""

    NODE_TYPE = "resolve_pick_up"
    PARAMS = (OBJECT, ARM)
    OUTPUTS = ("take_stand",)
    OUTPUT_TYPES = {"take_stand": "stand"}

    def resolve(self) -> None:
        arm = self.value("arm")
        thing = scene_object(self.state, self.value("object"))
        place = where_to_take(self.state, arm, thing)
        self.write("take_stand", stand_value(place.stand))
        self.feedback_message = (f"the {thing.name} in reach of the {arm} arm"
                                 + (" here" if place.here else f" standing at {stand_value(place.stand).xy}"))


class PickUp(MotionLeaf):
    """Grasp an object from above (a tool at its grip) and lift it."""

    NODE_TYPE = "pick_up"
    PARAMS = (OBJECT, ARM, Param("pour", "pour_plan", None, "for a container: the pour it is taken for, usually "
                                 "\"{pour}\" (taken from the side away from the target, no finger between them)"))

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        thing = scene_object(self.state, self.value("object"))
        if world.holding(arm) is not None:
            raise NodeFailure(f"the {arm} gripper already holds the {world.holding(arm)}")
        pose = world.detect(thing.name)
        tool = thing.knowledge.tool
        direction = None
        pour = self.value("pour")
        if thing.knowledge.shape.container is not None and isinstance(pour, PourPlan) \
                and world.perceive(pour.target) is not None:
            direction = np.array(pour.take_direction, dtype=float)
            if not beside_target(thing, scene_object(self.state, pour.target), direction):
                direction = None  # held above the target: no finger comes between them
        above, grasp, lifted = pickup_poses(self.state, arm, thing, pose, direction)
        gripper = self.gripper(arm)
        taking = closing_on(arm, thing.name)

        def close() -> None:
            close_on(self, arm, thing.name)
            # where it was first taken from: one that slipped and is taken again from where it
            # fell still goes back to its place
            self.memory.picked_from.setdefault(thing.name, pose)
            self.memory.picked_at.setdefault(thing.name, here_pose(world))
            if tool is not None:
                self.robot.add_tool_frame(edge_frame(arm), gripper,
                                          self.memory.grasps[arm].in_gripper * edge_pose(thing))

        reach = Segment(f"reach the {thing.name}", self.line_to(arm, gripper, grasp, "grasp", taking).plan, close,
                        contacts=taking)
        # from above, in a configuration that can go straight down
        # (a container for a pour: first in the configuration its resolver found goes straight in)
        rehearsed = [pour.take_joints] if isinstance(pour, PourPlan) and pour.take_joints is not None else []
        to = self.move_above(arm, gripper, above, reach, f"to the {thing.name}", starts=rehearsed)
        return [
            to,
            reach,
            self._lift(arm, thing.name, self.line_or_move(arm, gripper, lifted, f"lift the {thing.name}")),
        ]

    def _lift(self, arm: str, name: str, lift: Segment) -> Segment:
        """``lift``, letting go of the object when there is no way to lift it: it stands where
        it was taken, and a retry starts from an open gripper."""

        def plan(positions: np.ndarray) -> Any:
            try:
                return lift.plan(positions)
            except NodeFailure:
                def let_go() -> None:
                    self.memory.grasps.pop(arm, None)
                    let_go_of(self, arm, name)

                self.afterwards(let_go)
                raise

        return dataclasses.replace(lift, plan=plan)


class Retract(MotionLeaf):
    """Lift the gripper away from the work: up, or up and back, or up and away from the other
    gripper, or lower and further back, by the first way that plans, in a line or a joint move
    (cutpour.planning.retreat names the thirteen ways in the order they are tried)."""

    NODE_TYPE = "retract"
    PARAMS = (ARM, Param("height", "float", 0.12, "how far up", unit="m", minimum=0.0))

    def segments(self) -> list[Segment]:
        arm = self.value("arm")
        ways = retreat_ways(self.state, arm, float(self.value("height")))
        left = self.memory.let_go.get(arm)
        leaving = closing_on(arm, left) if left is not None and self.world.holding(arm) is None else None

        def plan(positions: np.ndarray) -> JointTrajectory:
            trajectory, _ = plan_retreat(self.planner(), arm, ways, positions, leaving)
            return trajectory

        return [Segment("retract", plan, contacts=leaving)]


#: How far an arm in the way of something beside it is raised before it parks (m).
PARK_RISE_M = 0.12


class ParkArms(MotionLeaf):
    """Bring arms to the thesis' park posture (by default the arms that hold nothing)."""

    NODE_TYPE = "park_arms"
    PARAMS = (Param("arms", "str", "free", "left, right, both, or free: those holding nothing",
                    choices=("left", "right", "both", "free")),)

    def segments(self) -> list[Segment]:
        world = self.world
        choice = self.value("arms")
        arms = {"both": ["left", "right"], "left": ["left"], "right": ["right"]}.get(
            choice, [a for a in ("left", "right") if world.holding(a) is None])

        what = f"park {', '.join(arms) or 'no'} arm"

        def plan(positions: np.ndarray) -> Any:
            goal = self.robot.parked(positions, arms)
            if np.allclose(goal, positions):
                return None
            straight = joint_motion(self.robot, positions, goal, velocity_scale=SPEED["velocity_scale"])
            guard = self.guard(arms)
            check = guard.check(straight.positions, deepest=True)
            if check.collision is None:
                return self._checked(straight, check, guard, "JointMove")
            # in the way of something beside it (a held knife): one arm at a time, each
            # straight up first
            pieces, start = [], positions
            for arm in arms:
                pieces += self._up_and_park(arm, start, goal, what)
                start = pieces[-1].final
            trajectory = concatenate(pieces)
            again = guard.check(trajectory.positions)
            if again.collision is not None:
                raise NodeFailure(f"{what}: {check.collision.describe()}")
            ways = [self._checks[id(p)][3] for p in pieces if id(p) in self._checks]
            return self._checked(trajectory, again, guard, "Sampled" if "Sampled" in ways else "UpAndPark")

        return [Segment(what, plan)]

    def _up_and_park(self, arm: str, start: np.ndarray, parked: np.ndarray, what: str) -> list:
        """``arm`` from ``start`` to its joints in ``parked``, clear of everything: from where it
        is or after a first straight move of the gripper (turned any way: it holds nothing, and
        an arm at a joint limit can still move so) up by PARK_RISE_M, up and back towards the
        base, back, or to over where the hand parks; then in joint space, all joints at once or
        in stages (the shoulder's lift last or first: a straight joint move can swing the hand
        down through a worktop it starts above); else a path a sampling planner found. The first
        clear way; NodeFailure naming what the direct way meets."""
        kin, mask, gripper = self.robot, self.arm_mask(arm), self.gripper(arm)
        guard = self.guard(arm)
        here = self.state.frame_pose(gripper, start)
        back = self.world.base.translation - here.translation
        back[2] = 0.0
        back /= max(float(norm(back)), 1e-9)
        up = np.array([0.0, 0.0, PARK_RISE_M])
        hand_parked = self.state.frame_pose(gripper, np.where(mask, parked, start))
        points = [here.translation + offset for offset in
                  (up, PARK_RISE_M * back + up / 2, 2 * PARK_RISE_M * back + up, 2 * PARK_RISE_M * back)]
        points.append(hand_parked.translation + up)
        lift = np.zeros_like(mask)
        lift[kin.joint_index(PR2_ARM_JOINTS[arm][1])] = True

        def aways():
            yield []
            tasks = [FrameTask(gripper, self.to_base(pin.SE3(here.rotation, point)), orientation_cost=0.0)
                     for point in points]
            # the hand straight to where and as it parks: the joints left to move are the elbow's
            tasks.append(FrameTask(gripper, self.to_base(hand_parked)))
            for task in tasks:
                try:
                    yield [cartesian_motion(kin, start, {gripper: task}, active=mask, avoid=guard.constraints,
                                            **SPEED)]
                except MotionError:
                    continue

        def staged(q: np.ndarray) -> Any:
            for first in (None, mask & ~lift, lift):
                pieces, at = [], q
                for joints in ([first] if first is not None else []) + [mask]:
                    goal = np.where(joints, parked, at)
                    pieces.append(joint_motion(kin, at, goal, velocity_scale=SPEED["velocity_scale"]))
                    at = goal
                yield pieces

        direct = None
        for away in aways():
            for pieces in staged(away[-1].final if away else start):
                check = guard.check(concatenate(away + pieces).positions)
                if check.collision is None:
                    return away + pieces
                direct = direct or check.collision
        # a hand at the end of the reach, low over the worktop beside what it put down: every
        # staged joint move swings it through one or the other; a sampled path goes round
        sampled = Sampled().plan(self.planner(), Move(arm, gripper, hand_parked, start, np.where(mask, parked, start), guard,
                                                      what, SPEED["velocity_scale"]))
        if sampled is not None:
            return [sampled]
        raise NodeFailure(f"{what}: {direct.describe()}")


class _PlaceWays(NamedTuple):
    """How ``place`` puts a held object down at one spot: the way over it, down, and back up."""

    over: Callable[[np.ndarray], JointTrajectory]
    put: Segment
    retract: Segment


class Place(MotionLeaf):
    """Put a held object back down where it was picked up (or at ``at``, on the same worktop),
    and let go; when no arm motion puts it down where it was taken, 5 or 10 cm beside that
    (the food it cut lying too near), clear of everything else on the worktop."""

    NODE_TYPE = "place"
    PARAMS = (ARM, Param("at", "xy", None, "where to put it down instead: [x, y] on the worktop it was taken "
                         "from, usually \"{target_at}\" (null: where it was taken)"))

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        name = world.holding(arm)
        if name is None:
            raise NodeFailure(f"the {arm} gripper holds nothing to place")
        start = self.memory.picked_from.get(name)
        held = self.memory.grasps.get(arm)
        if start is None or held is None or held.name != name:
            raise NodeFailure(f"the {arm} gripper holds the {name}, which it did not pick up: no place to put it back")
        at = self.value("at")
        if at is not None:
            start = pin.SE3(start.rotation, np.array([float(at[0]), float(at[1]), start.translation[2]]))
        gripper = self.gripper(arm)
        surface = surface_under(self.state, start)
        down = putting_down(arm, name, surface)
        what = f"to above where the {name} goes"

        def let_go() -> None:
            let_go_of(self, arm, name)

        def ways_at(spot: pin.SE3) -> _PlaceWays:
            grasp = spot * held.in_gripper.inverse()
            # from as high as the arm reaches over the place, down to it (lower when no arm
            # configuration that high goes straight down)
            aboves = [pin.SE3(grasp.rotation, grasp.translation + [0, 0, height]) for height in PLACE_HEIGHTS_M]
            reached = [pose for pose in aboves if gripper_reach(self.state, arm, pose).success] or aboves[:1]
            put = Segment(f"put the {name} down", self.line_to(arm, gripper, grasp, "place", down).plan, let_go,
                          contacts=down)
            # over it in an arm configuration the way to which is clear (a held knife swung
            # through its own forearm on the straight joint move) and from which the way down
            # is straight; the way back up is to the height it came down from
            came_from: list[pin.SE3] = []

            def from_above(pose: pin.SE3) -> Segment:
                move = self.move_above(arm, gripper, pose, put, what)

                def plan(positions: np.ndarray) -> JointTrajectory:
                    trajectory = move.plan(positions)
                    came_from.append(pose)
                    return trajectory

                return Segment(what, plan)

            over = first_that_plans([from_above(pose) for pose in reached])

            def back_up(positions: np.ndarray) -> JointTrajectory:
                return self.line_or_move(arm, gripper, came_from[-1], "retract", closing_on(arm, name)).plan(positions)

            return _PlaceWays(over, put, Segment("retract", back_up, contacts=closing_on(arm, name)))

        def spots() -> Any:
            # where it was taken, else a few centimetres beside it (the food it cut lies too near)
            yield start
            if at is None:
                yield from spots_beside(self.state, name, start, surface)

        chosen: list[_PlaceWays] = []

        def over_a_spot(positions: np.ndarray) -> JointTrajectory:
            first = None
            for k, spot in enumerate(spots()):
                ways = ways_at(spot)
                try:
                    trajectory = ways.over(positions)
                except NodeFailure as problem:
                    first = first or problem
                    continue
                chosen.append(ways)
                if k > 0:
                    moved = float(norm(spot.translation[:2] - start.translation[:2]))
                    self.done = f"the {name} put down {moved * 100:.0f} cm beside where it was taken"
                return trajectory
            raise first

        return [
            Segment(what, over_a_spot),
            Segment(f"put the {name} down", lambda positions: chosen[-1].put.plan(positions), let_go, contacts=down),
            Segment("retract", lambda positions: chosen[-1].retract.plan(positions), contacts=closing_on(arm, name)),
        ]


class Release(Leaf):
    """Open the gripper: what it held stays where it is."""

    NODE_TYPE = "release"
    PARAMS = (ARM,)

    def update(self) -> Status:
        name = self.context.world.release(self.value("arm"))
        if name is not None:
            self.memory.let_go[self.value("arm")] = name
        self.feedback_message = f"released the {name}" if name else "held nothing"
        return Status.SUCCESS


class Holding(Leaf):
    """Succeed when the gripper holds the object (what its fingers tell the robot): the check
    before a recovery picks a dropped tool up again."""

    NODE_TYPE = "holding"
    CONDITION = True
    PARAMS = (ARM, OBJECT)

    def update(self) -> Status:
        arm, thing = self.value("arm"), self.value("object")
        held = self.context.world.holding(arm)
        self.feedback_message = f"the {arm} gripper holds {'the ' + held if held else 'nothing'}"
        return Status.SUCCESS if held == thing else Status.FAILURE


MANIPULATION_LEAVES = (Detect, ResolvePickUp, PickUp, Retract, ParkArms, Place, Release, Holding)
