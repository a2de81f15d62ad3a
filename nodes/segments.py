"""A motion's segments, and the leaf side of the arm planner that plans them.

A segment is one part of a motion, planned when the one before it has finished (so it starts
from where the arm really is). :class:`ArmSegments` makes the common ones (a move to a pose, a
straight line, a line or else a move, a reach for a pose from which the next motion exists),
each asking :class:`~cutpour.planning.arm.ArmPlanner` on the robot's state when it starts;
:class:`~.motion.MotionLeaf` runs them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, FrameTask, JointTrajectory
from cutpour.planning.arm import SPEED, ArmPlanner, Carrying, Move, Reach
from cutpour.planning.failure import NodeFailure
from cutpour.planning.scene import Contacts, Guard

from .base import Leaf

__all__ = ["Segment", "ArmSegments", "first_that_plans"]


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

    def plans(self, positions: np.ndarray) -> bool:
        """Whether this segment can be planned from ``positions`` (a motion that must be able
        to go on to it ends where it can)."""
        try:
            self.plan(positions)
            return True
        except NodeFailure:
            return False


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


class ArmSegments(Leaf):
    """The segments a motion leaf is made of, planned by the arm planner (see the module)."""

    #: Whether this leaf's motions may tip a held container with contents (a pour's tilt).
    TIPS_CONTENTS: bool = False
    MOVES = True

    def contacts(self) -> Contacts | None:
        """Contacts every segment of this leaf may make (a blade in its food): none by default."""
        return None

    def carrying(self) -> Carrying:
        """What this leaf's motions may not do with a held container that has contents in it
        (nothing, for a pour's: see :class:`~cutpour.planning.arm.Carrying`)."""
        return Carrying(self.state, pours=self.TIPS_CONTENTS)

    def planner(self) -> ArmPlanner:
        """The arm planner, on the robot as it senses itself now, with this leaf's contacts and
        its rule for what the grippers carry."""
        carrying = self.carrying()
        return ArmPlanner(carrying.state, carrying, self.contacts(), self._checks)

    def tipping(self, positions: np.ndarray) -> str | None:
        """Why a trajectory must not run: it tips a held container with contents in it; None
        when it does not, or when this leaf pours."""
        return self.carrying().tipping(positions)

    def gently(self, trajectory: JointTrajectory) -> JointTrajectory:
        """``trajectory`` timed so that no held container with contents in it moves faster than
        a cup is carried; a pour's tilt and tilt-back set their own pace."""
        return self.carrying().gently(trajectory)

    # -- helpers for subclasses: segments the arm planner plans when they start ---------------

    def arm_mask(self, arm: str) -> np.ndarray:
        return self.robot.joint_mask(PR2_ARM_JOINTS[arm])

    def to_base(self, pose_world: pin.SE3) -> pin.SE3:
        return self.world.base.actInv(pose_world)

    def frame_pose(self, frame: str) -> pin.SE3:
        return self.state.frame_pose(frame)

    def guard(self, arms: str | list[str], contacts: Contacts | None = None) -> Guard:
        """The collision rules of a motion of ``arms`` now, with the leaf's and ``contacts``'s
        allowed contacts."""
        return self.planner().guard(arms, contacts)

    def clear_solution(self, arm: str, task: FrameTask, seed: np.ndarray, guard: Guard, avoid: bool = True) -> Any:
        """See :meth:`ArmPlanner.clear_solution`."""
        return self.planner().clear_solution(arm, task, seed, guard, avoid)

    def path_to(self, arm: str, frame: str, goal_world: pin.SE3, positions: np.ndarray, goal: np.ndarray,
                guard: Guard, what: str, velocity_scale: float, sideways: bool = True) -> JointTrajectory:
        """A collision-free motion of ``arm`` from ``positions`` to ``goal`` (where ``frame`` is
        at ``goal_world``): see :meth:`ArmPlanner.path_to`."""
        return self.planner().path_to(Move(arm, frame, goal_world, positions, goal, guard, what, velocity_scale),
                                      sideways)

    def _checked(self, trajectory: JointTrajectory, check: Any, guard: Guard, way: str) -> JointTrajectory:
        """Remember the check of a trajectory this leaf planned going ``way`` (so it is not
        checked twice, and its trace says how it went)."""
        return self.planner().checked(trajectory, check, guard, way)

    def move_to(self, arm: str, frame: str, goal_world: pin.SE3, what: str, velocity_scale: float | None = None,
                contacts: Contacts | None = None) -> Segment:
        """A move of ``arm`` to where ``frame`` is at ``goal_world``: to an IK solution clear
        of obstacles, straight in joint space when that is free (see :meth:`ArmPlanner.path_to`)."""

        def plan(positions: np.ndarray) -> JointTrajectory:
            return self.planner().move(arm, frame, goal_world, positions, what,
                                       velocity_scale or SPEED["velocity_scale"], contacts)

        return Segment(what, plan, contacts=contacts, target=(frame, goal_world))

    def line_to(self, arm: str, frame: str, goal_world: pin.SE3, what: str, contacts: Contacts | None = None,
                **options: Any) -> Segment:
        """A straight line of ``frame`` to ``goal_world``, only ``arm`` moving, the rest of the
        arm kept off obstacles."""

        def plan(positions: np.ndarray) -> JointTrajectory:
            return self.planner().line(arm, frame, goal_world, positions, what, contacts, **options)

        return Segment(what, plan, contacts=contacts)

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
        the straight ``line`` when ``try_line()`` and it qualifies, else the arm planner's
        reach for ``move``'s target (:meth:`ArmPlanner.reach`)."""
        frame, goal = move.target

        def plan(positions: np.ndarray) -> JointTrajectory:
            if try_line():
                try:
                    trajectory = line.plan(positions)
                    if then_possible(trajectory.final):
                        return trajectory
                except NodeFailure:
                    pass
            return self.planner().reach(Reach(arm, frame, goal, move.what, then_possible, failure, seed, velocity_scale,
                                              move.contacts, tuple(starts)), positions)

        return plan

    def move_above(self, arm: str, frame: str, above: pin.SE3, then: Segment, what: str, seed: int = 0,
                   starts: list[np.ndarray] = ()) -> Segment:
        """A move of ``arm`` to where ``frame`` is at ``above``, in an arm configuration from
        which the motion ``then`` (a grasp's straight way in) can be planned: near the end of
        the arm's reach, not every configuration over it can go straight down. ``starts``: the
        arm's joints to solve from first (a configuration a resolver found can go on)."""
        move = self.move_to(arm, frame, above, what)
        plan = self.reach_for(arm, move, move, then.plans, f"{what}: no arm configuration there can go on to "
                              f"{then.what}", seed=seed, velocity_scale=SPEED["velocity_scale"], try_line=lambda: False,
                              starts=starts)
        return Segment(what, plan, target=move.target)

    def gripper(self, arm: str) -> str:
        return PR2_GRIPPER_FRAMES[arm]
