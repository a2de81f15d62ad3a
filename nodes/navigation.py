"""Driving the base: ``move_base`` plans a way on the kitchen floor around the furniture and
the objects (the arms as they are, what they hold included) and follows it in simulated time;
``carry`` lifts what a gripper holds over what stands on the worktop before it drives, so that
the base may stand where the held thing would otherwise come down on another."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin
from py_trees.common import Status

from cutpour.kinematics import MotionError
from cutpour.kinematics.base_motion import base_path, wrap_angle
from cutpour.kinematics.base_planner import plan_base_path
from cutpour.plans import Stand
from cutpour.language.registry import Param
from cutpour.kinematics.reproducible import matmul, norm

from .base import Leaf, MissingInput
from cutpour.planning.reach import held_pose, scene_object
from cutpour.planning.scene import allowance, planning_scene, surface_under
from cutpour.planning.standing import here_pose

from .motion import MotionLeaf, NodeFailure, Segment, first_that_plans
from .torso import torso_motion

__all__ = ["MoveBase", "Carry", "NAVIGATION_LEAVES", "ARRIVED_M", "ARRIVED_RAD", "CARRY_CLEARANCE_M"]

#: How near the goal the base must end (m, rad): the world follows its path exactly, so more
#: is a base that did not drive where it was sent.
ARRIVED_M, ARRIVED_RAD = 0.01, 0.02


def _pose_of(value: Any) -> np.ndarray:
    """A :class:`~cutpour.plans.Stand`, or ``{xy: [x, y], yaw_deg: a}`` as a tree writes it, as
    (x, y, yaw rad)."""
    if isinstance(value, Stand):
        xy, yaw_deg = value.xy, value.yaw_deg
    elif isinstance(value, dict) and "xy" in value:
        xy, yaw_deg = value["xy"], value.get("yaw_deg", 0.0)
    else:
        raise MissingInput(f"a base pose is {{xy: [x, y], yaw_deg: a}}, not {value!r}")
    x, y = (float(v) for v in xy)
    return np.array([x, y, math.radians(float(yaw_deg))])


class MoveBase(Leaf):
    """Drive the base to ``pose``: a way on the floor that keeps the robot's footprint (its
    base and the arms as they are, what the grippers hold included) 5 mm clear of furniture and
    objects, every pose along it checked with the collision model, within the PR2's speed and
    acceleration limits. RUNNING while it drives; FAILURE, with the reason, when there is no
    way; stopped where it is when interrupted."""

    NODE_TYPE = "move_base"
    MOVES = True
    PARAMS = (Param("pose", "stand", doc="where to stand: {xy: [x, y], yaw_deg: a} (world), usually \"{stand}\""),)

    def initialise(self) -> None:
        self.failure = ""
        self.goal: np.ndarray | None = None
        self.driving = False
        try:
            self.goal = _pose_of(self.value("pose"))
        except MissingInput as problem:
            self.failure = str(problem)
            return
        start = here_pose(self.world)
        if norm(self.goal[:2] - start[:2]) < ARRIVED_M and abs(wrap_angle(self.goal[2] - start[2])) < ARRIVED_RAD:
            return  # already there
        self.think(lambda: self._way(start))

    def _way(self, start: np.ndarray) -> list[np.ndarray]:
        """The waypoints of a way from ``start`` to the goal (MotionError: none)."""
        scene, poses = planning_scene(self.state)
        kitchen = self.context.kitchen
        floor = None
        if kitchen is not None and kitchen.floor is not None:
            floor = (*kitchen.floor.x, *kitchen.floor.y)
        return plan_base_path(scene, self.world.joint_positions(), start, self.goal, floor,
                              allowance(self.state, poses))

    def update(self) -> Status:
        if self.failure:
            self.feedback_message = self.failure
            return Status.FAILURE
        if self.thinking():
            thinking = self.thought()
            if thinking is None:
                self.feedback_message = "thinking: a way there"
                return Status.RUNNING
            try:
                waypoints = thinking.outcome()
            except MotionError as problem:
                self.feedback_message = self.failure = str(getattr(problem, "reason", problem))
                return Status.FAILURE
            self.world.drive(self.name, base_path(waypoints))
            self.driving = True
        if self.driving and self.world.moving(self.name):
            self.feedback_message = "driving"
            return Status.RUNNING
        here = here_pose(self.world)
        off = float(norm(here[:2] - self.goal[:2]))
        turn = abs(wrap_angle(here[2] - self.goal[2]))
        if off > ARRIVED_M or turn > ARRIVED_RAD:
            self.feedback_message = f"the base stopped {off * 1000:.0f} mm and {math.degrees(turn):.0f} deg from its goal"
            return Status.FAILURE
        self.feedback_message = "there"
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.context is not None and self.context.world is not None:
            self.world.stop(self.name)


#: How far over the tallest thing on the worktop a carried object's lowest point is lifted (m):
#: the base planner's margin and a centimetre, so that from above it passes over the others.
CARRY_CLEARANCE_M = 0.03
#: How far a carried thing may be drawn back towards the robot as it is lifted, in the order
#: tried (m).
CARRY_DRAW_BACK_M = (0.0, 0.10, 0.20)
#: A carried container moves upright and slowly (nothing sloshes out).
CARRY_SPEED = {"linear_speed": 0.15, "velocity_scale": 0.5}


def height_range(seen: Any, pose: pin.SE3) -> tuple[float, float]:
    """The heights of an object's lowest and highest points (its box's corners) at ``pose`` (m)."""
    reach = float(matmul(np.abs(pose.rotation[2, :]), np.asarray(seen.half, dtype=float)))
    return float(pose.translation[2]) - reach, float(pose.translation[2]) + reach


class Carry(MotionLeaf):
    """Lift what ``arm`` holds, turned as it is (straight up, else drawn back towards the
    robot, else with the torso), until its lowest point is CARRY_CLEARANCE_M over the tallest
    object on the worktop under it: the base drives with it there, and where it stops the held
    thing is over the others, not among them (a cup carried at the height it was lifted to would
    come down beside the cup it is to pour into). Nothing to do when it is that high already."""

    NODE_TYPE = "carry"
    PARAMS = (Param("arm", "str", doc="the arm that holds what is carried", choices=("left", "right")),
              Param("clearance", "float", CARRY_CLEARANCE_M, "how far over the tallest object", unit="m",
                    minimum=0.0))

    def segments(self) -> list[Segment]:
        arm = self.value("arm")
        held = self.memory.grasps.get(arm)
        pose = held_pose(self.state, arm)
        thing = scene_object(self.state, held.name)
        world = self.world
        surface = surface_under(self.state, pose)
        seen = {name: world.detect(name) for name in world.visible() if name != held.name}  # one look each
        tops = [height_range(scene_object(self.state, name), at)[1] for name, at in seen.items()
                if surface_under(self.state, at) == surface]
        if surface is not None:
            tops.append(float(self.context.kitchen.surfaces[surface].height))
        if not tops:
            self.feedback_message = f"nothing under the {held.name}"
            return []
        rise = max(tops) + float(self.value("clearance")) - height_range(thing, pose)[0]
        if rise <= 0.0:
            self.feedback_message = f"the {held.name} is over everything already"
            return []
        gripper = self.gripper(arm)
        here = self.frame_pose(gripper)
        # straight up; an arm at the end of its reach may only get up drawn back towards the robot
        back = world.base.translation - here.translation
        back[2] = 0.0
        back /= max(float(norm(back)), 1e-9)
        goals = [pin.SE3(here.rotation, here.translation + np.array([0.0, 0.0, rise]) + d * back)
                 for d in CARRY_DRAW_BACK_M]
        what = f"lift the {held.name} {rise * 100:.0f} cm to carry it"
        self.feedback_message = what
        routes = [self.line_to(arm, gripper, goal, what, **CARRY_SPEED) for goal in goals]
        routes += [self.move_to(arm, gripper, goal, what, velocity_scale=CARRY_SPEED["velocity_scale"]) for goal in goals]
        # an arm raised as high as it goes to take a thing at the end of its reach lifts it no
        # further: the torso does, the arm as it is
        routes.append(Segment(what, self._with_the_torso(held.name, rise, what)))
        return [Segment(what, first_that_plans(routes))]

    def _with_the_torso(self, name: str, rise: float, what: str) -> Any:
        """A plan raising the torso by ``rise`` (m), the arm holding ``name`` as it is."""
        motion = torso_motion(self, lambda now: now + rise)

        def plan(positions: np.ndarray) -> Any:
            try:
                trajectory = motion(positions)
            except NodeFailure as problem:
                raise NodeFailure(f"{what} with the torso: {problem}") from None
            self.done = f"lifted the {name} {rise * 100:.0f} cm with the torso"
            return trajectory

        return plan


NAVIGATION_LEAVES = (MoveBase, Carry)
