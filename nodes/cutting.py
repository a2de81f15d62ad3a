"""The leaves of cutting: detect, resolve_cut, pick_up, hold, approach, slice_down, slice_up,
retract, park_arms, place, release (thesis chapters 4-5, as atomic motions).

Poses come from object knowledge: a tool's grip and edge, a food's box (the thesis' slice-up
and slice-down poses, derived from the shape when the YAML has none). Every motion is
solved with cutpour.kinematics; every failure says what could not be done and why.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin
from py_trees.common import Status

from cutpour.kinematics.collision import SAFETY_MARGIN_M, TOUCH
from cutpour.kinematics.robot import PR2_GRIPPER_OPENING_M
from cutpour.kinematics import (
    PR2_ARM_JOINTS,
    PR2_GRIPPER_FRAMES,
    FrameTask,
    JointTrajectory,
    MotionError,
    cartesian_motion,
    concatenate,
    joint_motion,
    pose_from_xyz_rpy,
)
from cutpour.plans import PourPlan
from cutpour.registry import Param
from cutpour.kinematics.reproducible import dot, matmul, norm

from .base import Leaf
from .pouring import beside_target, side_pickup, tilt_approach_segments
from .collisions import (BLADE_ABOVE_SURFACE_M, GRASP_TIPS_INTO_M, SURFACE_TOUCH_M, Contacts, clear_of_surface,
                         closing_on, cutting, Rehearsal, putting_down, surface_height, surface_under)
from .rearranging import NEARER_SPOTS_TRIED, moved_to, spots_beside, spots_to_move_to, write_move
from .standing import (SHOULDER_REACH_M, from_shoulders, from_the_nearest, here_pose, stand_candidates, stand_value,
                       standing_at, within_reach)
from .motion import (PATH_TOLERANCE_M, SPEED, MotionLeaf, NodeFailure, ResolverLeaf, Segment, close_on, down_pose, frame_pose,
                     first_that_plans, gripper_reach, held_pose, level_unit, looked_at, reach_each, scene_object)

__all__ = [
    "Detect", "ResolveCut", "ResolvePickUp", "PickUp", "Hold", "Approach", "SliceDown", "SliceUp", "Retract", "ParkArms", "Place",
    "Release", "Holding", "CUTTING_LEAVES",
]

ARM = Param("arm", "str", doc="left or right", choices=("left", "right"))
OBJECT = Param("object", "object", doc="the name of an object in the scene")
SLICE = Param("slice", "dict", doc="one entry of the slice plan ({index, of, at: world xyz}), usually \"{slice}\"")
ABOVE_M = 0.03  # the blade's slice-up height above the food (m)
BOARD_M = 0.002  # the slice-down pose above the food's bottom (m), thesis: 2 mm
LIFT_M = 0.15  # pregrasp and lift height (m)
PLACE_HEIGHTS_M = (LIFT_M, 0.08, 0.04)  # how high over its place a held object is brought first (m), by reach
RETRACT_ASIDE_M = 0.10  # how far a retract that cannot go straight up goes aside as well (m)
SAW_STROKES = 6
SAW_AMPLITUDE_M = 0.025
#: How far a hold leans in over the food from straight down (deg), the first the arm reaches.
HOLD_LEANS_DEG = (30.0, 15.0, 0.0)
#: How far the PR2's finger links reach to either side of the plane they close in (m, their
#: collision hulls: 55 mm wide).
FINGER_HALF_WIDTH_M = 0.0275
SLICING_SPEED = 0.08  # the blade through the food (m/s)
#: From how many places (besides where the robot stands) per arm a food too far in for any
#: cut is tried to be moved nearer (at NEARER_SPOTS_TRIED spots).
FOOD_MOVER_PLACES_TRIED = 6
BLADE_STOPPED_M = 0.003  # the blade this far above its slice-down pose: the food stopped it (m)
#: Arm configurations tried besides the rehearsed one for a straight line down (the cut down
#: over a slice, the way in to a grasp, a put-down), and the seed they are drawn with
#: (reproducible).
CUT_DOWN_RESTARTS = 3
CUT_DOWN_SEED = 13


def blade_edge(leaf: Leaf, arm: str) -> pin.SE3 | None:
    """Where the edge of the knife ``arm`` holds is (the robot's record of its grasp and the
    joint states), or None when it holds no tool."""
    held = leaf.memory.grasps.get(arm)
    seen = leaf.world.perceive(held.name) if held is not None else None
    if seen is None or seen.knowledge.tool is None or leaf.world.holding(arm) != held.name:
        return None
    return held_pose(leaf, arm) * edge_pose(seen)


def slice_height(food: Any, pose_name: str) -> float:
    """See :meth:`_BladeLeaf.height`. Knowledge poses are written from the food's bottom (the
    thesis' convention), the world's frame is at the food's centre."""
    pose = food.knowledge.poses.get(pose_name)
    if pose is not None:
        return float(pose.xyz[2]) - food.half[2]
    return food.half[2] + ABOVE_M if pose_name == "slice_up" else -food.half[2] + BOARD_M


def _edge_frame(arm: str) -> str:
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


def _reachable_top_grasp(leaf: Leaf, arm: str, thing: Any, grasp: pin.SE3,
                         adjust: Any = lambda pose: pose) -> pin.SE3:
    """``grasp``, or the first of its variants whose grasp, way in and lift the arm reaches: turned
    half a turn about the vertical (the fingers close across the object either way: a knife
    that fell may lie the other way round), tipped by 20 or 35 degrees about the closing axis
    (reaching a little further)."""
    rise = _pregrasp_height(thing)
    for flip in (0.0, math.pi):
        for tip in (0.0, math.radians(20), -math.radians(20), math.radians(35), -math.radians(35)):
            turn = matmul(pin.rpy.rpyToMatrix(flip, 0.0, 0.0), pin.rpy.rpyToMatrix(0.0, tip, 0.0))
            candidate = adjust(pin.SE3(matmul(grasp.rotation, turn), grasp.translation))
            way_in = pin.SE3(candidate.rotation, candidate.translation - rise * candidate.rotation[:, 0])
            lifted = pin.SE3(candidate.rotation, candidate.translation + [0.0, 0.0, LIFT_M])
            results = []
            for pose in (candidate, way_in, lifted):
                results.append(gripper_reach(leaf, arm, pose))
                if not results[-1].success:
                    break
            if all(r.success for r in results):
                return candidate
            if flip == 0.0 and tip == 0.0 and results[-1].position_error_m > TIPPED_GAIN_M:
                return adjust(grasp)  # too far for any variant
    return adjust(grasp)


def top_pickup(leaf: Leaf, arm: str, thing: Any, pose: pin.SE3, reach: bool = True) -> pin.SE3:
    """The grasp ``pick_up`` takes a thing from above with (the resolver checks the same one):
    the closed fingers no deeper than allowed into the worktop; a tool's no lower than its own
    bottom, which goes down to the board when it cuts; ``reach``: a variant the arm reaches
    from where the robot stands."""
    floor_z, into = surface_height(leaf, surface_under(leaf, pose)), GRASP_TIPS_INTO_M
    if thing.knowledge.tool is not None:
        floor_z, into = pose.translation[2] - float(matmul(np.abs(pose.rotation[2]), thing.half)), 0.0

    def clear(candidate: pin.SE3) -> pin.SE3:
        return clear_of_surface(leaf, arm, candidate, _width_across(thing, pose, candidate), floor_z, into)

    return _reachable_top_grasp(leaf, arm, thing, top_grasp(thing, pose), clear) if reach else \
        clear(top_grasp(thing, pose))


def _width_across(thing: Any, pose: pin.SE3, grasp: pin.SE3) -> float:
    """The object's extent between the fingers of ``grasp`` (along its closing axis, m)."""
    axes = matmul(pose.rotation.T, grasp.rotation[:, 1])
    return float(matmul(np.abs(axes), 2 * np.asarray(thing.half)))


def _pregrasp_height(thing: Any) -> float:
    return thing.knowledge.tool.pregrasp_height if thing.knowledge.tool else LIFT_M


def edge_pose(tool: Any) -> pin.SE3:
    """The knife's edge in its own frame (its knowledge's ``tool.edge``)."""
    edge = tool.knowledge.tool.edge
    return pose_from_xyz_rpy(edge.xyz, edge.rpy_deg)


def handle_to_robot(world: Any, food: Any) -> bool:
    """Whether the blade must be turned half a turn from the food's axes for the knife's
    handle (edge frame +y) to point towards the robot: the natural way to hold it."""
    pose = world.detect(food.name)
    return bool(matmul(pose.rotation[:, 1], world.base.translation - pose.translation) < 0)


def blade_target(world: Any, food: Any, at: np.ndarray, height: float, turned: bool) -> pin.SE3:
    """The knife edge over the cut point ``at`` (world), ``height`` over the food's centre,
    blade across the food (along its y), turned half a turn about the vertical if ``turned``."""
    pose = world.detect(food.name)
    along = float(pose.actInv(np.asarray(at, dtype=float))[0])  # the cut point on today's body
    rotation = matmul(pose.rotation, pin.rpy.rpyToMatrix(0.0, 0.0, math.pi)) if turned else pose.rotation
    return pin.SE3(rotation, pose * np.array([along, 0.0, height]))


class Detect(Leaf):
    """Find an object in the scene and write its pose (fails when it is not there)."""

    NODE_TYPE = "detect"
    PARAMS = (OBJECT,)
    OUTPUTS = ("detected",)

    def update(self) -> Status:
        name = self.value("object")
        world = self.context.world
        if world.perceive(name) is None:
            self.feedback_message = f"no {name} in the scene"
            return Status.FAILURE
        pose = world.detect(name)
        self.write("detected", {"object": name, "xyz": pose.translation.round(4).tolist()})
        self.feedback_message = f"{name} at {pose.translation.round(3).tolist()}"
        return Status.SUCCESS


class ResolveCut(ResolverLeaf):
    """Fill in what a cut leaves open: the tool (from the food's knowledge), the knife arm (a
    free arm that reaches the knife, the slices and, with the other arm, the food's end), the
    end to hold, and the slice plan from the bounding box: n = length / thickness, minus the
    slices kept for the holding gripper. Fails, saying why, when no arm can."""

    NODE_TYPE = "resolve_cut"
    PARAMS = (
        Param("object", "object", doc="the food to cut", affordance="cut"),
        Param("tool", "str", "auto", "the tool object, or auto: the food's cut.tool"),
        Param("arm", "str", "auto", "the knife arm, or auto: a free arm", choices=("auto", "left", "right")),
        Param("thickness", "any", "auto", "slice thickness in m, or auto: the food's cut.thickness"),
        Param("move", "bool", True, "whether the robot may stand elsewhere (stand, knife_stand: where it drives to)"),
        Param("move_food", "bool", False, "instead, where to put the food nearer an edge first, for a cut from "
              "anywhere with it there (food_arm, food_stand, food_at)"),
    )
    OUTPUTS = ("tool", "knife_arm", "hold_arm", "slices", "hold_x", "stand", "knife_stand", "food_arm", "food_stand",
               "food_at")

    def resolve(self) -> None:
        world = self.context.world
        food = scene_object(self, self.value("object"))
        cut = food.knowledge.cut
        if cut is None:
            raise NodeFailure(f"{food.name} cannot be cut (no `cut` in the knowledge of {food.type})")
        tool = self.value("tool")
        if tool == "auto":
            candidates = [n for n in world.visible() if world.perceive(n).type == cut.tool]
            if not candidates:
                raise NodeFailure(f"no {cut.tool} in the scene to cut the {food.name} with")
            here = world.detect(food.name).translation
            tool = min(candidates, key=lambda n: norm(world.detect(n).translation - here))
        scene_object(self, tool)
        arm = self.value("arm")
        free = [a for a in ("right", "left") if world.holding(a) in (None, tool)]
        choices = free if arm == "auto" else [arm]
        if not choices:
            raise NodeFailure("no free arm for the knife")
        thickness = self.value("thickness")
        thickness = cut.thickness if thickness == "auto" else float(thickness)
        if self.value("move_food"):
            self._move_food(food, cut, thickness, choices, tool)
        else:
            self._search(food, cut, thickness, choices, tool, self.value("move"))

    def _search(self, food: Any, cut: Any, thickness: float, choices: list[str], tool: str, moving: bool) -> None:
        """Choose (write) the place or places, the arms and the slice plan: from here first,
        then (``moving``) from one place along the worktop, then from one for the knife and
        one for the cut; else NodeFailure with why not."""
        world = self.context.world
        self._ways_in: dict[tuple, str | None] = {}  # the knife's way in, by arm, place and grasp, in this world
        knife_at = world.detect(tool).translation
        food_at = world.detect(food.name).translation
        # the slices are planned from a few looks at the food, taken once for every place and
        # arm tried
        self._food_seen = looked_at(world, food.name)
        candidates = stand_candidates(self, [food_at, knife_at])
        if not moving:
            candidates = candidates[:1]
        here_reasons: list[str] = []
        nearest: tuple | None = None  # the nearest other place tried, and why not there
        for k, stand in enumerate(candidates):
            if k > 0 and not within_reach(self, stand, [food_at, knife_at]):
                continue
            with standing_at(self, stand):
                found, reasons = self._assign(food, cut, thickness, choices, tool)
            if k == 0:
                here_reasons = reasons
            elif nearest is None:
                nearest = (stand, reasons)
            if found is not None:
                knife_stand = stand  # one place for all
                break
        else:
            two = self._two_places(food, cut, thickness, choices, tool, food_at, knife_at) if moving else None
            if two is None and not moving:
                raise NodeFailure("; ".join(here_reasons))
            if two is None:
                raise NodeFailure("; ".join(here_reasons) + "; and from no place to stand along the worktop"
                                  + from_the_nearest(self, nearest, candidates, {food.name: food_at, tool: knife_at})
                                  + ", nor "
                                  f"from one for the {tool} and one for the {food.name}")
            stand, knife_stand, found = two
        arm, plan, turned, _ = found
        hold_arm, hold_x, points = plan
        self.write("stand", stand_value(stand))
        self.write("knife_stand", stand_value(knife_stand))
        self.write("tool", tool)
        self.write("knife_arm", arm)
        self.write("hold_arm", hold_arm)
        self.write("hold_x", float(hold_x))
        # over the first and the last slice: the knife arm's joints the straight cut down was
        # found from (approach starts its search there)
        over = self._over_joints
        self.write("slices", [{"index": i + 1, "of": len(points), "at": p, "turned": turned,
                               **({"over_joints": over[i + 1]} if i + 1 in over else {})}
                              for i, p in enumerate(points)])
        self.feedback_message = (f"{len(points)} slices of {thickness * 1000:.0f} mm with the {tool} in the {arm} hand,"
                                 f" the {hold_arm} hand holds" + ("" if stand is candidates[0] else
                                                                  f", standing at {stand_value(stand)['xy']}"))

    def _move_food(self, food: Any, cut: Any, thickness: float, choices: list[str], tool: str) -> None:
        """Write where to put the food nearer an edge (the nearest spot first, NEARER_SPOTS_TRIED
        of them), from which place and with which free arm it can be taken and put there, such
        that a cut is found with it there (as ``move`` would find it, written again once it is
        there); else NodeFailure with why not at each spot."""
        world = self.context.world
        knife_at = world.detect(tool).translation
        stands = stand_candidates(self, [knife_at], side_to=tuple(choices))
        if not any(within_reach(self, stand, [knife_at]) for stand in stands):
            closest = min((from_shoulders(self, stand, knife_at) for stand in stands), default=math.inf)
            raise NodeFailure(f"the {tool} is out of reach from every place to stand at its worktop (at best "
                              f"{closest:.2f} m from a shoulder; an arm reaches {SHOULDER_REACH_M:.2f} m): "
                              f"moving the {food.name} nearer an edge would not help")
        at, spots = spots_to_move_to(self, food)
        arms = [a for a in ("right", "left") if world.holding(a) is None]
        reasons = []
        for spot in spots[:NEARER_SPOTS_TRIED]:
            moved = pin.SE3(at.rotation, spot)
            where = f"at [{spot[0]:.2f}, {spot[1]:.2f}]"
            mover = self._mover(arms, food, at, moved)
            if isinstance(mover, str):
                reasons.append(f"{where}: {mover}")
                continue
            with moved_to(self, food.name, moved):
                try:
                    self._search(food, cut, thickness, choices, tool, True)
                except NodeFailure as why:
                    reasons.append(f"{where}: no cut from anywhere ({why})")
                    continue
            write_move(self, "food", food.name, *mover, spot)
            return
        raise NodeFailure(f"no cut with the {food.name} moved nearer an edge: " + "; ".join(reasons))

    def _mover(self, arms: list[str], food: Any, at: pin.SE3, moved: pin.SE3) -> tuple[str, np.ndarray] | str:
        """The arm and the place to stand at (here first, then the nearest along the worktop,
        facing it or with that arm's side to it) from which the food at ``at`` can be taken from
        above and put down at ``moved`` (:meth:`_cannot_move`); else why not from the nearest
        place tried."""
        ends = [at.translation, moved.translation]
        why = "no place to stand along the worktop has both in reach"
        for arm in arms:
            stands = [s for k, s in enumerate(stand_candidates(self, ends, side_to=(arm,)))
                      if k == 0 or within_reach(self, s, ends, arm)]
            for stand in stands[:FOOD_MOVER_PLACES_TRIED + 1]:
                with standing_at(self, stand):
                    problem = self._cannot_move(arm, food, at, moved)
                if problem is None:
                    return arm, stand
                why = f"with the {arm} arm from {stand_value(stand)['xy']}: {problem}"
        return why

    def _cannot_move(self, arm: str, food: Any, at: pin.SE3, moved: pin.SE3) -> str | None:
        """Why ``arm`` cannot take the food from above and put it down at ``moved`` as pick_up
        and place go, from where the robot (as it sees itself) stands: straight down to the
        grasp from over it, and straight down to the spot from over it at one of
        PLACE_HEIGHTS_M, each from a configuration clear of everything (None: it can)."""
        above, grasp, _ = pickup_poses(self, arm, food, at)
        put = pin.SE3(grasp.rotation, grasp.translation + (moved.translation - at.translation))
        surface = surface_under(self, at)
        floors = {(f"{arm} gripper", food.name): TOUCH}
        if surface is not None:
            floors[(f"{arm} gripper", surface)] = floors[(food.name, surface)] = SURFACE_TOUCH_M

        with Rehearsal(self, {}, {}, floors) as rehearsal:
            problem = self._cannot_go_down(rehearsal, arm, above, grasp, f"the {food.name}")
        if problem is not None:
            return problem
        held = {arm: (food.name, grasp.actInv(at))}
        with Rehearsal(self, held, {arm: _width_across(food, at, grasp)}, floors) as rehearsal:
            for height in PLACE_HEIGHTS_M:
                over = pin.SE3(put.rotation, put.translation + np.array([0.0, 0.0, height]))
                problem = self._cannot_go_down(rehearsal, arm, over, put, "where it goes")
                if problem is None:
                    return None
        return problem

    def _cannot_go_down(self, rehearsal: Rehearsal, arm: str, start: pin.SE3, goal: pin.SE3, what: str) -> str | None:
        """Why the gripper cannot go straight from ``start`` down to ``goal`` (a grasp's way in,
        a put-down), as pick_up and place go, from a configuration over it clear of everything
        (:meth:`_down_from`); None: it can."""
        reached = gripper_reach(self, arm, start)
        if not reached.success:
            return f"cannot reach over {what} ({reached.position_error_m * 1000:.0f} mm short)"
        over = rehearsal.clear_pose(arm, start, reached.positions)
        if over is None:
            return f"no arm configuration over {what} is clear"
        found, why = self._down_from(rehearsal, arm, start, goal, over)
        return None if found is not None else \
            f"cannot go straight down to {what} ({why or 'no clear arm configuration'})"

    def _down_from(self, rehearsal: Rehearsal, arm: str, start: pin.SE3, goal: pin.SE3, at: np.ndarray,
                   **line: Any) -> tuple[np.ndarray | None, str | None]:
        """The configuration the gripper goes straight from ``start`` down to ``goal`` from,
        kept off what it meets (``line``: the motion's options, a slice's speed): ``at`` (as
        rehearsed) or one of a few others over the same pose (:meth:`Rehearsal.going_on`);
        (None, why not, if known) when there is none."""
        robot, base = self.robot, self.context.world.base
        mask, frame = robot.joint_mask(PR2_ARM_JOINTS[arm]), PR2_GRIPPER_FRAMES[arm]

        def go(positions: np.ndarray, avoid: Any) -> None:
            cartesian_motion(robot, positions, {frame: base.actInv(goal)}, active=mask, avoid=avoid,
                             **{**SPEED, "path_tolerance_m": PATH_TOLERANCE_M, **line})

        found, first = rehearsal.going_on(arm, start, at, go, CUT_DOWN_RESTARTS, CUT_DOWN_SEED)
        return found, (first.reason if first is not None else None)

    def _assign(self, food: Any, cut: Any, thickness: float, choices: list[str], tool: str, knife: bool = True,
                cutting: bool = True, knife_grasp: pin.SE3 | None = None) -> tuple[tuple | None, list[str]]:
        """The knife arm, the plan, the blade's way round and the knife's grasp that work from
        where the robot (as it sees itself) stands, for the knife's grasp and/or the cut (with
        the knife taken by ``knife_grasp``, when known); else None and why not, per arm."""
        reasons = []
        natural = handle_to_robot(self.context.world, food)
        for arm in choices:
            # the end on the holding arm's side first, then the other; the knife's handle
            # towards the robot first, then away
            # (the knife alone is taken the same way whatever the plan)
            for far_end in (False, True) if cutting else (False,):
                plan = self._plan(food, cut, thickness, arm, tool, far_end)
                for turned in (natural, not natural) if cutting else (natural,):
                    problem = self._unreachable(food, scene_object(self, tool), arm, plan, turned, knife, cutting,
                                                knife_grasp)
                    if problem is None:
                        return (arm, plan, turned, self._grasp), reasons
            reasons.append(problem)
        return None, reasons

    def _two_places(self, food: Any, cut: Any, thickness: float, choices: list[str], tool: str,
                    food_at: np.ndarray, knife_at: np.ndarray) -> tuple | None:
        """No one place has the knife and the cut in reach: the nearest place for the cut, and
        from there the nearest place the same arm takes the knife at (knife first, then the
        cut). None when there are no two such places."""
        # per arm: facing the worktop, then that arm's side to it (to reach further in)
        knife_stands = {arm: [s for s in stand_candidates(self, [knife_at], side_to=(arm,))[1:]
                              if within_reach(self, s, [knife_at], arm)] for arm in choices}
        takes: dict[tuple[int, str], tuple | None] = {}  # by knife stand and arm: the same for every cut stand

        def taken(k: int, arm: str) -> tuple | None:
            if (k, arm) not in takes:
                with standing_at(self, knife_stands[arm][k]):
                    took, _ = self._assign(food, cut, thickness, [arm], tool, cutting=False)
                takes[k, arm] = None if took is None else (took, self._lifted)
            return takes[k, arm]

        for stand in stand_candidates(self, [food_at])[1:]:
            if not within_reach(self, stand, [food_at]):
                continue
            with standing_at(self, stand):
                found, _ = self._assign(food, cut, thickness, choices, tool, knife=False)
            if found is None:
                continue
            arm = found[0]
            for k, knife_stand in enumerate(knife_stands[arm]):
                took = taken(k, arm)
                if took is None:
                    continue
                # the knife sits in the hand as it was taken there: the cut checked with it
                with standing_at(self, stand):
                    problem = self._unreachable(food, scene_object(self, tool), arm, found[1], found[2], knife=False,
                                                knife_grasp=took[0][3], knife_lifted=took[1])
                if problem is None:
                    return stand, knife_stand, found
        return None

    def _plan(self, food: Any, cut: Any, thickness: float, arm: str, tool: str, far_end: bool = False
              ) -> tuple[str, float, list]:
        """Which arm holds where, and the cut points (world), when ``arm`` takes the knife: the
        holding hand at the end on its side (``far_end``: the other one)."""
        world = self.context.world
        hold_arm = "left" if arm == "right" else "right"
        pose = self._food_seen
        half = food.half
        left = world.base.rotation[:, 1]
        ends = {sign: pose * np.array([sign * half[0], 0.0, 0.0]) for sign in (1.0, -1.0)}
        score = {sign: float(matmul(p - world.base.translation, left)) for sign, p in ends.items()}
        hold_sign = max(score, key=score.get) if hold_arm == "left" else min(score, key=score.get)
        if far_end:
            hold_sign = -hold_sign
        hold_pose = food.knowledge.poses.get("hold")
        margin = half[0] - abs(hold_pose.xyz[0]) if hold_pose is not None else min(0.03, half[0] / 3)
        hold_x = hold_sign * (half[0] - margin)
        n = round(2 * half[0] / thickness) - cut.skip_last
        xs = [-hold_sign * half[0] + hold_sign * k * thickness for k in range(1, max(n, 0) + 1)]
        # the blade keeps clear of the holding fingers: their half width along the food, the
        # blade's half thickness and the safety margin
        blade = float(np.min(scene_object(self, tool).half))
        keep_out = FINGER_HALF_WIDTH_M + blade + SAFETY_MARGIN_M
        xs = [x for x in xs if abs(x - hold_x) >= keep_out and abs(x) < half[0] - 0.004]
        if not xs:
            raise NodeFailure(f"the {food.name} is too short for {thickness * 1000:.0f} mm slices")
        # cut points in the world: the held food does not move, but each cut changes its body
        points = [(pose * np.array([x, 0.0, 0.0])).round(6).tolist() for x in xs]
        return hold_arm, float(hold_x), points

    def _unreachable(self, food: Any, tool: Any, arm: str, plan: tuple, turned: bool, knife: bool = True,
                     cut: bool = True, knife_grasp: pin.SE3 | None = None, knife_lifted: np.ndarray | None = None
                     ) -> str | None:
        """Why this assignment of arms cannot do the cut (None: every key pose is reachable):
        the knife's grasp (``knife``: the one pick_up takes, noted as ``_grasp``), and the hold
        and the blade down at every slice and over the first and the last (``cut``), the knife held as
        ``knife_grasp`` (default: taken straight from above) or as it was just checked; then the
        two arms together (:meth:`_clash`), the knife arm as it lifted the knife (``knife_lifted``,
        or as just checked: noted as ``_lifted``)."""
        world = self.context.world
        hold_arm, hold_x, points = plan
        knife_pose = world.detect(tool.name)
        if knife:
            grasp = top_pickup(self, arm, tool, knife_pose)
        else:
            grasp = knife_grasp if knife_grasp is not None else top_pickup(self, arm, tool, knife_pose, reach=False)
        self._grasp = grasp
        edge_in_gripper = grasp.actInv(knife_pose * edge_pose(tool))
        # the grasps and the ways in to them (from above: the pick-up's and the hold's)
        way_in = pin.SE3(grasp.rotation, grasp.translation - _pregrasp_height(tool) * grasp.rotation[:, 0])
        checks = [(arm, grasp, f"the {tool.name}"), (arm, way_in, f"the way to the {tool.name}")] if knife else []
        if cut:
            hold, hold_above = hold_grasp(self, hold_arm, food, world.detect(food.name), hold_x)
            checks.append((hold_arm, hold, f"the {food.name}'s end"))
            checks.append((hold_arm, hold_above, f"the way to the {food.name}'s end"))
            # every slice down, and over the first and the last
            for k, point in enumerate(points):
                for height in ("slice_down", "slice_up") if k in (0, len(points) - 1) else ("slice_down",):
                    blade = blade_target(world, food, np.array(point), slice_height(food, height), turned)
                    checks.append((arm, blade * edge_in_gripper.inverse(), f"slice {k + 1}"))
        reached = []
        for who, target, what in checks:
            result = gripper_reach(self, who, target)
            if not result.success:
                return f"the {who} arm cannot reach {what} ({result.position_error_m * 1000:.0f} mm short)"
            reached.append((who, what, target, result.positions))
        if knife:
            lifted = pin.SE3(grasp.rotation, grasp.translation + [0.0, 0.0, LIFT_M])
            result = gripper_reach(self, arm, lifted)
            if not result.success:
                return f"the {arm} arm cannot lift the {tool.name} ({result.position_error_m * 1000:.0f} mm short)"
            self._lifted = result.positions
            problem = self._cannot_go_in(arm, tool, knife_pose, way_in, grasp)
            if problem is not None:
                return f"the {arm} arm {problem}"
        if not cut:
            return None
        return self._clash(food, tool, arm, hold_arm, grasp.actInv(knife_pose), reached,
                           self._lifted if knife else knife_lifted)

    def _cannot_go_in(self, arm: str, tool: Any, knife_pose: pin.SE3, way_in: pin.SE3, grasp: pin.SE3) -> str | None:
        """Why the gripper cannot go straight down from ``way_in`` to the knife's ``grasp``, as
        pick_up goes (:meth:`_cannot_go_down`); None: it can. Once per place, arm and grasp:
        the plans tried from one place share the knife's take."""
        base = self.context.world.base
        key = (arm, *np.round(base.translation, 4), *np.round(base.rotation[:2, 0], 4), *np.round(grasp.translation, 4),
               *np.round(grasp.rotation.ravel(), 4))
        if key not in self._ways_in:
            floors = {(f"{arm} gripper", tool.name): TOUCH}
            surface = surface_under(self, knife_pose)
            if surface is not None:
                floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
            with Rehearsal(self, {}, {}, floors) as rehearsal:
                self._ways_in[key] = self._cannot_go_down(rehearsal, arm, way_in, grasp, f"the {tool.name}")
        return self._ways_in[key]

    def _clash(self, food: Any, tool: Any, arm: str, hold_arm: str, knife_in_gripper: pin.SE3,
               reached: list[tuple[str, str, pin.SE3, np.ndarray]], lifted: np.ndarray | None) -> str | None:
        """Why the arms would collide (None: clear) where the plan puts both at once: the food
        held while the other hand has just lifted the knife (``lifted``, when known), and each
        slice with the food held; a configuration that collides is solved again around it."""
        world = self.context.world
        kin = self.robot
        knife_mask = kin.joint_mask(PR2_ARM_JOINTS[arm])
        start = world.joint_positions().copy()
        if lifted is not None:
            start[knife_mask] = lifted[knife_mask]
        surface = surface_under(self, world.detect(food.name))
        floors = {(f"{hold_arm} gripper", food.name): TOUCH, (tool.name, food.name): TOUCH,
                  (f"{arm} gripper", tool.name): TOUCH}
        if surface is not None:
            # as every motion allows (nodes.collisions): the fingers of both, on the surface
            floors[(f"{hold_arm} gripper", surface)] = floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
            floors[(tool.name, surface)] = BLADE_ABOVE_SURFACE_M
        food_pose, knife_pose = world.detect(food.name), world.detect(tool.name)
        widths = {arm: _width_across(tool, knife_pose, knife_pose * knife_in_gripper.inverse()),
                  hold_arm: _width_across(food, food_pose, down_pose(food_pose.translation, food_pose.rotation[:, 1]))}
        with Rehearsal(self, {arm: (tool.name, knife_in_gripper)}, widths, floors) as rehearsal:
            def settled(who: str, target: pin.SE3, found: np.ndarray, seed: np.ndarray, what: str
                        ) -> np.ndarray | str:
                q, hit = rehearsal.settle(who, target, found, seed)
                return q if hit is None else f"{what}: {hit.describe('would be')}"

            lifted_too = " with the knife lifted" if lifted is not None else ""
            found = {what: (t, q) for who, what, t, q in reached if who == hold_arm}
            above = settled(hold_arm, *found[f"the way to the {food.name}'s end"], start,
                            f"the {hold_arm} hand over the {food.name}'s end" + lifted_too)
            if isinstance(above, str):
                return above
            holding = settled(hold_arm, *found[f"the {food.name}'s end"], above,
                              f"the {hold_arm} hand holding the {food.name}" + lifted_too)
            if isinstance(holding, str):
                return holding
            # the slices one after another, each from the one before, as the blade goes
            previous, slices = holding, []
            self._over_joints = {}
            for who, what, target, q in reached:
                if who == arm and what.startswith("slice "):
                    previous = settled(arm, target, q, previous, f"the knife at {what}, the {food.name} held")
                    if isinstance(previous, str):
                        return previous
                    slices.append((what, target, previous))
            # over the first and the last slice (after its slice down in the list), the cut
            # straight down from there, as approach and slice_down go
            for (what, down, _), (over, up, at) in zip(slices, slices[1:]):
                if what == over:
                    cut_from, why = self._down_from(rehearsal, arm, up, down, at, linear_speed=SLICING_SPEED)
                    if cut_from is None:
                        return (f"the knife at {what}, the {food.name} held: no straight cut down "
                                f"({why or 'no clear arm configuration over it'})")
                    self._over_joints[int(what.split()[1])] = cut_from[kin.joint_mask(PR2_ARM_JOINTS[arm])].round(5).tolist()
        return None


def let_go_of(leaf: Leaf, arm: str, name: str) -> None:
    """Open ``arm``'s gripper on ``name`` where it is now: its fingers are still around it
    until they move away, and it is no longer one to put back."""
    leaf.world.release(arm)
    leaf.memory.let_go[arm] = name
    leaf.memory.picked_from.pop(name, None)
    leaf.memory.picked_at.pop(name, None)


def pickup_poses(leaf: Leaf, arm: str, thing: Any, pose: pin.SE3, pour_direction: np.ndarray | None = None
                 ) -> tuple[pin.SE3, pin.SE3, pin.SE3]:
    """The gripper poses ``pick_up`` takes ``thing`` (at ``pose``) with: its way in, the grasp,
    lifted. A container from the side (away from a pour's target, ``pour_direction``), anything
    else from above (a tool at its grip), each the variant ``arm`` reaches from where the robot
    stands when there is one."""
    if thing.knowledge.shape.container is not None:
        return side_pickup(leaf.world, thing, pose, pour_direction,
                           lambda target: gripper_reach(leaf, arm, target).success)
    grasp = top_pickup(leaf, arm, thing, pose)
    point = grasp.translation
    above = pin.SE3(grasp.rotation, point - _pregrasp_height(thing) * grasp.rotation[:, 0])  # back along x
    return above, grasp, pin.SE3(grasp.rotation, point + [0, 0, LIFT_M])


class ResolvePickUp(ResolverLeaf):
    """Where to stand to pick an object up with ``arm`` (``take_stand``, for ``move_base``):
    here when the arm reaches the grasp, its way in and the lift; else the nearest place along
    the worktop the object lies on from which it does. A tree that finds a thing out of reach
    where it stands (a knife that fell away) drives there. Fails before the robot moves, saying
    what is out of reach from where."""

    NODE_TYPE = "resolve_pick_up"
    PARAMS = (OBJECT, ARM)
    OUTPUTS = ("take_stand",)

    def resolve(self) -> None:
        arm = self.value("arm")
        thing = scene_object(self, self.value("object"))
        if self.world.holding(arm) is not None:
            raise NodeFailure(f"the {arm} gripper already holds the {self.world.holding(arm)}")
        at = self.world.detect(thing.name).translation
        # facing the worktop, then the arm's side to it (to reach further in)
        candidates = stand_candidates(self, [at], side_to=(arm,))
        here_problem, nearest = "", None
        for k, stand in enumerate(candidates):
            if k > 0 and not within_reach(self, stand, [at], arm):
                continue
            with standing_at(self, stand):
                problem = self._unreachable(arm, thing)
            if problem is None:
                self.write("take_stand", stand_value(stand))
                self.feedback_message = (f"the {thing.name} in reach of the {arm} arm"
                                         + (f" standing at {stand_value(stand)['xy']}" if k > 0 else " here"))
                return
            if k == 0:
                here_problem = problem
            elif nearest is None:
                nearest = (stand, [problem])
        raise NodeFailure(f"{here_problem}; and from no place to stand along the worktop"
                          + from_the_nearest(self, nearest, candidates, {thing.name: at}))

    def _unreachable(self, arm: str, thing: Any) -> str | None:
        """Why ``arm`` cannot take ``thing`` from where the robot (as it sees itself) stands."""
        poses = pickup_poses(self, arm, thing, self.world.detect(thing.name))
        _, problem = reach_each(self, arm, list(zip((f"the way to the {thing.name}", f"the {thing.name}",
                                                     f"the {thing.name} lifted"), poses)))
        return None if problem is None else f"the {arm} arm {problem}"


class PickUp(MotionLeaf):
    """Grasp an object from above (a tool at its grip) and lift it."""

    NODE_TYPE = "pick_up"
    PARAMS = (OBJECT, ARM, Param("pour", "pour_plan", None, "for a container: the pour it is taken for, usually "
                                 "\"{pour}\" (taken from the side away from the target, no finger between them)"))

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        thing = scene_object(self, self.value("object"))
        if world.holding(arm) is not None:
            raise NodeFailure(f"the {arm} gripper already holds the {world.holding(arm)}")
        pose = world.detect(thing.name)
        tool = thing.knowledge.tool
        direction = None
        pour = self.value("pour")
        if thing.knowledge.shape.container is not None and isinstance(pour, PourPlan) \
                and world.perceive(pour.target) is not None:
            direction = np.array(pour.take_direction, dtype=float)
            if not beside_target(thing, scene_object(self, pour.target), direction):
                direction = None  # held above the target: no finger comes between them
        above, grasp, lifted = pickup_poses(self, arm, thing, pose, direction)
        gripper = self.gripper(arm)
        taking = closing_on(arm, thing.name)

        def close() -> None:
            close_on(self, arm, thing.name)
            # where it was first taken from: one that slipped and is taken again from where it
            # fell still goes back to its place
            self.memory.picked_from.setdefault(thing.name, pose)
            self.memory.picked_at.setdefault(thing.name, here_pose(world))
            if tool is not None:
                self.robot.add_tool_frame(_edge_frame(arm), gripper,
                                          self.memory.grasps[arm].in_gripper * edge_pose(thing))

        reach = Segment(f"reach the {thing.name}", self.line_to(arm, gripper, grasp, "grasp", taking).plan, close,
                        contacts=taking)
        # from above, in a configuration that can go straight down
        # (a container for a pour: first in the configuration its resolver found goes straight in)
        rehearsed = [pour.take_joints] if isinstance(pour, PourPlan) and pour.take_joints is not None else []
        to = self.move_above(arm, gripper, above, reach, f"to the {thing.name}", starts=rehearsed)
        return [
            to,
            reach,
            self._lift(arm, thing.name, self.line_or_move(arm, gripper, lifted, f"lift the {thing.name}")),
        ]

    def _lift(self, arm: str, name: str, lift: Segment) -> Segment:
        """``lift``, letting go of the object when there is no way to lift it: it stands where
        it was taken, and a retry starts from an open gripper."""

        def plan(positions: np.ndarray) -> Any:
            try:
                return lift.plan(positions)
            except NodeFailure:
                self.memory.grasps.pop(arm, None)
                let_go_of(self, arm, name)
                raise

        return dataclasses.replace(lift, plan=plan)


def hold_grasp(leaf: Leaf, arm: str, food: Any, pose: pin.SE3, x: float) -> tuple[pin.SE3, pin.SE3]:
    """Where ``hold`` grasps a food at ``x`` along it, and its way in from above (the resolver
    checks the same): from above, leaning in over the food, so that the wrist and forearm stay
    outside its end, out of the knife's way; less, or not at all, where the arm does not reach
    so."""
    point = pose * np.array([x, 0.0, 0.0])
    inward = -math.copysign(1.0, x) * pose.rotation[:, 0]
    inward[2] = 0.0
    inward /= max(norm(inward), 1e-9)
    for lean in HOLD_LEANS_DEG:
        approach = np.array([0.0, 0.0, -math.cos(math.radians(lean))]) + math.sin(math.radians(lean)) * inward
        closing = pose.rotation[:, 1] - dot(pose.rotation[:, 1], approach) * approach
        closing /= norm(closing)
        grasp = pin.SE3(np.column_stack([approach, closing, np.cross(approach, closing)]), point)
        grasp = clear_of_surface(leaf, arm, grasp, _width_across(food, pose, grasp),
                                 surface_height(leaf, surface_under(leaf, pose)), GRASP_TIPS_INTO_M)
        above = pin.SE3(grasp.rotation, grasp.translation + [0, 0, LIFT_M])
        if all(gripper_reach(leaf, arm, target).success for target in (grasp, above)):
            break
    return grasp, above


#: The lower heights a hold comes down from when it cannot from LIFT_M (m).
HOLD_LOWER_WAYS_IN_M = (0.05, 0.03)


class Hold(MotionLeaf):
    """Grasp a food at one end from above, closing across it, leaning in over it (the forearm
    outside its end, out of the knife's way), and keep holding it in place."""

    NODE_TYPE = "hold"
    PARAMS = (OBJECT, ARM, Param("x", "float", doc="where along the food's x to hold it, usually \"{hold_x}\"",
                                     unit="m"))

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        food = scene_object(self, self.value("object"))
        if 2 * food.half[1] > PR2_GRIPPER_OPENING_M + 1e-9:
            raise NodeFailure(f"the {food.name} is {2 * food.half[1] * 100:.1f} cm wide: wider than the gripper opens")
        grasp, above = hold_grasp(self, arm, food, world.detect(food.name), float(self.value("x")))
        gripper = self.gripper(arm)
        taking = closing_on(arm, food.name)

        def close() -> None:
            close_on(self, arm, food.name)

        down = Segment(f"down to the {food.name}", self.line_to(arm, gripper, grasp, "hold", taking).plan, close,
                       contacts=taking)
        # from lower over it when no arm configuration at the end of the reach goes straight
        # down from higher up
        what = f"to above the {food.name}"
        moves = [self.move_above(arm, gripper, above, down, what)]
        moves += [self.move_above(arm, gripper, pin.SE3(grasp.rotation, grasp.translation + [0.0, 0.0, height]),
                                  down, what) for height in HOLD_LOWER_WAYS_IN_M]

        return [Segment(what, first_that_plans(moves), target=moves[0].target), down]


class _BladeLeaf(MotionLeaf):
    """Shared by the slicing motions: the blade's poses over one slice of the food."""

    PARAMS = (ARM, OBJECT, SLICE)

    def blade_pose(self, height: float) -> pin.SE3:
        """The knife edge over this slice's cut point (see :func:`blade_target`)."""
        food = scene_object(self, self.value("object"))
        plan = self.value("slice")
        turned = plan.get("turned", handle_to_robot(self.world, food))
        return blade_target(self.world, food, np.array(plan["at"]), height, turned)

    def contacts(self) -> Contacts | None:
        """The blade in the food it cuts (an approach to pour holds no blade)."""
        arm = self.value("arm")
        if blade_edge(self, arm) is None:
            return None
        return cutting(self.world.holding(arm), self.value("object"))

    def blade(self) -> str:
        arm = self.value("arm")
        if blade_edge(self, arm) is None:
            raise NodeFailure(f"the {arm} gripper holds no knife")
        return _edge_frame(arm)

    def food_half(self) -> np.ndarray:
        return scene_object(self, self.value("object")).half

    def height(self, pose_name: str) -> float:
        """The blade's height over the food's centre for the slice-up or slice-down pose: the
        knowledge's pose when it has one (the thesis' 0.085 / 0.002 for bread, measured from
        the bottom), else derived from the box (3 cm above the top, 2 mm above the bottom)."""
        return slice_height(scene_object(self, self.value("object")), pose_name)


class Approach(_BladeLeaf):
    """Bring the held tool to where it works: the knife's edge over the next slice (``pose:
    slice_up``, the thesis' slice-up pose), or the source's lip over the target's opening
    (``pose: tilt_approach``, with ``object`` the target and ``pour`` the plan)."""

    NODE_TYPE = "approach"
    PARAMS = (
        ARM, OBJECT,
        Param("pose", "str", "slice_up", "slice_up or tilt_approach", choices=("slice_up", "tilt_approach")),
        Param("slice", "any", None, "with slice_up: one entry of the slice plan, usually \"{slice}\""),
        Param("pour", "pour_plan", None, "with tilt_approach: the pour plan, usually \"{pour}\""),
    )

    def segments(self) -> list[Segment]:
        if self.value("pose") == "tilt_approach":
            return self._tilt_approach()
        if self.value("slice") is None:
            raise NodeFailure("approach to slice_up needs `slice`")
        arm = self.value("arm")
        frame = self.blade()
        up = self.blade_pose(self.height("slice_up"))
        down = self.blade_pose(self.height("slice_down"))
        what = f"knife over slice {self.value('slice')['index']}"
        line, move = self.line_to(arm, frame, up, what), self.move_to(arm, frame, up, what)
        # the cut down as slice_down plans it: kept off the worktop and the other arm
        cut_down = self.line_to(arm, frame, down, f"slice {self.value('slice')['index']} down",
                                linear_speed=SLICING_SPEED)

        def can_slice_from(positions: np.ndarray) -> bool:
            try:
                cut_down.plan(positions)
                return True
            except NodeFailure:
                return False

        # the slice-up pose, in a configuration from which the straight cut down exists: the
        # straight line when near, else IK solutions tried one after another
        over = self.value("slice").get("over_joints")  # as resolve_cut found it
        plan = self.reach_for(
            arm, line, move, can_slice_from, f"{what}: no arm configuration over the slice can cut straight down",
            seed=int(self.value("slice")["index"]), velocity_scale=SPEED["velocity_scale"],
            try_line=lambda: norm(self.frame_pose(frame).translation - up.translation) <= 0.08,
            starts=[over] if over is not None else [],
        )
        return [Segment(what, plan)]

    def _tilt_approach(self) -> list[Segment]:
        return tilt_approach_segments(self)


class SliceDown(_BladeLeaf):
    """Move the blade straight down through the food to 2 mm above its bottom, or with
    ``saw`` in strokes along the blade on the way down (what gets through a tough food);
    fails when the food was not cut (the blade stopped above the board)."""

    NODE_TYPE = "slice_down"
    PARAMS = (*_BladeLeaf.PARAMS, Param("saw", "bool", False, "saw down in strokes along the blade"))

    def segments(self) -> list[Segment]:
        arm = self.value("arm")
        frame = self.blade()
        target = self.blade_pose(self.height("slice_down"))
        food = self.value("object")
        index = self.value("slice")["index"]

        def check() -> None:
            """The blade got down to the slice-down pose (the joint states say so), or the food
            stopped it above the board."""
            edge = blade_edge(self, arm)
            short = (edge.translation[2] - target.translation[2]) if edge is not None else float("inf")
            if short > BLADE_STOPPED_M:
                bottom = self.world.detect(food) * np.array([0, 0, -self.food_half()[2]])
                gap = (edge.translation[2] - bottom[2]) * 1000 if edge is not None else float("nan")
                raise NodeFailure(f"slice {index}: the {food} is not cut, the blade stopped {gap:.0f} mm above "
                                  "the board")

        if not self.value("saw"):
            segment = self.line_to(arm, frame, target, f"slice {index} down", linear_speed=SLICING_SPEED)
            return [Segment(segment.what, segment.plan, check)]
        start = self.frame_pose(frame)
        strokes = []
        for k in range(1, SAW_STROKES + 1):
            share = k / SAW_STROKES
            point = start.translation + share * (target.translation - start.translation)
            if k < SAW_STROKES:  # back and forth along the blade, ending on the cut line
                point = point + (1 if k % 2 else -1) * SAW_AMPLITUDE_M * target.rotation[:, 1]
            strokes.append(self.line_to(arm, frame, pin.SE3(target.rotation, point), f"slice {index} saw {k}",
                                        linear_speed=2 * SLICING_SPEED))
        return strokes[:-1] + [Segment(strokes[-1].what, strokes[-1].plan, check)]


class SliceUp(_BladeLeaf):
    """Lift the blade back to the slice-up pose."""

    NODE_TYPE = "slice_up"

    def segments(self) -> list[Segment]:
        frame = self.blade()
        target = self.blade_pose(self.height("slice_up"))
        return [self.line_to(self.value("arm"), frame, target, f"slice {self.value('slice')['index']} up")]


class Retract(MotionLeaf):
    """Lift the gripper away from the work: straight up when that is free, else up and back
    towards the robot, else up and away from the other gripper (the arm that holds the food
    may be in the way), else lower and further back; in straight lines first, then through
    joint space."""

    NODE_TYPE = "retract"
    PARAMS = (ARM, Param("height", "float", 0.12, "how far up", unit="m", minimum=0.0))

    def segments(self) -> list[Segment]:
        arm = self.value("arm")
        gripper = self.gripper(arm)
        here = self.frame_pose(gripper)
        up = np.array([0.0, 0.0, float(self.value("height"))])
        other = self.frame_pose(self.gripper("left" if arm == "right" else "right")).translation
        sides = [d for d in (level_unit(self.world.base.translation - here.translation),
                             level_unit(here.translation - other)) if d is not None]
        ways = [up] + [up + RETRACT_ASIDE_M * d for d in sides]
        left = self.memory.let_go.get(arm)
        leaving = closing_on(arm, left) if left is not None and self.world.holding(arm) is None else None
        targets = [pin.SE3(here.rotation, here.translation + way) for way in ways]
        routes = [self.line_to(arm, gripper, target, "retract", leaving) for target in targets]
        # an arm at the end of its reach may not get straight up: half as high and twice as
        # far back, then through joint space to any of them
        if sides:
            low = pin.SE3(here.rotation, here.translation + up / 2 + 2 * RETRACT_ASIDE_M * sides[0])
            routes.append(self.line_to(arm, gripper, low, "retract", leaving))
            targets.append(low)
        routes += [self.move_to(arm, gripper, target, "retract", contacts=leaving) for target in targets]
        # the way out matters, not the gripper's angle
        routes += [self._loosely(arm, gripper, target, leaving) for target in targets]
        # else only half as high, straight: an arm at the end of its reach after a pour gets
        # most of the way up
        routes.append(self.line_to(arm, gripper, pin.SE3(here.rotation, here.translation + up / 2), "retract",
                                   leaving))

        return [Segment("retract", first_that_plans(routes), contacts=leaving)]

    def _loosely(self, arm: str, gripper: str, target: pin.SE3, leaving: Contacts | None) -> Segment:
        """A joint move putting the gripper at ``target``'s position, turned any way."""

        def plan(positions: np.ndarray) -> Any:
            guard = self.guard(arm, leaving)
            task = FrameTask(gripper, self.to_base(target), orientation_cost=0.0)
            result = self.clear_solution(arm, task, positions, guard)
            if not result.success:
                raise NodeFailure(f"retract: unreachable with the {arm} arm ({result.reason})")
            goal = pin.SE3(frame_pose(self, gripper, result.positions).rotation, target.translation)
            return self.path_to(arm, gripper, goal, positions, result.positions, guard, "retract",
                                SPEED["velocity_scale"])

        return Segment("retract", plan, contacts=leaving)


#: How far an arm in the way of something beside it is raised before it parks (m).
PARK_RISE_M = 0.12


class ParkArms(MotionLeaf):
    """Bring arms to the thesis' park posture (by default the arms that hold nothing)."""

    NODE_TYPE = "park_arms"
    PARAMS = (Param("arms", "str", "free", "left, right, both, or free: those holding nothing",
                    choices=("left", "right", "both", "free")),)

    def segments(self) -> list[Segment]:
        world = self.world
        choice = self.value("arms")
        arms = {"both": ["left", "right"], "left": ["left"], "right": ["right"]}.get(
            choice, [a for a in ("left", "right") if world.holding(a) is None])

        what = f"park {', '.join(arms) or 'no'} arm"

        def plan(positions: np.ndarray) -> Any:
            goal = self.robot.parked(positions, arms)
            if np.allclose(goal, positions):
                return None
            straight = joint_motion(self.robot, positions, goal, velocity_scale=SPEED["velocity_scale"])
            guard = self.guard(arms)
            check = guard.check(straight.positions, deepest=True)
            if check.collision is None:
                return self._checked(straight, check, guard)
            # in the way of something beside it (a held knife): one arm at a time, each
            # straight up first
            pieces, start = [], positions
            for arm in arms:
                pieces += self._up_and_park(arm, start, goal, what)
                start = pieces[-1].final
            trajectory = concatenate(pieces)
            again = guard.check(trajectory.positions)
            if again.collision is not None:
                raise NodeFailure(f"{what}: {check.collision.describe()}")
            return self._checked(trajectory, again, guard)

        return [Segment(what, plan)]

    def _up_and_park(self, arm: str, start: np.ndarray, parked: np.ndarray, what: str) -> list:
        """``arm`` from ``start`` to its joints in ``parked``, clear of everything: from where it
        is or after a first straight move of the gripper (turned any way: it holds nothing, and
        an arm at a joint limit can still move so) up by PARK_RISE_M, up and back towards the
        base, back, or to over where the hand parks; then in joint space, all joints at once or
        in stages (the shoulder's lift last or first: a straight joint move can swing the hand
        down through a worktop it starts above); else a path a sampling planner found. The first
        clear way; NodeFailure naming what the direct way meets."""
        kin, mask, gripper = self.robot, self.arm_mask(arm), self.gripper(arm)
        guard = self.guard(arm)
        here = frame_pose(self, gripper, start)
        back = self.world.base.translation - here.translation
        back[2] = 0.0
        back /= max(float(norm(back)), 1e-9)
        up = np.array([0.0, 0.0, PARK_RISE_M])
        hand_parked = frame_pose(self, gripper, np.where(mask, parked, start))
        points = [here.translation + offset for offset in
                  (up, PARK_RISE_M * back + up / 2, 2 * PARK_RISE_M * back + up, 2 * PARK_RISE_M * back)]
        points.append(hand_parked.translation + up)
        lift = np.zeros_like(mask)
        lift[kin.joint_index(PR2_ARM_JOINTS[arm][1])] = True

        def aways():
            yield []
            tasks = [FrameTask(gripper, self.to_base(pin.SE3(here.rotation, point)), orientation_cost=0.0)
                     for point in points]
            # the hand straight to where and as it parks: the joints left to move are the elbow's
            tasks.append(FrameTask(gripper, self.to_base(hand_parked)))
            for task in tasks:
                try:
                    yield [cartesian_motion(kin, start, {gripper: task}, active=mask, avoid=guard.constraints,
                                            **SPEED)]
                except MotionError:
                    continue

        def staged(q: np.ndarray) -> Any:
            for first in (None, mask & ~lift, lift):
                pieces, at = [], q
                for joints in ([first] if first is not None else []) + [mask]:
                    goal = np.where(joints, parked, at)
                    pieces.append(joint_motion(kin, at, goal, velocity_scale=SPEED["velocity_scale"]))
                    at = goal
                yield pieces

        direct = None
        for away in aways():
            for pieces in staged(away[-1].final if away else start):
                check = guard.check(concatenate(away + pieces).positions)
                if check.collision is None:
                    return away + pieces
                direct = direct or check.collision
        # a hand at the end of the reach, low over the worktop beside what it put down: every
        # staged joint move swings it through one or the other; a sampled path goes round
        sampled = self._sampled(arm, start, np.where(mask, parked, start), guard, SPEED["velocity_scale"])
        if sampled is not None:
            return [sampled]
        raise NodeFailure(f"{what}: {direct.describe()}")


class _PlaceWays(NamedTuple):
    """How ``place`` puts a held object down at one spot: the way over it, down, and back up."""

    over: Callable[[np.ndarray], JointTrajectory]
    put: Segment
    retract: Segment


class Place(MotionLeaf):
    """Put a held object back down where it was picked up (or at ``at``, on the same worktop),
    and let go; when no arm motion puts it down where it was taken, 5 or 10 cm beside that
    (the food it cut lying too near), clear of everything else on the worktop."""

    NODE_TYPE = "place"
    PARAMS = (ARM, Param("at", "xy", None, "where to put it down instead: [x, y] on the worktop it was taken "
                         "from, usually \"{target_at}\" (null: where it was taken)"))

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        name = world.holding(arm)
        if name is None:
            raise NodeFailure(f"the {arm} gripper holds nothing to place")
        start = self.memory.picked_from.get(name)
        held = self.memory.grasps.get(arm)
        if start is None or held is None or held.name != name:
            raise NodeFailure(f"the {arm} gripper holds the {name}, which it did not pick up: no place to put it back")
        at = self.value("at")
        if at is not None:
            start = pin.SE3(start.rotation, np.array([float(at[0]), float(at[1]), start.translation[2]]))
        gripper = self.gripper(arm)
        surface = surface_under(self, start)
        down = putting_down(arm, name, surface)
        what = f"to above where the {name} goes"

        def let_go() -> None:
            let_go_of(self, arm, name)

        def ways_at(spot: pin.SE3) -> _PlaceWays:
            grasp = spot * held.in_gripper.inverse()
            # from as high as the arm reaches over the place, down to it (lower when no arm
            # configuration that high goes straight down)
            aboves = [pin.SE3(grasp.rotation, grasp.translation + [0, 0, height]) for height in PLACE_HEIGHTS_M]
            reached = [pose for pose in aboves if gripper_reach(self, arm, pose).success] or aboves[:1]
            put = Segment(f"put the {name} down", self.line_to(arm, gripper, grasp, "place", down).plan, let_go,
                          contacts=down)
            # over it in an arm configuration the way to which is clear (a held knife swung
            # through its own forearm on the straight joint move) and from which the way down
            # is straight; the way back up is to the height it came down from
            came_from: list[pin.SE3] = []

            def from_above(pose: pin.SE3) -> Segment:
                move = self.move_above(arm, gripper, pose, put, what)

                def plan(positions: np.ndarray) -> JointTrajectory:
                    trajectory = move.plan(positions)
                    came_from.append(pose)
                    return trajectory

                return Segment(what, plan)

            over = first_that_plans([from_above(pose) for pose in reached])

            def back_up(positions: np.ndarray) -> JointTrajectory:
                return self.line_or_move(arm, gripper, came_from[-1], "retract", closing_on(arm, name)).plan(positions)

            return _PlaceWays(over, put, Segment("retract", back_up, contacts=closing_on(arm, name)))

        def spots() -> Any:
            # where it was taken, else a few centimetres beside it (the food it cut lies too near)
            yield start
            if at is None:
                yield from spots_beside(self, name, start, surface)

        chosen: list[_PlaceWays] = []

        def over_a_spot(positions: np.ndarray) -> JointTrajectory:
            first = None
            for k, spot in enumerate(spots()):
                ways = ways_at(spot)
                try:
                    trajectory = ways.over(positions)
                except NodeFailure as problem:
                    first = first or problem
                    continue
                chosen.append(ways)
                if k > 0:
                    moved = float(norm(spot.translation[:2] - start.translation[:2]))
                    self.done = f"the {name} put down {moved * 100:.0f} cm beside where it was taken"
                return trajectory
            raise first

        return [
            Segment(what, over_a_spot),
            Segment(f"put the {name} down", lambda positions: chosen[-1].put.plan(positions), let_go, contacts=down),
            Segment("retract", lambda positions: chosen[-1].retract.plan(positions), contacts=closing_on(arm, name)),
        ]


class Release(Leaf):
    """Open the gripper: what it held stays where it is."""

    NODE_TYPE = "release"
    PARAMS = (ARM,)

    def update(self) -> Status:
        name = self.context.world.release(self.value("arm"))
        if name is not None:
            self.memory.let_go[self.value("arm")] = name
        self.feedback_message = f"released the {name}" if name else "held nothing"
        return Status.SUCCESS


class Holding(Leaf):
    """Succeed when the gripper holds the object (what its fingers tell the robot): the check
    before a recovery picks a dropped tool up again."""

    NODE_TYPE = "holding"
    CONDITION = True
    PARAMS = (ARM, OBJECT)

    def update(self) -> Status:
        arm, thing = self.value("arm"), self.value("object")
        held = self.context.world.holding(arm)
        self.feedback_message = f"the {arm} gripper holds {'the ' + held if held else 'nothing'}"
        return Status.SUCCESS if held == thing else Status.FAILURE


CUTTING_LEAVES = (Detect, ResolveCut, ResolvePickUp, PickUp, Hold, Approach, SliceDown, SliceUp, Retract, ParkArms, Place, Release,
                  Holding)
