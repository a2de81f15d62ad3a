"""The base of every leaf that moves an arm: its segments made in ``initialise``, each thought
out and then followed while RUNNING.

A motion leaf is a list of segments, each planned when the previous one has finished (so
it starts from where the arm really is): a joint-space move to an IK solution, or a
Cartesian straight line. ``update`` never blocks: the planning of a segment is thought out
over ticks (cutpour.planning.thinking), the arm standing still meanwhile; it returns RUNNING
while it thinks and while the world follows the trajectory, and FAILURE with a readable
reason when a segment cannot be planned or its check fails. An interrupted motion is stopped
(and its thinking called off) in ``terminate``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from py_trees.common import Status

from cutpour.context import MotionUnderWay
from cutpour.kinematics import PR2_GRIPPER_FRAMES, JointTrajectory
from cutpour.planning.arm import CARRY_TILT_MAX_DEG, PATH_TOLERANCE_M, SPEED
from cutpour.planning.failure import NodeFailure
from cutpour.planning.reach import looked_at
from cutpour.planning.scene import Guard

from .base import HeldThing, Leaf, MissingInput
from .segments import ArmSegments, Segment, first_that_plans

__all__ = ["MotionLeaf", "ResolverLeaf", "Segment", "NodeFailure", "first_that_plans", "close_on", "SPEED",
           "PATH_TOLERANCE_M", "TRACKING_TOLERANCE_RAD", "CARRY_TILT_MAX_DEG"]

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
    gripper = leaf.state.frame_pose(PR2_GRIPPER_FRAMES[arm])
    seen = leaf.world.perceive(name)
    leaf.memory.grasps[arm] = HeldThing(name, gripper.actInv(looked_at(leaf.world, name)),
                                        None if seen is None else seen.half.copy())


class ResolverLeaf(Leaf):
    """A leaf that decides (fills in what a description leaves open): subclasses implement
    :meth:`resolve`, which writes its outputs or raises NodeFailure. It thinks over ticks
    (cutpour.planning.thinking): RUNNING while it does, then SUCCESS or FAILURE."""

    def resolve(self) -> None:
        raise NotImplementedError

    def initialise(self) -> None:
        self.think(self.resolve)

    def update(self) -> Status:
        thinking = self.thought()
        if thinking is None:
            self.feedback_message = "thinking"
            return Status.RUNNING
        try:
            thinking.outcome()
        except (NodeFailure, MissingInput) as failure:
            self.feedback_message = str(failure)
            return Status.FAILURE
        return Status.SUCCESS


class MotionLeaf(ArmSegments):
    """Subclasses implement :meth:`segments`. Every trajectory is checked for collisions
    before it runs (see :mod:`cutpour.planning.scene` for what it may touch); the IK of
    :meth:`move_to` and :meth:`line_to` keeps away from obstacles, and a joint move that would
    collide goes along the straight line or over the top instead."""

    def segments(self) -> list[Segment]:
        raise NotImplementedError

    # -- lifecycle ------------------------------------------------------------------------

    def initialise(self) -> None:
        self.failure = ""
        self.done = "done"  # what the leaf says when it succeeds (a segment's plan may say more)
        self.motion_key = self.name
        self._checks: dict[int, tuple[JointTrajectory, Any, Guard, str]] = {}
        self._held = self._grasped()
        self.commanded: _Command | None = None
        self.trace_data: dict[str, Any] | None = None  # what the trace keeps of it: the ways its motions went
        self.queue: list[Segment] | None = None  # its segments, once thought out
        if self.THINKS_WITHIN_A_TICK:  # made now, from the world as it is (a tilt weighs its source from here)
            self._take_segments(self.segments)
        else:
            self.think(self.segments)  # making them may plan already (a grasp the arm reaches)
        self.running: Segment | None = None
        self.planning: Segment | None = None  # the segment its planner thinks about

    def update(self) -> Status:
        if self.queue is None:
            thinking = self.thought()
            if thinking is None:
                self.feedback_message = "thinking"
                return Status.RUNNING
            self._take_segments(thinking.outcome)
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
        while True:
            if self.planning is None:
                if not self.queue:
                    break
                segment = self.planning = self.queue.pop(0)
                # planned from where the arm is as it begins to think: it stands still meanwhile
                self.think(lambda segment=segment, positions=world.joint_positions(): self._planned(segment, positions))
            thinking = self.thought()
            if thinking is None:
                self.feedback_message = f"thinking: {self.planning.what}"
                return Status.RUNNING
            segment, self.planning = self.planning, None
            try:
                trajectory, guard = thinking.outcome()
            except NodeFailure as failure:
                self.feedback_message = self.failure = str(failure)
                return Status.FAILURE
            if trajectory is not None and trajectory.duration > 0:
                # the motion under way, by whose rules each tick's clearance is measured (cutpour.running.clearance)
                self.context.motion = MotionUnderWay(guard, self.name)
                world.execute(self.motion_key, trajectory)
                self.commanded = _Command(trajectory, world.time)
                self.running = segment
                self.feedback_message = segment.what
                return Status.RUNNING
            if not self._finish(segment):
                return Status.FAILURE
        self.feedback_message = self.done
        return Status.SUCCESS

    def _take_segments(self, made: Any) -> None:
        """The queue from ``made()`` (the segments, or their thinking's answer); none, and the
        leaf's failure, when they cannot be made."""
        try:
            self.queue = made()
        except (NodeFailure, MissingInput) as failure:
            self.queue = []
            self.failure = str(failure)

    def _planned(self, segment: Segment, positions: np.ndarray) -> tuple[JointTrajectory | None, Guard | None]:
        """The segment's trajectory from ``positions``, checked and timed, and the rules it was
        checked by (None, None: nothing to move); NodeFailure when it cannot be planned."""
        trajectory = segment.plan(positions)
        if trajectory is None or trajectory.duration <= 0:
            return trajectory, None
        guard = self._verify(segment, trajectory)
        return self.gently(trajectory), guard

    def _verify(self, segment: Segment, trajectory: JointTrajectory) -> Guard:
        """Check a trajectory for collisions before it runs (unless its plan did already):
        NodeFailure naming the bodies and the depth; else the rules it was checked by."""
        tips = self.tipping(trajectory.positions)
        if tips is not None:
            raise NodeFailure(f"{segment.what}: {tips}")
        checked = self._checks.pop(id(trajectory), None)
        if checked is not None and checked[0] is trajectory:
            _, check, guard, way = checked
            self._went(segment.what, way)
        else:
            moving = np.any(np.abs(trajectory.positions - trajectory.positions[0]) > 1e-12, axis=0)
            arms = [arm for arm in ("left", "right") if np.any(moving & self.arm_mask(arm))]
            guard = self.guard(arms, segment.contacts)
            check = guard.check(trajectory.positions)
            if check.collision is not None:
                raise NodeFailure(f"{segment.what}: {check.collision.describe()}")
        return guard

    def _went(self, what: str, way: str) -> None:
        """Keep, for the trace, which way the arm planner found for the motion ``what``."""
        data = self.trace_data if self.trace_data is not None else {}
        data.setdefault("ways", []).append([what, way])
        self.trace_data = data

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
