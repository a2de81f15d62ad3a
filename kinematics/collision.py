"""The robot's collision geometry and the obstacles around it, for clearance queries.

Pinocchio's GeometryModel with coal: the PR2 URDF's collision meshes on the reduced model's
joints, self-collision pairs as the SRDF that example-robot-data ships leaves them (its
disabled pairs removed), and obstacles as boxes fixed in the robot's base frame (a counter, a
wall). :meth:`CollisionModel.clearance` is the least distance between a robot link and an
obstacle (negative: how deep inside) at some joint positions. Everything is in the URDF root
frame (base_footprint), as the rest of ``kinematics`` is.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .robot import RobotModel, pr2_urdf_path

__all__ = ["CollisionModel", "Clearance", "pr2_srdf_path"]


def pr2_srdf_path() -> Path:
    """The PR2's SRDF from example-robot-data (its self-collision pairs to leave out)."""
    return pr2_urdf_path().parents[1] / "srdf" / "pr2.srdf"


@dataclass(frozen=True)
class Clearance:
    """The least distance found (m; negative: the depth inside), and between what."""

    distance_m: float
    link: str
    obstacle: str


class CollisionModel:
    """The collision geometry of a :class:`RobotModel` and the obstacles added to it."""

    def __init__(self, robot: RobotModel, self_collisions: bool = False):
        self.robot = robot
        package_dir = str(pr2_urdf_path().parents[4])  # package://example-robot-data/... resolves below it
        self.geometry = pin.buildGeomFromUrdf(robot.model, str(robot.urdf_path), pin.GeometryType.COLLISION,
                                              package_dirs=[package_dir])
        self.links = self.geometry.ngeoms  # the first ``links`` geometry objects are the robot's
        if self_collisions:
            self.geometry.addAllCollisionPairs()
            pin.removeCollisionPairs(robot.model, self.geometry, str(pr2_srdf_path()))
        self.obstacles: list[str] = []
        self._data: pin.GeometryData | None = None
        self._model_data = robot.model.createData()

    def add_box(self, name: str, pose_in_base: pin.SE3, half_extents: np.ndarray) -> None:
        """A fixed box obstacle (a counter, a wall) at ``pose_in_base``, every robot link
        paired with it."""
        import coal

        shape = coal.Box(*(2 * np.asarray(half_extents, dtype=float)))
        index = self.geometry.addGeometryObject(pin.GeometryObject(name, 0, pose_in_base, shape))
        for link in range(self.links):
            self.geometry.addCollisionPair(pin.CollisionPair(link, index))
        self.obstacles.append(name)
        self._data = None

    def clearance(self, positions: np.ndarray) -> Clearance:
        """The least distance between a robot link and an obstacle at ``positions`` (joint
        positions of the robot model)."""
        if self._data is None:
            self._data = pin.GeometryData(self.geometry)
        q = self.robot.to_q(self.robot.check_positions(positions))
        pin.computeDistances(self.robot.model, self._model_data, self.geometry, self._data, q)
        distances = [result.min_distance for result in self._data.distanceResults]
        if not distances:
            return Clearance(float("inf"), "", "")
        k = int(np.argmin(distances))
        pair = self.geometry.collisionPairs[k]
        return Clearance(float(distances[k]), self.geometry.geometryObjects[pair.first].name,
                         self.geometry.geometryObjects[pair.second].name)
