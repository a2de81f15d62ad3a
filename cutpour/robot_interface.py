"""What the nodes may know of the world and do in it: the robot's senses and its actuators,
nothing else; the seam between the tree and the simulation.

The nodes plan with their own kinematic model and their own memory (where they grasped what);
through this interface they *sense* (the clock, where the base stands, joint states read back
from the arm, detection of objects, what each gripper holds, the weight its wrist feels, the
beads a camera sees in a container) and *act* (execute a joint trajectory, stop it, close and
open a gripper). The world's own record of what happened (every cut, every bead moved from one
container to another), from which the report measures the outcome, is not reachable from
here: a node cannot mark its own work.

This module is the declaration, a :class:`typing.Protocol`: ``cutpour.world.interface``
implements it on the PyBullet world, and nodes/ import only this (a test refuses any import
of ``cutpour.world`` from nodes/ or kinematics/).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np
import pinocchio as pin

from cutpour.files.knowledge import ObjectKnowledge

if TYPE_CHECKING:
    from cutpour.kinematics import JointTrajectory

__all__ = ["RobotInterface", "Seen", "GRAVITY_M_S2", "WRIST_FORCE_RESOLUTION_N"]

#: Standard gravity (m/s^2): the world's, and what turns a weight the wrist feels into a mass.
GRAVITY_M_S2 = 9.81
#: What the wrist's force sensor resolves (N): its readings are multiples of it (a small
#: six-axis sensor's, ATI Nano17: 1/320 N, about a sixth of a 2 g bead's weight), so a reading
#: is off by up to half of it even without noise.
WRIST_FORCE_RESOLUTION_N = 1.0 / 320.0


@dataclass(frozen=True)
class Seen:
    """An object as perception reports it: its name, its class (and so its knowledge) and the
    half extents of its bounding box (a slice is smaller than the loaf it was cut from)."""

    name: str
    knowledge: ObjectKnowledge
    half: np.ndarray

    @property
    def type(self) -> str:
        return self.knowledge.type


@runtime_checkable
class RobotInterface(Protocol):
    """The robot's view of a world: what it senses, what it does."""

    # -- sensing ----------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated seconds since the start (the robot's clock)."""

    @property
    def base(self) -> pin.SE3:
        """Where the robot's base_footprint stands in the world (its localisation)."""

    def joint_positions(self) -> np.ndarray:
        """The joint states read back from the robot, in the kinematic model's joint order."""

    def visible(self) -> list[str]:
        """The objects detection finds in the scene."""

    def perceive(self, name: str) -> Seen | None:
        """What detection knows of object ``name`` (None when it is not in the scene)."""

    def detect(self, name: str) -> pin.SE3:
        """Object ``name``'s pose as detection sees it (noisy when a fault says so)."""

    def holding(self, arm: str) -> str | None:
        """What the ``arm``'s gripper holds (its fingers closed on something)."""

    def gripper_opening(self, arm: str) -> float:
        """How far the ``arm``'s gripper is open (m): its finger joints, read back."""

    def wrist_force(self, arm: str) -> float:
        """What the ``arm``'s wrist force sensor reads (N): the weight of what it holds, contents
        included, in multiples of WRIST_FORCE_RESOLUTION_N (noisy when a fault says so)."""

    def beads_seen(self, container: str) -> int:
        """How many beads a camera looking into ``container`` sees inside it."""

    # -- acting -----------------------------------------------------------------------------

    def execute(self, key: str, trajectory: "JointTrajectory") -> None:
        """Command the joints along ``trajectory`` from now (``key`` names the motion)."""

    def drive(self, key: str, path: Any) -> None:
        """Drive the base along ``path`` (a :class:`~cutpour.kinematics.base_motion.BasePath`)
        from now (``key`` names the motion, as for :meth:`execute`)."""

    def stop(self, key: str) -> None:
        """Stop motion ``key`` where it is."""

    def moving(self, key: str | None = None) -> bool:
        """Whether the controller is still executing motion ``key`` (any motion: None)."""

    def grasp(self, arm: str) -> str | None:
        """Close the ``arm``'s gripper: the object between its fingers is held (its name), or
        nothing is (None, and the gripper opens again)."""

    def release(self, arm: str) -> str | None:
        """Open the ``arm``'s gripper; what it held stays where it is (its name, or None)."""
