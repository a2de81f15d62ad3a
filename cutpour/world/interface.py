"""The robot interface (:class:`cutpour.robot_interface.RobotInterface`, what the nodes may
sense and do) on the simulated world: each sense and each action, from or to the
:class:`~cutpour.world.scene.World`."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.robot_interface import RobotInterface, Seen

if TYPE_CHECKING:
    from cutpour.kinematics import JointTrajectory

    from .scene import World

__all__ = ["SimulatedRobot", "RobotInterface", "Seen"]


class SimulatedRobot(RobotInterface):
    """The robot's view of a :class:`~cutpour.world.scene.World`: what it senses, what it does."""

    def __init__(self, world: "World"):
        self._world = world

    # -- sensing ----------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated seconds since the start (the robot's clock)."""
        return self._world.time

    @property
    def base(self) -> pin.SE3:
        """Where the robot's base_footprint stands in the world (its localisation)."""
        return self._world.base

    def joint_positions(self) -> np.ndarray:
        """The joint states read back from the robot, in the kinematic model's joint order."""
        return self._world.positions.copy()

    def visible(self) -> list[str]:
        """The objects detection finds in the scene."""
        return list(self._world.objects)

    def perceive(self, name: str) -> Seen | None:
        """What detection knows of object ``name`` (None when it is not in the scene)."""
        thing = self._world.objects.get(name)
        return None if thing is None else Seen(thing.name, thing.knowledge, thing.half.copy())

    def detect(self, name: str) -> pin.SE3:
        """Object ``name``'s pose as detection sees it (noisy when a fault says so)."""
        return self._world.detect(name)

    def holding(self, arm: str) -> str | None:
        """What the ``arm``'s gripper holds (its fingers closed on something)."""
        return self._world.holding(arm)

    def gripper_opening(self, arm: str) -> float:
        """How far the ``arm``'s gripper is open (m): its finger joints, read back."""
        return self._world.openings[arm]

    def wrist_force(self, arm: str) -> float:
        """What the ``arm``'s wrist force sensor reads (N): the weight of what it holds, contents
        included (noisy when a fault says so)."""
        return self._world.wrist_force(arm)

    def beads_seen(self, container: str) -> int:
        """How many beads a camera looking into ``container`` sees inside it."""
        return self._world.beads_inside(container)

    # -- acting -----------------------------------------------------------------------------

    def execute(self, key: str, trajectory: "JointTrajectory") -> None:
        """Command the joints along ``trajectory`` from now (``key`` names the motion)."""
        self._world.execute(key, trajectory)

    def drive(self, key: str, path: Any) -> None:
        """Drive the base along ``path`` (a :class:`~cutpour.kinematics.base_motion.BasePath`)
        from now (``key`` names the motion, as for :meth:`execute`)."""
        self._world.drive(key, path)

    def stop(self, key: str) -> None:
        """Stop motion ``key`` where it is."""
        self._world.stop(key)

    def moving(self, key: str | None = None) -> bool:
        """Whether the controller is still executing motion ``key`` (any motion: None)."""
        return self._world.moving(key)

    def grasp(self, arm: str) -> str | None:
        """Close the ``arm``'s gripper: the object between its fingers is held (its name), or
        nothing is (None, and the gripper opens again)."""
        return self._world.grasp(arm)

    def release(self, arm: str) -> str | None:
        """Open the ``arm``'s gripper; what it held stays where it is (its name, or None)."""
        return self._world.release(arm)
