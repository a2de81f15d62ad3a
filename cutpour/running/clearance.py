"""One clearance for a run: measured each tick, where the robot is, by the planner's collision
model; states.npz keeps it per tick with the pair it was between, and report.json gives its
least over each motion leaf's ticks and over the run.

What it measures: the least distance of every body of the robot, and of what its grippers
hold, to anything the motion under way may not touch, by the rules that motion was planned
with (its ``Guard``: a blade may touch the food it cuts, fingers what they close on). Every
body counts, not only those the motion moves: a held loaf near something is near it whichever
arm moves. Two kinds of contact are left out besides: a held food and the slices cut from it,
which lie against it where the blade parted them (bread_island's loaf is 3.8 mm from the slice
just cut off it, by construction, not by a motion); and a contact the robot was already in when
a motion began, which the world and not the robot made (cut_slip's knife slips from the
fingers onto the loaf the other hand holds), as the planner allows it to be left, never
deepened.

Nodes name the motion under way in the run context (``RunContext.motion``: its rules and its
leaf, set by nodes/motion.py when it checks a trajectory before running it). Before the first
motion there is nothing to measure by (NaN).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from cutpour.geometry import is_slice_of
from cutpour.kinematics.collision import TOUCH, CollisionScene

__all__ = ["ClearanceMonitor", "Measured"]


@dataclass(frozen=True)
class Measured:
    """One tick's clearance (m; NaN before the first motion) and the pair it is between."""

    distance_m: float
    body: str = ""
    obstacle: str = ""


NOTHING_YET = Measured(math.nan)


class ClearanceMonitor:
    """Measures the clearance every tick (:meth:`measure`) and keeps each motion leaf's least."""

    def __init__(self, context: Any, world: Any, range_m: float):
        self.context, self.world, self.range_m = context, world, range_m
        self._every_body = np.ones(context.robot.nv, dtype=bool)  # not only those the motion moves
        # its own scene: the planners' is theirs to move about while they think
        self._scene: CollisionScene | None = None
        self.now: Measured = NOTHING_YET
        self._motion: Any = None  # the guard of the motion under way, and the contacts it began in
        self._began_in: dict[tuple[str, str], float] = {}
        self._node, self._positions = None, None  # what the last measurement was of
        #: per motion leaf (path): (least m, body, obstacle); "" bodies: nothing came within range
        self.least: dict[str, tuple[float, str, str]] = {}

    def measure(self) -> Measured:
        motion = self.context.motion
        if motion is None:
            self.now = NOTHING_YET
            return self.now
        guard, node = motion.guard, motion.node
        scene, positions = self._scene, self.world.positions
        began = guard is not self._motion
        if not began and node == self._node and np.array_equal(positions, self._positions):
            # the same motion's scene, the robot where it was: the same answer (a robot that
            # stands still while it thinks does so for many ticks)
            return self.now
        self._node, self._positions = node, positions.copy()
        if began:  # a new motion: measured in the scene it was planned in
            if scene is None:
                scene = self._scene = CollisionScene(self.context.robot)
            scene.load(guard.planned_in)
            self._motion = guard
        pieces = {(held.name, other.name): TOUCH for held in scene.held.values() for other in scene.obstacles
                  if is_slice_of(other.name, held.name)}
        allowed = guard.allowed.merged(pieces) if pieces else guard.allowed
        if began:  # the contacts it begins in are the world's doing
            self._began_in = scene.contacts_in(positions, allowed, self._every_body)
        if self._began_in:
            allowed = allowed.merged(self._began_in)
        found = scene.clearance(positions, allowed, self._every_body, within=self.range_m)
        self.now = Measured(found.distance_m, found.body, found.obstacle)
        before = self.least.get(node)
        if found.body and (before is None or not before[1] or found.distance_m < before[0]):
            self.least[node] = (found.distance_m, found.body, found.obstacle)
        elif before is None:
            self.least[node] = (self.range_m, "", "")
        return self.now
