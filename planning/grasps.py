"""How a gripper takes a thing: from above (a tool at its grip, fingers across the narrower
side, clear of the worktop, the first variant the arm reaches), or a container from the side
(:mod:`.pour_geometry`); its way in and its lift.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.kinematics import pose_from_xyz_rpy
from cutpour.kinematics.reproducible import matmul

from .poses import down_pose
from .pour_geometry import side_pickup
from .reach import gripper_reach
from .scene import GRASP_TIPS_INTO_M, clear_of_surface, surface_height, surface_under

if TYPE_CHECKING:
    from .state import PlanningState

__all__ = ["LIFT_M", "PLACE_HEIGHTS_M", "TIPPED_GAIN_M", "edge_frame", "top_grasp", "top_pickup", "width_across",
           "pregrasp_height", "edge_pose", "pickup_poses"]

#: The pregrasp and lift height (m).
LIFT_M = 0.15
#: How high over its place a held object is brought first (m), by reach.
PLACE_HEIGHTS_M = (LIFT_M, 0.08, 0.04)


def edge_frame(arm: str) -> str:
    return f"{arm}_held_tool_edge"


def top_grasp(thing: Any, pose: pin.SE3) -> pin.SE3:
    """The gripper pose that takes ``thing`` (at ``pose``) from above: at a tool's grip (else
    its centre), fingers closing across its narrower horizontal side."""
    tool = thing.knowledge.tool
    point = pose * (np.array(tool.grip.xyz) if tool is not None else np.zeros(3))
    narrow = 0 if thing.half[0] <= thing.half[1] else 1
    return down_pose(point, pose.rotation[:, narrow])


#: How far short of a top grasp an arm may be for a tipped one to be tried (m): tipping the
#: gripper 35 degrees moves its wrist about 0.10 m (0.18 m of gripper), so no further.
TIPPED_GAIN_M = 0.12


def _reachable_top_grasp(state: PlanningState, arm: str, thing: Any, grasp: pin.SE3,
                         adjust: Any = lambda pose: pose) -> pin.SE3:
    """``grasp``, or the first of its variants whose grasp, way in and lift the arm reaches: turned
    half a turn about the vertical (the fingers close across the object either way: a knife
    that fell may lie the other way round), tipped by 20 or 35 degrees about the closing axis
    (reaching a little further)."""
    rise = pregrasp_height(thing)
    for flip in (0.0, math.pi):
        for tip in (0.0, math.radians(20), -math.radians(20), math.radians(35), -math.radians(35)):
            turn = matmul(pin.rpy.rpyToMatrix(flip, 0.0, 0.0), pin.rpy.rpyToMatrix(0.0, tip, 0.0))
            candidate = adjust(pin.SE3(matmul(grasp.rotation, turn), grasp.translation))
            way_in = pin.SE3(candidate.rotation, candidate.translation - rise * candidate.rotation[:, 0])
            lifted = pin.SE3(candidate.rotation, candidate.translation + [0.0, 0.0, LIFT_M])
            results = []
            for pose in (candidate, way_in, lifted):
                results.append(gripper_reach(state, arm, pose))
                if not results[-1].success:
                    break
            if all(r.success for r in results):
                return candidate
            if flip == 0.0 and tip == 0.0 and results[-1].position_error_m > TIPPED_GAIN_M:
                return adjust(grasp)  # too far for any variant
    return adjust(grasp)


def top_pickup(state: PlanningState, arm: str, thing: Any, pose: pin.SE3, reach: bool = True) -> pin.SE3:
    """The grasp ``pick_up`` takes a thing from above with (the resolver checks the same one):
    the closed fingers no deeper than allowed into the worktop; a tool's no lower than its own
    bottom, which goes down to the board when it cuts; ``reach``: a variant the arm reaches
    from where the robot stands."""
    floor_z, into = surface_height(state, surface_under(state, pose)), GRASP_TIPS_INTO_M
    if thing.knowledge.tool is not None:
        floor_z, into = pose.translation[2] - float(matmul(np.abs(pose.rotation[2]), thing.half)), 0.0

    def clear(candidate: pin.SE3) -> pin.SE3:
        return clear_of_surface(state, arm, candidate, width_across(thing, pose, candidate), floor_z, into)

    return _reachable_top_grasp(state, arm, thing, top_grasp(thing, pose), clear) if reach else \
        clear(top_grasp(thing, pose))


def width_across(thing: Any, pose: pin.SE3, grasp: pin.SE3) -> float:
    """The object's extent between the fingers of ``grasp`` (along its closing axis, m)."""
    axes = matmul(pose.rotation.T, grasp.rotation[:, 1])
    return float(matmul(np.abs(axes), 2 * np.asarray(thing.half)))


def pregrasp_height(thing: Any) -> float:
    return thing.knowledge.tool.pregrasp_height if thing.knowledge.tool else LIFT_M


def edge_pose(tool: Any) -> pin.SE3:
    """The knife's edge in its own frame (its knowledge's ``tool.edge``)."""
    edge = tool.knowledge.tool.edge
    return pose_from_xyz_rpy(edge.xyz, edge.rpy_deg)


def pickup_poses(state: PlanningState, arm: str, thing: Any, pose: pin.SE3, pour_direction: np.ndarray | None = None
                 ) -> tuple[pin.SE3, pin.SE3, pin.SE3]:
    """The gripper poses ``pick_up`` takes ``thing`` (at ``pose``) with: its way in, the grasp,
    lifted. A container from the side (away from a pour's target, ``pour_direction``), anything
    else from above (a tool at its grip), each the variant ``arm`` reaches from where the robot
    stands when there is one."""
    if thing.knowledge.shape.container is not None:
        return side_pickup(state.senses, thing, pose, pour_direction,
                           lambda target: gripper_reach(state, arm, target).success)
    grasp = top_pickup(state, arm, thing, pose)
    point = grasp.translation
    above = pin.SE3(grasp.rotation, point - pregrasp_height(thing) * grasp.rotation[:, 0])  # back along x
    return above, grasp, pin.SE3(grasp.rotation, point + [0, 0, LIFT_M])
