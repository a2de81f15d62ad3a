"""The robot's kinematic model: the PR2 URDF in Pinocchio, reduced to the joints a task moves.

Everything public speaks *joint positions*: one number per degree of freedom (radians, or
metres for the torso), in the order of :attr:`RobotModel.joint_names`. Pinocchio's own
configuration vector ``q`` differs for continuous joints (forearm and wrist roll are stored
as cos/sin pairs, so ``nq > nv``); :meth:`RobotModel.to_q` and :meth:`RobotModel.to_positions`
convert, and continuous joints come back unwrapped next to a reference so a trajectory never
jumps by 2*pi. Poses are ``pinocchio.SE3`` in the URDF root frame (``base_footprint``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio as pin

from .exceptions import ShapeError, UnknownNameError
from .reproducible import arctan2

__all__ = [
    "RobotModel",
    "pr2_urdf_path",
    "PR2_TORSO",
    "PR2_ARM_JOINTS",
    "PR2_TASK_JOINTS",
    "PR2_GRIPPER_FRAMES",
    "PR2_WRIST_FRAMES",
    "PR2_PARK",
    "PR2_GRIPPER_OPENING_M",
    "PR2_FINGER_JOINTS",
    "PR2_FINGER_OPEN_RAD",
    "PR2_FINGER_OPEN_M",
    "pr2_finger_angle",
]

PR2_TORSO = "torso_lift_joint"
_ARM = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "upper_arm_roll_joint",
    "elbow_flex_joint",
    "forearm_roll_joint",
    "wrist_flex_joint",
    "wrist_roll_joint",
)
#: The seven joints of each arm, shoulder to wrist.
PR2_ARM_JOINTS: dict[str, tuple[str, ...]] = {
    "left": tuple("l_" + j for j in _ARM),
    "right": tuple("r_" + j for j in _ARM),
}
#: The joints a task may move: torso lift and both 7-DoF arms.
PR2_TASK_JOINTS: tuple[str, ...] = (PR2_TORSO, *PR2_ARM_JOINTS["left"], *PR2_ARM_JOINTS["right"])
#: The frame between the fingertips of each gripper (where a grasped object sits).
PR2_GRIPPER_FRAMES = {"left": "l_gripper_tool_frame", "right": "r_gripper_tool_frame"}
#: The thesis' park posture of each arm (pan, lift, roll, elbow, forearm roll, wrist flex, wrist roll).
PR2_PARK: dict[str, tuple[float, ...]] = {
    "right": (-1.712, -0.256, -1.463, -2.12, 1.766, -0.07, 0.051),
    "left": (1.712, -0.264, 1.38, -2.12, 16.996 + math.pi - 6 * math.pi, -0.073, 0.0),
}
#: How far the gripper opens for food and household objects (the thesis' 10 cm), m.
PR2_GRIPPER_OPENING_M = 0.10
#: The finger joints of each gripper, all at one angle (the URDF's mimic joints, as the world
#: and a replay set them).
PR2_FINGER_JOINTS = {arm: tuple(f"{arm[0]}_gripper_{side}_finger{tip}_joint" for side in ("l", "r") for tip in ("", "_tip"))
                     for arm in ("right", "left")}
#: The finger angle (rad) of a fully opened gripper, and the opening it gives (m).
PR2_FINGER_OPEN_RAD, PR2_FINGER_OPEN_M = 0.548, 0.09


def pr2_finger_angle(opening_m: float) -> float:
    """The finger joints' angle for a gripper opened ``opening_m`` (m)."""
    return PR2_FINGER_OPEN_RAD * max(0.0, min(opening_m, PR2_FINGER_OPEN_M)) / PR2_FINGER_OPEN_M


#: The last link of each arm (the frame of the TRAC-IK benchmark).
PR2_WRIST_FRAMES = {"left": "l_wrist_roll_link", "right": "r_wrist_roll_link"}


@lru_cache(maxsize=1)
def pr2_urdf_path() -> Path:
    """The PR2 URDF shipped by example-robot-data (the same file PyBullet loads)."""
    import example_robot_data

    relative = Path("pr2_description") / "urdf" / "pr2.urdf"
    candidates = []
    try:
        candidates.append(Path(example_robot_data.getModelPath(str(relative))) / relative)
    except (OSError, IOError, AttributeError):
        pass
    package = Path(example_robot_data.__file__).resolve()
    # cmeel layout: <prefix>/lib/pythonX.Y/site-packages/example_robot_data/__init__.py
    candidates.append(package.parents[4] / "share" / "example-robot-data" / "robots" / relative)
    for path in candidates:
        if path.is_file():
            return path.resolve()
    raise FileNotFoundError(f"PR2 URDF not found in example-robot-data (looked in {candidates})")


class RobotModel:
    """A Pinocchio model of a robot reduced to ``joints``; every other joint is locked.

    Build the PR2 with :meth:`pr2`. The object owns one ``pinocchio.Data``: it is not
    thread-safe, make one model per thread.
    """

    def __init__(
        self,
        urdf_path: str | Path,
        joints: Sequence[str],
        locked: Mapping[str, float] | None = None,
    ):
        full = pin.buildModelFromUrdf(str(urdf_path))
        known = [full.names[i] for i in range(1, full.njoints)]
        for name in list(joints) + list(locked or {}):
            if name not in known:
                raise UnknownNameError("joint", name, known)
        q_lock = pin.neutral(full)
        for name, value in (locked or {}).items():
            joint = full.joints[full.getJointId(name)]
            if joint.nq == 1:
                q_lock[joint.idx_q] = value
            else:
                q_lock[joint.idx_q : joint.idx_q + 2] = (math.cos(value), math.sin(value))
        to_lock = [full.getJointId(n) for n in known if n not in joints]
        self.urdf_path = Path(urdf_path)
        self.model: pin.Model = pin.buildReducedModel(full, to_lock, q_lock)
        self.data: pin.Data = self.model.createData()
        self._index_joints()

    @classmethod
    def pr2(
        cls,
        joints: Sequence[str] = PR2_TASK_JOINTS,
        locked: Mapping[str, float] | None = None,
    ) -> "RobotModel":
        """The PR2 of example-robot-data; by default torso and both arms, the rest locked at 0."""
        return cls(pr2_urdf_path(), joints, locked)

    # -- joints -------------------------------------------------------------------------

    def _index_joints(self) -> None:
        model = self.model
        names, single_v, single_q, cont_v, cont_q = [], [], [], [], []
        for jid in range(1, model.njoints):
            joint = model.joints[jid]
            if joint.nv != 1 or joint.nq not in (1, 2):
                raise ShapeError(f"joint {model.names[jid]}", "a 1-DoF joint", joint.shortname())
            names.append(model.names[jid])
            (single_v if joint.nq == 1 else cont_v).append(joint.idx_v)
            (single_q if joint.nq == 1 else cont_q).append(joint.idx_q)
        self.joint_names: tuple[str, ...] = tuple(names)
        self._single_v = np.array(single_v, dtype=int)
        self._single_q = np.array(single_q, dtype=int)
        self._cont_v = np.array(cont_v, dtype=int)
        self._cont_q = np.array(cont_q, dtype=int)
        nv = model.nv
        self.continuous = np.zeros(nv, dtype=bool)
        self.continuous[self._cont_v] = True
        self.lower = np.full(nv, -np.inf)
        self.upper = np.full(nv, np.inf)
        self.lower[self._single_v] = model.lowerPositionLimit[self._single_q]
        self.upper[self._single_v] = model.upperPositionLimit[self._single_q]
        self.velocity_limit = np.array(model.velocityLimit, dtype=float)
        self._frame_ids: dict[str, int] = {}
        self._n_urdf_frames = len(model.frames)
        #: the tool frames added (add_tool_frame), by name: their parent frame and offset
        self.tool_frames: dict[str, tuple[str, pin.SE3]] = {}
        self.identity = np.eye(nv)
        self.identity.flags.writeable = False

    @property
    def nq(self) -> int:
        """Size of Pinocchio's configuration vector (continuous joints count twice)."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Degrees of freedom: the size of a joint-position vector."""
        return self.model.nv

    def joint_index(self, name: str) -> int:
        """Index of joint ``name`` in a joint-position vector."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise UnknownNameError("joint", name, self.joint_names) from None

    def joint_mask(self, names: Iterable[str]) -> np.ndarray:
        """Boolean mask over the degrees of freedom that selects ``names``."""
        mask = np.zeros(self.nv, dtype=bool)
        for name in names:
            mask[self.joint_index(name)] = True
        return mask

    def nearest_turn(self, positions: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """``positions`` with each continuous joint on the turn nearest ``reference`` (the same
        pose): a move between the two then never spins one through a whole turn."""
        out = np.array(positions, dtype=float)
        wrap = self.continuous
        out[wrap] += 2 * math.pi * np.round((np.asarray(reference, dtype=float)[wrap] - out[wrap]) / (2 * math.pi))
        return out

    def parked(self, positions: np.ndarray, arms: Iterable[str] = ("left", "right")) -> np.ndarray:
        """``positions`` with ``arms`` in the thesis' park posture (:data:`PR2_PARK`); a
        continuous joint takes the turn nearest to where it is, never a spin."""
        goal = np.array(positions, dtype=float)
        for arm in arms:
            for name, value in zip(PR2_ARM_JOINTS[arm], PR2_PARK[arm]):
                index = self.joint_index(name)
                if self.continuous[index]:
                    value = value + 2 * math.pi * round((goal[index] - value) / (2 * math.pi))
                goal[index] = value
        return goal

    def neutral(self) -> np.ndarray:
        """Mid-limit positions (0 for continuous joints): the nominal IK seed."""
        bounded = ~self.continuous
        mid = np.zeros(self.nv)
        mid[bounded] = 0.5 * (self.lower[bounded] + self.upper[bounded])
        return mid

    def random_positions(self, rng: np.random.Generator) -> np.ndarray:
        """Uniform joint positions within the limits; continuous joints in [-pi, pi)."""
        low = np.where(self.continuous, -math.pi, self.lower)
        high = np.where(self.continuous, math.pi, self.upper)
        return rng.uniform(low, high)

    def within_limits(self, positions: np.ndarray, tol: float = 0.0) -> bool:
        """True when every joint is inside its position limits (to ``tol``)."""
        p = self.check_positions(positions)
        return bool(np.all(p >= self.lower - tol) and np.all(p <= self.upper + tol))

    def clip(self, positions: np.ndarray) -> np.ndarray:
        """``positions`` moved onto the nearest point inside the position limits."""
        return np.clip(self.check_positions(positions), self.lower, self.upper)

    def check_positions(self, positions: object, what: str = "joint positions") -> np.ndarray:
        """``positions`` as a float array of size nv, or a :class:`ShapeError`."""
        p = np.asarray(positions, dtype=float)
        if p.shape != (self.nv,) or not np.all(np.isfinite(p)):
            raise ShapeError(what, f"{self.nv} finite numbers ({', '.join(self.joint_names)})", p.tolist())
        return p

    # -- configuration vectors ----------------------------------------------------------

    def to_q(self, positions: np.ndarray) -> np.ndarray:
        """Pinocchio configuration (size nq) of joint positions (size nv)."""
        q = np.empty(self.model.nq)
        q[self._single_q] = positions[self._single_v]
        angles = positions[self._cont_v]
        q[self._cont_q] = np.cos(angles)
        q[self._cont_q + 1] = np.sin(angles)
        return q

    def to_positions(self, q: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
        """Joint positions of configuration ``q``; continuous joints unwrapped next to ``near``."""
        p = np.empty(self.model.nv)
        p[self._single_v] = q[self._single_q]
        angles = arctan2(q[self._cont_q + 1], q[self._cont_q])
        if near is not None:
            ref = near[self._cont_v]
            angles = angles + 2 * math.pi * np.round((ref - angles) / (2 * math.pi))
        p[self._cont_v] = angles
        return p

    # -- frames ---------------------------------------------------------------------------

    def frame_id(self, frame: str) -> int:
        """Pinocchio's index of ``frame``, with a "did you mean" when it does not exist."""
        fid = self._frame_ids.get(frame)
        if fid is None:
            if not self.model.existFrame(frame):
                raise UnknownNameError("frame", frame, [f.name for f in self.model.frames])
            fid = self._frame_ids[frame] = self.model.getFrameId(frame)
        return fid

    def has_frame(self, frame: str) -> bool:
        return self.model.existFrame(frame)

    def add_tool_frame(self, name: str, parent: str, offset: pin.SE3) -> None:
        """Add (or move) a frame rigidly attached to ``parent`` at ``offset`` (in parent's frame).

        Used for what a gripper holds: a knife's blade edge, a cup's lip. Replacing an
        existing tool frame is allowed; shadowing a URDF frame is not.
        """
        parent_id = self.frame_id(parent)
        parent_frame = self.model.frames[parent_id]
        placement = parent_frame.placement * offset
        if self.model.existFrame(name):
            fid = self.model.getFrameId(name)
            frame = self.model.frames[fid]
            if frame.type != pin.FrameType.OP_FRAME or fid < self._n_urdf_frames:
                raise ShapeError(f"tool frame {name!r}", "a name that is not a URDF frame", name)
            frame.parentJoint = parent_frame.parentJoint
            frame.parentFrame = parent_id
            frame.placement = placement
            self.model.frames[fid] = frame
        else:
            frame = pin.Frame(name, parent_frame.parentJoint, parent_id, placement, pin.FrameType.OP_FRAME)
            self.model.addFrame(frame, False)
        self.data = self.model.createData()
        self._frame_ids.pop(name, None)
        self.tool_frames[name] = (parent, offset.copy())

    def frame_pose(self, positions: np.ndarray, frame: str) -> pin.SE3:
        """Pose of ``frame`` in the root frame for joint ``positions``."""
        q = self.to_q(self.check_positions(positions))
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, self.frame_id(frame)).copy()

    def frame_jacobian(self, positions: np.ndarray, frame: str, world_aligned: bool = False) -> np.ndarray:
        """6 x nv Jacobian of ``frame`` (linear rows first).

        ``world_aligned=False``: the twist in the frame itself (pin.LOCAL); ``True``: at the
        frame's origin, axes of the root frame (pin.LOCAL_WORLD_ALIGNED).
        """
        q = self.to_q(self.check_positions(positions))
        reference = pin.LOCAL_WORLD_ALIGNED if world_aligned else pin.LOCAL
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacement(self.model, self.data, self.frame_id(frame))
        return pin.getFrameJacobian(self.model, self.data, self.frame_id(frame), reference).copy()

    def __repr__(self) -> str:
        return f"RobotModel({self.urdf_path.name}, {self.nv} joints: {', '.join(self.joint_names)})"
