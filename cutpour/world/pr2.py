"""Loading the PR2 into PyBullet, and reading and setting its joints by name."""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Collection, Mapping, Sequence
from xml.etree import ElementTree
from pathlib import Path

import numpy as np
import pybullet

from cutpour.kinematics.robot import pr2_urdf_path

from .quiet import quiet_c_output

__all__ = ["PR2Body", "connect", "load_pr2"]

_PACKAGE_PREFIX = "package://example-robot-data/robots/"


def connect(gui: bool = False) -> int:
    """A new PyBullet physics client (DIRECT, headless, unless ``gui``)."""
    return pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)


def _resolved_urdf(movable: Collection[str] | None = None) -> Path:
    """The PR2 URDF with its ``package://`` mesh paths made absolute (PyBullet cannot resolve
    them), and every joint not in ``movable`` (when given) made fixed.

    Written once per content to the temp folder and reused.
    """
    source = pr2_urdf_path()
    robots = source.parents[2]
    text = source.read_text().replace(_PACKAGE_PREFIX, str(robots) + "/")
    if movable is not None:
        root = ElementTree.fromstring(text)
        for joint in root.iter("joint"):
            if joint.get("type") != "fixed" and joint.get("name") not in movable:
                joint.set("type", "fixed")
        text = ElementTree.tostring(root, encoding="unicode")
    digest = hashlib.sha1(text.encode()).hexdigest()[:12]
    target = Path(tempfile.gettempdir()) / f"cutpour-pr2-{digest}.urdf"
    if not target.exists():
        tmp = target.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        tmp.replace(target)
    return target


class PR2Body:
    """A PR2 in a PyBullet client: joints and links by their URDF names."""

    def __init__(self, client: int, body: int):
        self.client = client
        self.body = body
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {}
        for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
            info = pybullet.getJointInfo(body, i, physicsClientId=client)
            self.joint_index[info[1].decode()] = i
            self.link_index[info[12].decode()] = i

    def set_joint_positions(self, names: Sequence[str], positions: np.ndarray) -> None:
        """Teleport joints (no dynamics): the kinematic robot of the world, or a kinematics check."""
        indices = [self.joint_index[n] for n in names]
        values = [[float(v)] for v in positions]
        pybullet.resetJointStatesMultiDof(self.body, indices, values, physicsClientId=self.client)

    def disable_collisions(self) -> None:
        """Take the robot out of collision detection (the world's robot is kinematic)."""
        for link in [-1, *self.link_index.values()]:
            pybullet.setCollisionFilterGroupMask(self.body, link, 0, 0, physicsClientId=self.client)

    def joint_positions(self, names: Sequence[str]) -> np.ndarray:
        indices = [self.joint_index[n] for n in names]
        states = pybullet.getJointStates(self.body, indices, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def link_pose(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of the URDF frame of ``link``."""
        state = pybullet.getLinkState(
            self.body, self.link_index[link], computeForwardKinematics=True, physicsClientId=self.client
        )
        rotation = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        return np.array(state[4]), rotation


def load_pr2(
    client: int,
    base_xyz: Sequence[float] = (0.0, 0.0, 0.0),
    base_yaw: float = 0.0,
    joints: Mapping[str, float] | None = None,
    movable: Collection[str] | None = None,
    merge_fixed: bool = False,
) -> PR2Body:
    """The PR2 of example-robot-data, its base fixed at ``base_xyz`` turned by ``base_yaw`` rad.

    ``joints`` sets initial joint positions; ``movable`` (default: all) names the joints that
    stay movable, the others become fixed at 0, as in a reduced kinematic model.
    ``merge_fixed`` merges links joined by fixed joints (a third of the links: faster physics,
    but frames such as ``r_gripper_tool_frame`` are then no PyBullet links).
    """
    orientation = pybullet.getQuaternionFromEuler((0.0, 0.0, base_yaw))
    with quiet_c_output():  # Bullet warns about the URDF's camera links' inertia
        body = pybullet.loadURDF(
            str(_resolved_urdf(movable)), list(base_xyz), orientation, useFixedBase=True,
            flags=pybullet.URDF_USE_INERTIA_FROM_FILE | (pybullet.URDF_MERGE_FIXED_LINKS if merge_fixed else 0),
            physicsClientId=client,
        )
    robot = PR2Body(client, body)
    if joints:
        robot.set_joint_positions(list(joints), np.array(list(joints.values())))
    return robot
