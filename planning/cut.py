"""Where to stand and how to cut (``resolve_cut``'s planner): the knife arm, the end the other
hand holds, the slice plan, and the place or places to stand, each checked as the motions
will go (every key pose reached, both arms rehearsed where the plan puts them together).

From where the robot stands first, then from one place along the worktop for everything, then
from one place for the knife and one for the cut; or, asked to, with the food put nearer an
edge first. A search's working notes (the knife's ways in, already checked, and the food as a
few looks saw it) are kept on the :class:`CutSearch` for the one search it makes; what each
check found comes back from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES
from cutpour.kinematics.collision import SAFETY_MARGIN_M, TOUCH
from cutpour.kinematics.reproducible import matmul

from cutpour.plans import SlicePlan

from .arm import PATH_TOLERANCE_M, SPEED
from .cut_geometry import blade_target, handle_to_robot, hold_grasp, slice_height
from .failure import NodeFailure
from .grasps import edge_pose, pickup_poses, pregrasp_height, top_pickup, width_across, LIFT_M, PLACE_HEIGHTS_M
from .poses import down_pose
from .reach import gripper_reach, looked_at, scene_object
from .scene import BLADE_ABOVE_SURFACE_M, SURFACE_TOUCH_M, Guard, Rehearsal, surface_under
from .spots import NEARER_SPOTS_TRIED, spots_to_move_to
from .standing import (SHOULDER_REACH_M, first_place, from_shoulders, from_the_nearest, stand_candidates, stand_value,
                       within_reach)

if TYPE_CHECKING:
    from cutpour.kinematics import RobotModel
    from cutpour.files.knowledge import CutKnowledge
    from cutpour.robot_interface import Seen

    from .state import PlanningState

__all__ = ["CutChoice", "FoodMove", "CutSearch", "SLICING_SPEED", "FINGER_HALF_WIDTH_M"]

#: The blade's speed through the food (m/s).
SLICING_SPEED = 0.08
#: How far the PR2's finger links reach to either side of the plane they close in (m, their
#: collision hulls: 55 mm wide).
FINGER_HALF_WIDTH_M = 0.0275
#: From how many places (besides where the robot stands) per arm a food too far in for any
#: cut is tried to be moved nearer (at NEARER_SPOTS_TRIED spots).
FOOD_MOVER_PLACES_TRIED = 6
#: Arm configurations tried besides the rehearsed one for a straight line down (the cut down
#: over a slice, the way in to a grasp, a put-down), and the seed they are drawn with
#: (reproducible).
CUT_DOWN_RESTARTS = 3
CUT_DOWN_SEED = 13


@dataclass(frozen=True)
class CutChoice:
    """What a cut's search chose: where to stand for the cut and to take the knife (x, y,
    yaw), whether that is where the robot stands, the tool, the arms, where along the food the
    hand holds (m) and the slice plan (one entry per slice: index, of, at, turned, and the
    knife arm's joints over the first and last), for slices ``thickness`` m thick."""

    stand: np.ndarray
    knife_stand: np.ndarray
    here: bool
    tool: str
    knife_arm: str
    hold_arm: str
    hold_x: float
    slices: list[SlicePlan]
    thickness: float


@dataclass(frozen=True)
class FoodMove:
    """Where the food goes nearer an edge first (``spot``, world x, y, z), the arm that moves
    it and where the robot stands to (x, y, yaw)."""

    arm: str
    stand: np.ndarray
    spot: np.ndarray


@dataclass(frozen=True)
class _Checked:
    """What the check of one assignment found when every key pose was reached: the knife's
    grasp, the knife arm's joints as it lifts the knife (None where that was not checked) and
    its joints over the first and the last slice, by index, that the straight cut down was
    found from."""

    grasp: pin.SE3
    lifted: np.ndarray | None
    over_joints: dict[int, list[float]]


class CutSearch:
    """One cut's search, on the robot's own kinematic model."""

    def __init__(self, robot: RobotModel):
        self.robot = robot

    def search(self, state: PlanningState, food: Seen, cut: CutKnowledge, thickness: float, choices: list[str],
               tool: str, moving: bool) -> CutChoice:
        """The place or places, the arms and the slice plan: from here first,
        then (``moving``) from one place along the worktop, then from one for the knife and
        one for the cut; else NodeFailure with why not."""
        world = state.senses
        self._ways_in: dict[tuple, str | None] = {}  # the knife's way in, by arm, place and grasp, in this world
        knife_at = world.detect(tool).translation
        food_at = world.detect(food.name).translation
        # the slices are planned from a few looks at the food, taken once for every place and
        # arm tried
        self._food_seen = looked_at(world, food.name)
        candidates = stand_candidates(state, [food_at, knife_at])
        if not moving:
            candidates = candidates[:1]
        place = first_place(state, candidates, [food_at, knife_at],
                            lambda there: self._assign(there, food, cut, thickness, choices, tool))
        if place.stand is not None:
            stand = knife_stand = place.stand  # one place for all
            found = place.found
        else:
            two = self._two_places(state, food, cut, thickness, choices, tool, food_at, knife_at) if moving else None
            if two is None and not moving:
                raise NodeFailure("; ".join(place.here_reasons))
            if two is None:
                raise NodeFailure("; ".join(place.here_reasons) + "; and from no place to stand along the worktop"
                                  + from_the_nearest(state, place.nearest, candidates,
                                                     {food.name: food_at, tool: knife_at})
                                  + ", nor "
                                  f"from one for the {tool} and one for the {food.name}")
            stand, knife_stand, found = two
        arm, plan, turned, checked = found
        hold_arm, hold_x, points = plan
        # over the first and the last slice: the knife arm's joints the straight cut down was
        # found from (approach starts its search there)
        return CutChoice(stand, knife_stand, stand is candidates[0], tool, arm, hold_arm, float(hold_x),
                         [SlicePlan(i + 1, len(points), p, turned, checked.over_joints.get(i + 1))
                          for i, p in enumerate(points)], thickness)

    def move_food(self, state: PlanningState, food: Seen, cut: CutKnowledge, thickness: float, choices: list[str],
                  tool: str) -> tuple[CutChoice, FoodMove]:
        """Where to put the food nearer an edge (the nearest spot first, NEARER_SPOTS_TRIED
        of them), from which place and with which free arm it can be taken and put there, such
        that a cut is found with it there (as ``move`` would find it, written again once it is
        there); else NodeFailure with why not at each spot."""
        world = state.senses
        knife_at = world.detect(tool).translation
        stands = stand_candidates(state, [knife_at], side_to=tuple(choices))
        if not any(within_reach(state, stand, [knife_at]) for stand in stands):
            closest = min((from_shoulders(state, stand, knife_at) for stand in stands), default=math.inf)
            raise NodeFailure(f"the {tool} is out of reach from every place to stand at its worktop (at best "
                              f"{closest:.2f} m from a shoulder; an arm reaches {SHOULDER_REACH_M:.2f} m): "
                              f"moving the {food.name} nearer an edge would not help")
        at, spots = spots_to_move_to(state, food)
        arms = [a for a in ("right", "left") if world.holding(a) is None]
        reasons = []
        for spot in spots[:NEARER_SPOTS_TRIED]:
            moved = pin.SE3(at.rotation, spot)
            where = f"at [{spot[0]:.2f}, {spot[1]:.2f}]"
            mover = self._mover(state, arms, food, at, moved)
            if isinstance(mover, str):
                reasons.append(f"{where}: {mover}")
                continue
            try:
                found = self.search(state.with_object_moved(food.name, moved), food, cut, thickness, choices, tool, True)
            except NodeFailure as why:
                reasons.append(f"{where}: no cut from anywhere ({why})")
                continue
            return found, FoodMove(*mover, spot)
        raise NodeFailure(f"no cut with the {food.name} moved nearer an edge: " + "; ".join(reasons))

    def _mover(self, state: PlanningState, arms: list[str], food: Any, at: pin.SE3, moved: pin.SE3) -> tuple[str, np.ndarray] | str:
        """The arm and the place to stand at (here first, then the nearest along the worktop,
        facing it or with that arm's side to it) from which the food at ``at`` can be taken from
        above and put down at ``moved`` (:meth:`_cannot_move`); else why not from the nearest
        place tried."""
        ends = [at.translation, moved.translation]
        why = "no place to stand along the worktop has both in reach"
        for arm in arms:
            stands = [s for k, s in enumerate(stand_candidates(state, ends, side_to=(arm,)))
                      if k == 0 or within_reach(state, s, ends, arm)]
            for stand in stands[:FOOD_MOVER_PLACES_TRIED + 1]:
                problem = self._cannot_move(state.standing_at(stand), arm, food, at, moved)
                if problem is None:
                    return arm, stand
                why = f"with the {arm} arm from {stand_value(stand).xy}: {problem}"
        return why

    def _cannot_move(self, state: PlanningState, arm: str, food: Any, at: pin.SE3, moved: pin.SE3) -> str | None:
        """Why ``arm`` cannot take the food from above and put it down at ``moved`` as pick_up
        and place go, from where the robot (as it sees itself) stands: straight down to the
        grasp from over it, and straight down to the spot from over it at one of
        PLACE_HEIGHTS_M, each from a configuration clear of everything (None: it can)."""
        above, grasp, _ = pickup_poses(state, arm, food, at)
        put = pin.SE3(grasp.rotation, grasp.translation + (moved.translation - at.translation))
        surface = surface_under(state, at)
        floors = {(f"{arm} gripper", food.name): TOUCH}
        if surface is not None:
            floors[(f"{arm} gripper", surface)] = floors[(food.name, surface)] = SURFACE_TOUCH_M

        with Rehearsal(state, {}, {}, floors) as rehearsal:
            problem = self._cannot_go_down(state, rehearsal, arm, above, grasp, f"the {food.name}")
        if problem is not None:
            return problem
        held = {arm: (food.name, grasp.actInv(at))}
        with Rehearsal(state, held, {arm: width_across(food, at, grasp)}, floors) as rehearsal:
            for height in PLACE_HEIGHTS_M:
                over = pin.SE3(put.rotation, put.translation + np.array([0.0, 0.0, height]))
                problem = self._cannot_go_down(state, rehearsal, arm, over, put, "where it goes")
                if problem is None:
                    return None
        return problem

    def _cannot_go_down(self, state: PlanningState, rehearsal: Rehearsal, arm: str, start: pin.SE3, goal: pin.SE3, what: str) -> str | None:
        """Why the gripper cannot go straight from ``start`` down to ``goal`` (a grasp's way in,
        a put-down), as pick_up and place go, from a configuration over it clear of everything
        (:meth:`_down_from`); None: it can."""
        reached = gripper_reach(state, arm, start)
        if not reached.success:
            return f"cannot reach over {what} ({reached.position_error_m * 1000:.0f} mm short)"
        over = rehearsal.clear_pose(arm, start, reached.positions)
        if over is None:
            return f"no arm configuration over {what} is clear"
        found, why = self._down_from(state, rehearsal, arm, start, goal, over)
        return None if found is not None else \
            f"cannot go straight down to {what} ({why or 'no clear arm configuration'})"

    def _down_from(self, state: PlanningState, rehearsal: Rehearsal, arm: str, start: pin.SE3, goal: pin.SE3, at: np.ndarray,
                   **line: Any) -> tuple[np.ndarray | None, str | None]:
        """The configuration the gripper goes straight from ``start`` down to ``goal`` from,
        kept off what it meets (``line``: the motion's options, a slice's speed): ``at`` (as
        rehearsed) or one of a few others over the same pose (:meth:`Rehearsal.going_on`);
        (None, why not, if known) when there is none."""
        robot, base = self.robot, state.senses.base
        mask, frame = robot.joint_mask(PR2_ARM_JOINTS[arm]), PR2_GRIPPER_FRAMES[arm]

        def go(positions: np.ndarray, guard: Guard) -> None:
            guard.line(robot, positions, {frame: base.actInv(goal)}, active=mask,
                       **{**SPEED, "path_tolerance_m": PATH_TOLERANCE_M, **line})

        found, first = rehearsal.going_on(arm, start, at, go, CUT_DOWN_RESTARTS, CUT_DOWN_SEED)
        return found, (first.reason if first is not None else None)

    def _assign(self, state: PlanningState, food: Any, cut: Any, thickness: float, choices: list[str], tool: str, knife: bool = True,
                cutting: bool = True, knife_grasp: pin.SE3 | None = None) -> tuple[tuple | None, list[str]]:
        """The knife arm, the plan, the blade's way round and what the check of them found (the
        knife's grasp, its lift, the joints over the first and last slice: :class:`_Checked`)
        that work from where the robot (as it sees itself) stands, for the knife's grasp and/or
        the cut (with the knife taken by ``knife_grasp``, when known); else None and why not,
        per arm."""
        reasons = []
        natural = handle_to_robot(state.senses, food)
        for arm in choices:
            # the end on the holding arm's side first, then the other; the knife's handle
            # towards the robot first, then away
            # (the knife alone is taken the same way whatever the plan)
            for far_end in (False, True) if cutting else (False,):
                plan = self._plan(state, food, cut, thickness, arm, tool, far_end)
                for turned in (natural, not natural) if cutting else (natural,):
                    problem = self._unreachable(state, food, scene_object(state, tool), arm, plan, turned, knife, cutting,
                                                knife_grasp)
                    if isinstance(problem, _Checked):
                        return (arm, plan, turned, problem), reasons
            reasons.append(problem)
        return None, reasons

    def _two_places(self, state: PlanningState, food: Any, cut: Any, thickness: float, choices: list[str], tool: str,
                    food_at: np.ndarray, knife_at: np.ndarray) -> tuple | None:
        """No one place has the knife and the cut in reach: the nearest place for the cut, and
        from there the nearest place the same arm takes the knife at (knife first, then the
        cut). None when there are no two such places."""
        # per arm: facing the worktop, then that arm's side to it (to reach further in)
        knife_stands = {arm: [s for s in stand_candidates(state, [knife_at], side_to=(arm,))[1:]
                              if within_reach(state, s, [knife_at], arm)] for arm in choices}
        takes: dict[tuple[int, str], tuple | None] = {}  # by knife stand and arm: the same for every cut stand

        def taken(k: int, arm: str) -> tuple | None:
            if (k, arm) not in takes:
                took, _ = self._assign(state.standing_at(knife_stands[arm][k]), food, cut, thickness, [arm], tool,
                                       cutting=False)
                takes[k, arm] = took
            return takes[k, arm]

        for stand in stand_candidates(state, [food_at])[1:]:
            if not within_reach(state, stand, [food_at]):
                continue
            found, _ = self._assign(state.standing_at(stand), food, cut, thickness, choices, tool, knife=False)
            if found is None:
                continue
            arm = found[0]
            for k, knife_stand in enumerate(knife_stands[arm]):
                took = taken(k, arm)
                if took is None:
                    continue
                # the knife sits in the hand as it was taken there: the cut checked with it
                there = state.standing_at(stand)
                problem = self._unreachable(there, food, scene_object(there, tool), arm, found[1], found[2], knife=False,
                                            knife_grasp=took[3].grasp, knife_lifted=took[3].lifted)
                if isinstance(problem, _Checked):
                    return stand, knife_stand, (*found[:3], problem)
        return None

    def _plan(self, state: PlanningState, food: Any, cut: Any, thickness: float, arm: str, tool: str, far_end: bool = False
              ) -> tuple[str, float, list]:
        """Which arm holds where, and the cut points (world), when ``arm`` takes the knife: the
        holding hand at the end on its side (``far_end``: the other one)."""
        world = state.senses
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
        blade = float(np.min(scene_object(state, tool).half))
        keep_out = FINGER_HALF_WIDTH_M + blade + SAFETY_MARGIN_M
        xs = [x for x in xs if abs(x - hold_x) >= keep_out and abs(x) < half[0] - 0.004]
        if not xs:
            raise NodeFailure(f"the {food.name} is too short for {thickness * 1000:.0f} mm slices")
        # cut points in the world: the held food does not move, but each cut changes its body
        points = [(pose * np.array([x, 0.0, 0.0])).round(6).tolist() for x in xs]
        return hold_arm, float(hold_x), points

    def _unreachable(self, state: PlanningState, food: Any, tool: Any, arm: str, plan: tuple, turned: bool, knife: bool = True,
                     cut: bool = True, knife_grasp: pin.SE3 | None = None, knife_lifted: np.ndarray | None = None
                     ) -> str | _Checked:
        """Why this assignment of arms cannot do the cut, or what its check found when every
        key pose is reachable (:class:`_Checked`): the knife's grasp (``knife``: the one pick_up
        takes), and the hold and the blade down at every slice and over the first and the last
        (``cut``), the knife held as ``knife_grasp`` (default: taken straight from above) or as
        it was just checked; then the two arms together (:meth:`_clash`), the knife arm as it
        lifted the knife (``knife_lifted``, or as just checked)."""
        world = state.senses
        hold_arm, hold_x, points = plan
        knife_pose = world.detect(tool.name)
        if knife:
            grasp = top_pickup(state, arm, tool, knife_pose)
        else:
            grasp = knife_grasp if knife_grasp is not None else top_pickup(state, arm, tool, knife_pose, reach=False)
        lifted_at = None
        edge_in_gripper = grasp.actInv(knife_pose * edge_pose(tool))
        # the grasps and the ways in to them (from above: the pick-up's and the hold's)
        way_in = pin.SE3(grasp.rotation, grasp.translation - pregrasp_height(tool) * grasp.rotation[:, 0])
        checks = [(arm, grasp, f"the {tool.name}"), (arm, way_in, f"the way to the {tool.name}")] if knife else []
        if cut:
            hold, hold_above = hold_grasp(state, hold_arm, food, world.detect(food.name), hold_x)
            checks.append((hold_arm, hold, f"the {food.name}'s end"))
            checks.append((hold_arm, hold_above, f"the way to the {food.name}'s end"))
            # every slice down, and over the first and the last
            for k, point in enumerate(points):
                for height in ("slice_down", "slice_up") if k in (0, len(points) - 1) else ("slice_down",):
                    blade = blade_target(world, food, np.array(point), slice_height(food, height), turned)
                    checks.append((arm, blade * edge_in_gripper.inverse(), f"slice {k + 1}"))
        reached = []
        for who, target, what in checks:
            result = gripper_reach(state, who, target)
            if not result.success:
                return f"the {who} arm cannot reach {what} ({result.position_error_m * 1000:.0f} mm short)"
            reached.append((who, what, target, result.positions))
        if knife:
            lifted = pin.SE3(grasp.rotation, grasp.translation + [0.0, 0.0, LIFT_M])
            result = gripper_reach(state, arm, lifted)
            if not result.success:
                return f"the {arm} arm cannot lift the {tool.name} ({result.position_error_m * 1000:.0f} mm short)"
            lifted_at = result.positions
            problem = self._cannot_go_in(state, arm, tool, knife_pose, way_in, grasp)
            if problem is not None:
                return f"the {arm} arm {problem}"
        if not cut:
            return _Checked(grasp, lifted_at, {})
        over = self._clash(state, food, tool, arm, hold_arm, grasp.actInv(knife_pose), reached,
                           lifted_at if knife else knife_lifted)
        return over if isinstance(over, str) else _Checked(grasp, lifted_at, over)

    def _cannot_go_in(self, state: PlanningState, arm: str, tool: Any, knife_pose: pin.SE3, way_in: pin.SE3, grasp: pin.SE3) -> str | None:
        """Why the gripper cannot go straight down from ``way_in`` to the knife's ``grasp``, as
        pick_up goes (:meth:`_cannot_go_down`); None: it can. Once per place, arm and grasp:
        the plans tried from one place share the knife's take."""
        base = state.senses.base
        key = (arm, *np.round(base.translation, 4), *np.round(base.rotation[:2, 0], 4), *np.round(grasp.translation, 4),
               *np.round(grasp.rotation.ravel(), 4))
        if key not in self._ways_in:
            floors = {(f"{arm} gripper", tool.name): TOUCH}
            surface = surface_under(state, knife_pose)
            if surface is not None:
                floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
            with Rehearsal(state, {}, {}, floors) as rehearsal:
                self._ways_in[key] = self._cannot_go_down(state, rehearsal, arm, way_in, grasp, f"the {tool.name}")
        return self._ways_in[key]

    def _clash(self, state: PlanningState, food: Any, tool: Any, arm: str, hold_arm: str, knife_in_gripper: pin.SE3,
               reached: list[tuple[str, str, pin.SE3, np.ndarray]], lifted: np.ndarray | None
               ) -> str | dict[int, list[float]]:
        """Why the arms would collide where the plan puts both at once: the food held while the
        other hand has just lifted the knife (``lifted``, when known), and each slice with the
        food held; a configuration that collides is solved again around it. When clear: the
        knife arm's joints over the first and the last slice (by index) the cut down goes from."""
        world = state.senses
        kin = self.robot
        knife_mask = kin.joint_mask(PR2_ARM_JOINTS[arm])
        start = world.joint_positions().copy()
        if lifted is not None:
            start[knife_mask] = lifted[knife_mask]
        surface = surface_under(state, world.detect(food.name))
        floors = {(f"{hold_arm} gripper", food.name): TOUCH, (tool.name, food.name): TOUCH,
                  (f"{arm} gripper", tool.name): TOUCH}
        if surface is not None:
            # as every motion allows (cutpour.planning.scene): the fingers of both, on the surface
            floors[(f"{hold_arm} gripper", surface)] = floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
            floors[(tool.name, surface)] = BLADE_ABOVE_SURFACE_M
        food_pose, knife_pose = world.detect(food.name), world.detect(tool.name)
        widths = {arm: width_across(tool, knife_pose, knife_pose * knife_in_gripper.inverse()),
                  hold_arm: width_across(food, food_pose, down_pose(food_pose.translation, food_pose.rotation[:, 1]))}
        with Rehearsal(state, {arm: (tool.name, knife_in_gripper)}, widths, floors) as rehearsal:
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
            previous, slices, over_joints = holding, [], {}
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
                    cut_from, why = self._down_from(state, rehearsal, arm, up, down, at, linear_speed=SLICING_SPEED)
                    if cut_from is None:
                        return (f"the knife at {what}, the {food.name} held: no straight cut down "
                                f"({why or 'no clear arm configuration over it'})")
                    over_joints[int(what.split()[1])] = cut_from[kin.joint_mask(PR2_ARM_JOINTS[arm])].round(5).tolist()
        return over_joints


