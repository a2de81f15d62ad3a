"""How far an arm can reach: a bound that turns down a gripper pose no joint positions put it
at, before any IK is tried.

An arm is a chain of rigid links: whatever its joints, the origin of the joint that carries
the gripper frame is no further from the origin of the arm's first joint than the lengths of
the links between them added up (each joint's offset from the one before it). On the PR2 the
first joint is the shoulder's pan, the chain goes 0.1 m out to the lift, 0.4 m to the elbow,
0.321 m to the wrist, whose flex and roll axes cross, and the gripper's tool frame sits 0.18 m
beyond the wrist: a tool pose is out of reach when the wrist it needs is more than 0.821 m
from the shoulder. The bound needs no joint limits and holds in every configuration; it
spares the IK the poses a resolver tries from places too far away (most of its failed
reaches: an IK that cannot succeed runs all its iterations).
"""

from __future__ import annotations

import weakref

import numpy as np
import pinocchio as pin

from .reproducible import norm
from .robot import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, RobotModel

__all__ = ["ArmReach", "arm_reach", "REACH_SLACK_M"]

#: How much further than the chain's length a wrist must be for a pose to be out of reach (m):
#: an IK success may leave the tool 0.1 mm and 1 mrad off its target, which moves the wrist it
#: needs by less than half a millimetre.
REACH_SLACK_M = 0.001


class ArmReach:
    """The reach bound of one arm of ``robot``: its first joint, the joint that carries its
    gripper frame and the chain's length between them."""

    def __init__(self, robot: RobotModel, arm: str):
        model = robot.model
        self._robot = weakref.ref(robot)  # what arm_reach keeps must not keep the robot alive
        self.shoulder = PR2_ARM_JOINTS[arm][0]  # a joint's name is also its frame's
        first = model.getJointId(self.shoulder)
        frame = model.frames[robot.frame_id(PR2_GRIPPER_FRAMES[arm])]
        self.in_carrier = frame.placement.copy()
        chain = [j for j in model.supports[frame.parentJoint] if j > first]
        if any(model.joints[j].shortname().startswith("JointModelP") for j in chain):
            raise ValueError(f"the {arm} arm's chain has a prismatic joint: its length is not fixed")
        self.length_m = float(sum(norm(model.jointPlacements[j].translation) for j in chain))

    def beyond(self, positions: np.ndarray, target: pin.SE3) -> float:
        """How much further than the arm reaches (m) the gripper frame at ``target`` (in the
        robot's base frame) needs its carrying joint to be from the arm's first joint, the
        robot's joints at ``positions`` (those before the arm, the torso, place the shoulder);
        zero or less when the bound does not rule the pose out."""
        shoulder = self._robot().frame_pose(positions, self.shoulder).translation
        wrist = (target * self.in_carrier.inverse()).translation
        return float(norm(wrist - shoulder)) - self.length_m


#: Each robot's bounds by arm, for as long as the robot is in use: a sweep's worker builds a
#: robot model for every case it runs.
_BOUNDS: "weakref.WeakKeyDictionary[RobotModel, dict[str, ArmReach]]" = weakref.WeakKeyDictionary()


def arm_reach(robot: RobotModel, arm: str) -> ArmReach:
    """The reach bound of ``robot``'s ``arm``, made once for that robot."""
    bounds = _BOUNDS.setdefault(robot, {})
    if arm not in bounds:
        bounds[arm] = ArmReach(robot, arm)
    return bounds[arm]
