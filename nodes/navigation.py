"""Driving the base: ``move_base`` plans a way on the kitchen floor around the furniture and
the objects (the arms as they are, what they hold included) and follows it in simulated time."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from py_trees.common import Status

from cutpour.kinematics import MotionError
from cutpour.kinematics.base_motion import base_path, wrap_angle
from cutpour.kinematics.base_planner import plan_base_path
from cutpour.registry import Param

from .base import Leaf, MissingInput
from .collisions import allowance, planning_scene
from .standing import here_pose

__all__ = ["MoveBase", "NAVIGATION_LEAVES", "ARRIVED_M", "ARRIVED_RAD"]

#: How near the goal the base must end (m, rad): the world follows its path exactly, so more
#: is a base that did not drive where it was sent.
ARRIVED_M, ARRIVED_RAD = 0.01, 0.02


def _pose_of(value: Any) -> np.ndarray:
    """``{xy: [x, y], yaw_deg: a}`` as (x, y, yaw rad)."""
    if not isinstance(value, dict) or "xy" not in value:
        raise MissingInput(f"a base pose is {{xy: [x, y], yaw_deg: a}}, not {value!r}")
    x, y = (float(v) for v in value["xy"])
    return np.array([x, y, math.radians(float(value.get("yaw_deg", 0.0)))])


class MoveBase(Leaf):
    """Drive the base to ``pose``: a way on the floor that keeps the robot's footprint (its
    base and the arms as they are, what the grippers hold included) 5 mm clear of furniture and
    objects, every pose along it checked with the collision model, within the PR2's speed and
    acceleration limits. RUNNING while it drives; FAILURE, with the reason, when there is no
    way; stopped where it is when interrupted."""

    NODE_TYPE = "move_base"
    PARAMS = (Param("pose", "any", doc="where to stand: {xy: [x, y], yaw_deg: a} (world), usually \"{stand}\""),)

    def initialise(self) -> None:
        self.failure = ""
        self.goal: np.ndarray | None = None
        self.driving = False
        try:
            self.goal = _pose_of(self.value("pose"))
            world = self.world
            start = here_pose(world)
            if np.linalg.norm(self.goal[:2] - start[:2]) < ARRIVED_M and abs(wrap_angle(self.goal[2] - start[2])) < ARRIVED_RAD:
                return  # already there
            scene, poses = planning_scene(self)
            kitchen = self.context.kitchen
            floor = None
            if kitchen is not None and kitchen.floor is not None:
                floor = (*kitchen.floor.x, *kitchen.floor.y)
            waypoints = plan_base_path(scene, world.joint_positions(), start, self.goal, floor,
                                       allowance(self, poses))
            world.drive(self.name, base_path(waypoints))
            self.driving = True
        except (MissingInput, MotionError) as problem:
            self.failure = str(getattr(problem, "reason", problem))

    def update(self) -> Status:
        if self.failure:
            self.feedback_message = self.failure
            return Status.FAILURE
        if self.driving and self.world.moving(self.name):
            self.feedback_message = "driving"
            return Status.RUNNING
        here = here_pose(self.world)
        off = float(np.linalg.norm(here[:2] - self.goal[:2]))
        turn = abs(wrap_angle(here[2] - self.goal[2]))
        if off > ARRIVED_M or turn > ARRIVED_RAD:
            self.feedback_message = f"the base stopped {off * 1000:.0f} mm and {math.degrees(turn):.0f} deg from its goal"
            return Status.FAILURE
        self.feedback_message = "there"
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.context is not None and self.context.world is not None:
            self.world.stop(self.name)


NAVIGATION_LEAVES = (MoveBase,)
