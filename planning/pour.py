"""Where to stand and how to pour (``resolve_pour``'s planner): the arm, the side of the target,
the tilt, the place to pour from and the place to take the source at, the torso's height, or
where to put a target out of reach first; each checked as the motions will go (every key pose
reached, the way in to the grasp straight, the tip that empties the source followed from the
tilt-approach, both arms rehearsed where the plan puts them together).

From where the robot stands first, then from each place along the worktop, then from a place
to take the source at and another to pour from; with the torso at its top when only that lets
the source be emptied; a pour that cannot empty the source when none can and it is allowed.
What each check found comes back from it (:class:`_PourChecked`); the search's mode (whether
the pour must empty the source, whether only pours that cannot were found) is kept on the
:class:`PourSearch` for the one search it makes; what it chose is a :class:`PourChoice`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES
from cutpour.kinematics.base_motion import base_placement
from cutpour.kinematics.collision import TOUCH
from cutpour.kinematics.reproducible import matmul, norm
from cutpour.plans import BeadCounts, PourPlan, Stand

from .arm import PATH_TOLERANCE_M, SPEED
from .failure import NodeFailure
from .pour_geometry import (ABOVE_TILT_APPROACH_M, AWAY_GRASP_MAX_TURN_DEG, EMPTYING_RESTARTS, EMPTYING_SEED, LIFT_M,
                            MOVER_PLACES_TRIED, POUR_PLACES_TRIED, SIDES, TAKE_PATH_SAMPLES, TAKE_PLACES_TRIED,
                            TAKE_RESTARTS, TAKE_SEED, PourAsk, beside_target, fingers_clear, follow, lip_in_source,
                            lip_pose, pour_lines, pour_turn, side_direction, side_pickup, tilt_waypoints, tilted)
from .reach import gripper_reach, held_pose, reach_each
from .scene import Guard, Rehearsal
from .spots import NEARER_SPOTS_TRIED, spots_to_move_to
from .standing import first_place, from_shoulders, stand_candidates, stand_value, within_reach
from .torso import TORSO_TOLERANCE_M, torso_height, torso_top

if TYPE_CHECKING:
    from cutpour.kinematics import RobotModel

    from .state import PlanningState

__all__ = ["PourChoice", "PourSearch"]

@dataclass(frozen=True)
class PourChoice:
    """What a pour's search chose: the arm, whether it holds the source already, the pour's
    plan, where to pour from and where to take the source at, the torso's height for it (None
    when the search was for a target's new place, which is planned again once it is there),
    and what the search says of it."""

    pour_arm: str
    held: bool
    pour: PourPlan
    stand: Stand
    source_stand: Stand
    torso: float | None
    said: str


@dataclass(frozen=True)
class _PourChecked:
    """What the check of one arm and side found when every key pose was reached: the way the
    grasp points as the source is taken (before the base turns), the arm's joints over the
    source's way in (None: the source was held), its joints over the tilt-approach from which
    the pour (and the tip that empties it) goes, and the turn of the source in the hand (deg)."""

    take_direction: np.ndarray
    take_joints: np.ndarray | None
    above_joints: np.ndarray
    turn_deg: float


class PourSearch:
    """One pour's search, on the robot's own kinematic model: ``extra_deg`` how far past the
    pour's angle the source may have to tip to be emptied; ``allow_short`` and ``raise_torso``
    as resolve_pour's parameters say."""

    def __init__(self, robot: RobotModel, extra_deg: float, allow_short: bool, raise_torso: bool):
        self.robot, self._extra_deg, self.allow_short, self.raise_torso = robot, extra_deg, allow_short, raise_torso
        self._chosen: dict[str, Any] = {}  # what the search chose, by resolve_pour's output
        self.said = ""

    def _chose(self, key: str, value: Any) -> None:
        self._chosen[key] = value

    def choice(self) -> PourChoice:
        """What the last search that found a pour chose."""
        chosen = self._chosen
        return PourChoice(chosen["pour_arm"], chosen["held"], chosen["pour"], chosen["stand"], chosen["source_stand"],
                          chosen.get("torso"), self.said)

    def search(self, state: PlanningState, ask: PourAsk, candidates: list[np.ndarray], points: list[np.ndarray],
               moving: bool, taken_at: np.ndarray | None) -> tuple[list[str] | None, tuple | None]:
        """:meth:`_search` for a pour that can empty the source; with ``raise_torso``, for one with
        the torso at its top; for one that cannot, when there is no other and ``allow_short``
        lets it (at the torso's height, else at its top). The torso's height for the pour is
        chosen (``torso``)."""
        now = torso_height(state)
        self._must_empty, self._tips_short = True, False
        here_reasons, nearest = self._search(state, ask, candidates, points, moving, taken_at)
        short, short_top = self._tips_short, False
        top = torso_top(self.robot)
        # the arm reaches the tilt, not the tip past it that empties the source (its wrist at
        # the end of its flex, the arm raised high), or, where the robot is to stay, not even
        # the tilt: the shoulder higher may let it
        if (here_reasons is not None and self.raise_torso and now < top - TORSO_TOLERANCE_M
                and (short or len(candidates) == 1)):
            self._tips_short = False
            raised, _ = self._search(state.with_torso_at(top), ask, candidates, points, moving, taken_at)
            short_top = self._tips_short
            if raised is None:
                return self._torso_raised(top)
        if here_reasons is not None and (short or short_top) and self.allow_short:
            # only pours that cannot tip the source far enough to empty it: better one of them
            # than none (what is left in the source is measured after)
            self._must_empty = False
            if short:
                here_reasons, nearest = self._search(state, ask, candidates, points, moving, taken_at)
            else:
                raised, _ = self._search(state.with_torso_at(top), ask, candidates, points, moving, taken_at)
                if raised is None:
                    return self._torso_raised(top)
        if here_reasons is None:
            self._chose("torso", round(now, 4))
        return here_reasons, nearest

    def _torso_raised(self, height: float) -> tuple[None, None]:
        """The pour found with the torso raised to ``height``: written, and said."""
        self._chose("torso", round(height, 4))
        self.said += f", the torso raised to {height:.2f} m"
        return None, None

    def move_target(self, state: PlanningState, ask: PourAsk, where: np.ndarray) -> tuple[str, np.ndarray, np.ndarray]:
        """Where to put the target nearer an edge (the nearest spot first, NEARER_SPOTS_TRIED
        of them), from which place and with which free arm it can be taken and put there, such
        that a pour into it is found with it there (rehearsed in full, as ``move`` would)."""
        target = ask.target
        if ask.holder is not None:
            raise NodeFailure(f"the {ask.source.name} is held already: a target is moved nearer before it is taken")
        at, spots = spots_to_move_to(state, target)
        reasons: dict[int, str] = {}
        movers: dict[int, tuple[str, np.ndarray]] = {}
        short: list[int] = []  # spots with only pours that cannot empty the source
        found = None
        tried = range(min(len(spots), NEARER_SPOTS_TRIED))
        # a spot from which a pour can empty the source first; then, if allowed, one that cannot
        for emptying, ks in ((True, tried), (False, short if self.allow_short else [])):
            for k in list(ks):
                if k not in movers:
                    mover = self._mover(state, ask.arms, target, at, pin.SE3(at.rotation, spots[k]))
                    if isinstance(mover, str):
                        reasons[k] = mover
                        continue
                    movers[k] = mover
                why = self._pour_into_moved(state, ask, where, pin.SE3(at.rotation, spots[k]), emptying)
                if why is None:
                    found = k
                    break
                if emptying and self._tips_short:
                    short.append(k)
                reasons[k] = why
            if found is not None:
                break
        if found is not None:
            return movers[found] + (spots[found],)
        raise NodeFailure(f"no pour into the {target.name} moved nearer an edge: " + "; ".join(
            f"at [{spots[k][0]:.2f}, {spots[k][1]:.2f}]: {why}" for k, why in sorted(reasons.items())))

    def _pour_into_moved(self, state: PlanningState, ask: PourAsk, where: np.ndarray, moved: pin.SE3, emptying: bool) -> str | None:
        """Why no pour (one that can empty the source, if ``emptying``) is found from anywhere
        with the target at ``moved``; None when one is (written, as ``move`` writes it, to be
        planned again once the target is there)."""
        self._must_empty, self._tips_short = emptying, False
        there = state.with_object_moved(ask.target.name, moved)
        points = [where, moved.translation]
        why, _ = self._search(there, ask, stand_candidates(there, points), points, True, None)
        if why is None:
            return None
        return "no pour into it from anywhere" + (f" ({why[0]})" if why else "")

    def _mover(self, state: PlanningState, arms: list[str], target: Any, at: pin.SE3, moved: pin.SE3) -> tuple[str, np.ndarray] | str:
        """The arm and the place to stand at (here first, then the nearest along the worktop)
        from which the target at ``at`` can be taken from the side, lifted, and put down at
        ``moved``; else why not from the nearest place tried."""
        ends = [at.translation, moved.translation]
        stands = [s for k, s in enumerate(stand_candidates(state, ends)) if k == 0 or within_reach(state, s, ends)]
        why = "no place to stand along the worktop has both in reach"
        for stand in stands[:MOVER_PLACES_TRIED + 1]:
            there = state.standing_at(stand)
            for arm in arms:
                before, grasp, lifted = side_pickup(there.senses, target, at, None,
                                                    lambda pose: gripper_reach(there, arm, pose).success)
                taken = self._cannot_take(there, arm, target, [(f"the way to the {target.name}", before),
                                                               (f"the {target.name}", grasp),
                                                               (f"the {target.name} lifted", lifted)])
                problem = taken if isinstance(taken, str) else None
                if problem is None:
                    put = pin.SE3(grasp.rotation, grasp.translation + (moved.translation - at.translation))
                    over = pin.SE3(put.rotation, put.translation + np.array([0.0, 0.0, LIFT_M]))
                    _, problem = reach_each(there, arm, [("over where it goes", over), ("where it goes", put)])
                if problem is None:
                    return arm, stand
                why = f"with the {arm} arm from {stand_value(stand).xy}: {problem}"
        return why

    def _search(self, state: PlanningState, ask: PourAsk, candidates: list[np.ndarray], points: list[np.ndarray], moving: bool,
                taken_at: np.ndarray | None) -> tuple[list[str] | None, tuple | None]:
        """Choose (write) a place, arm and side: here first, then the other ``candidates``, then
        two places. (None, None) when written; else why not from here, and the nearest other
        place tried with why not there."""
        place = first_place(state, candidates, points, lambda there: self._sides(there, ask))
        if place.stand is not None:
            self._write_stands(ask, place.stand, place.stand if taken_at is None else taken_at, place.index > 0)
            return None, None
        here_reasons, nearest = place.here_reasons, place.nearest
        if moving and ask.holder is None:
            two = self._two_places(state, ask, points)
            if two is not None:
                self._write_stands(ask, *two, True)
                return None, None
        return here_reasons, nearest

    def _write_stands(self, ask: PourAsk, stand: np.ndarray, source_stand: np.ndarray, moved: bool) -> None:
        self._chose("stand", stand_value(stand))
        self._chose("source_stand", stand_value(source_stand))
        if moved:
            self.said += f", standing at {stand_value(stand).xy}"
            if not np.allclose(stand, source_stand):
                self.said += f" (the {ask.source.name} taken at {stand_value(source_stand).xy})"

    def _two_places(self, state: PlanningState, ask: PourAsk, points: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray] | None:
        """No one place has source and target in reach: a place to pour from (the nearest
        first, of those with the target in reach) and, for each side of the target, a place
        to take the source at with the same arm: the nearest from which it can be taken, lifted,
        and grasped from the side away from the target (no finger between them).
        None when there are no two such places."""
        where, at = points
        sides = [ask.side] if ask.side != "auto" else [s for s in SIDES if s != ask.avoided]
        takes = [t for t in stand_candidates(state, [where])
                 if within_reach(state, t, [where]) and self._takes(state, ask.arms, ask.source, t)]
        # the target nearest a shoulder first: the nearest to the robot along a long edge may
        # all have it at the end of the arm's reach
        pours = sorted((p for p in stand_candidates(state, [at])[1:] if within_reach(state, p, [at])),
                       key=lambda p: from_shoulders(state, p, at))
        for stand in pours[:POUR_PLACES_TRIED]:
            for candidate in sides:
                there = state.standing_at(stand)
                direction = side_direction(there.senses, candidate, there.senses.detect(ask.target.name))

                def away(take: np.ndarray) -> bool:
                    """Whether a grasp from there may be away from the target (see side_pickup),
                    the pour's direction as the base carries the grasp there: it turns with the
                    base on the way from ``take`` to ``stand``."""
                    toward = where[:2] - take[:2]
                    carried = base_placement(stand) * base_placement(take).inverse()
                    pointing = matmul(carried.rotation.T, direction)[:2]
                    cosine = float(matmul(toward, pointing)) / max(float(norm(toward) * norm(pointing)), 1e-9)
                    return cosine > math.cos(math.radians(AWAY_GRASP_MAX_TURN_DEG))

                for take in [t for t in takes if away(t)][:TAKE_PLACES_TRIED]:
                    found, _ = self._sides(state.standing_at(stand),
                                           dataclasses.replace(ask, side=candidate, avoided=None, holder=None),
                                           grasp_from=take)
                    if found:
                        return stand, take
        return None

    def _takes(self, state: PlanningState, arms: list[str], source: Any, stand: np.ndarray) -> bool:
        """Whether one of ``arms`` takes the source from the side, lifts it and comes back,
        standing at ``stand``."""
        there = state.standing_at(stand)
        poses = side_pickup(there.senses, source, there.senses.detect(source.name))
        return any(all(gripper_reach(there, arm, p).success for p in poses) for arm in arms)

    def _sides(self, state: PlanningState, ask: PourAsk, grasp_from: np.ndarray | None = None) -> tuple[bool, list[str]]:
        """Choose (write) the first arm and side that work from where the robot (as it sees
        itself) stands (the source taken standing at ``grasp_from``, when given); else False
        and why not."""
        world = state.senses
        arms, side, avoided, source, target = ask.arms, ask.side, ask.avoided, ask.source, ask.target
        angle, holder = ask.angle, ask.holder
        reasons = []
        for arm in arms:
            order = [side] if side != "auto" else [arm, "front", "back", "left" if arm == "right" else "right"]
            order = [c for c in order if c != avoided]
            for candidate in order:
                problem = self._unreachable(state, arm, source, target, candidate, math.radians(angle), grasp_from)
                if isinstance(problem, _PourChecked):
                    checked = problem
                    direction = side_direction(world, candidate, world.detect(target.name))
                    self._chose("pour_arm", arm)
                    self._chose("held", holder is not None)
                    self._chose("pour", PourPlan(
                        source=source.name, target=target.name, side=candidate,
                        direction=direction.round(6).tolist(), take_direction=checked.take_direction.round(6).tolist(),
                        angle_deg=angle, max_angle_deg=round(angle + self._extra_deg, 3),
                        above_joints=checked.above_joints.round(5).tolist(), turn_deg=round(checked.turn_deg, 3),
                        take_joints=None if checked.take_joints is None else checked.take_joints.round(5).tolist(),
                        beads=BeadCounts(world.beads_seen(source.name), world.beads_seen(target.name))))
                    self.said = f"pour from the {candidate} of the {target.name} with the {arm} arm"
                    return True, reasons
                reasons.append(f"{candidate} side with the {arm} arm: {problem}")
        return False, reasons

    def _unreachable(self, state: PlanningState, arm: str, source: Any, target: Any, side: str, angle: float,
                     grasp_from: np.ndarray | None = None) -> str | _PourChecked:
        """Why ``arm`` cannot pour from ``side``, or what its check found when every key pose
        is reachable (:class:`_PourChecked`): the source's grasp, the way to it and its lift
        (from ``grasp_from``, when given), the tilt-approach and the tilt's poses, the source
        held as it was taken."""
        world = state.senses
        direction = side_direction(world, side, world.detect(target.name))
        held = world.holding(arm) == source.name
        source_pose = held_pose(state, arm) if held else world.detect(source.name)
        # taken elsewhere, the source comes here in the hand as the base carries it: the grasp
        # there is turned as the base turns on the way (so is the way it must point to pour)
        carried = pin.SE3.Identity()
        if grasp_from is not None:
            carried = world.base * base_placement(grasp_from).inverse()
        take_direction = matmul(carried.rotation.T, direction)
        take_joints = None
        away = take_direction if beside_target(source, target, direction) else None
        takes = []
        if not held:
            taker = state.standing_at(grasp_from) if grasp_from is not None else state
            before, grasp, lifted = side_pickup(taker.senses, source, source_pose, away,
                                                lambda pose: gripper_reach(taker, arm, pose).success)
            taking = [("the way to the source", before), ("the source", grasp), ("the source lifted", lifted)]
            if grasp_from is not None:  # checked from there, now
                taken = self._cannot_take(taker, arm, source, taking)
                if isinstance(taken, str):
                    return taken
                take_joints = taken
            else:  # checked from here, once the grasp is known to keep the fingers clear
                takes = taking
            grasp, source_pose = carried * grasp, carried * source_pose
        if held:
            grasp = state.frame_pose(PR2_GRIPPER_FRAMES[arm])
        turn_deg = 0.0
        if beside_target(source, target, direction) and not fingers_clear(grasp, direction):
            # a finger or the palm would come between the cups: the hand turns the source about
            # the vertical on the way, until the gripper points where it pours
            yaw = pour_turn(grasp, direction)
            turn = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
            # hand and source turn together, about the source's axis: the grasp stays the same
            # in the hand (turning the gripper where it is would move the source in it by up
            # to twice its radius, and every pose planned from it with it)
            axis = source_pose.translation
            grasp = pin.SE3(matmul(turn, grasp.rotation), axis + matmul(turn, grasp.translation - axis))
            source_pose = pin.SE3(matmul(turn, source_pose.rotation), axis)
            turn_deg = math.degrees(yaw)
        lip = lip_in_source(source, direction, source_pose.rotation)
        lip_in_gripper = grasp.actInv(source_pose * lip)
        start = lip_pose(world, source, target, direction, source_pose.rotation)
        above = pin.SE3(start.rotation, start.translation + np.array([0.0, 0.0, ABOVE_TILT_APPROACH_M]))
        turns = tilt_waypoints(world, source, target, direction, angle, start, source_pose.rotation)
        checks = [("the way down to the tilt-approach", above * lip_in_gripper.inverse()),
                  ("the tilt-approach pose", start * lip_in_gripper.inverse())]
        checks += [(f"the pose of '{what}'", pose * lip_in_gripper.inverse()) for what, pose, _ in turns]
        if takes:
            taken = self._cannot_take(state, arm, source, takes)
            if isinstance(taken, str):
                return taken
            take_joints = taken
        reached, problem = reach_each(state, arm, checks)
        if problem is not None:
            return problem
        in_gripper = None if held else grasp.actInv(source_pose)
        clash, above_at = self._clash(state, arm, source, in_gripper, reached)
        if clash is not None:
            return clash
        above_joints = above_at[self.robot.joint_mask(PR2_ARM_JOINTS[arm])]
        if self._must_empty:
            emptying = self._cannot_empty(state, arm, source, in_gripper, lip_in_gripper, start, turns, direction,
                                          above_at)
            self._tips_short = self._tips_short or isinstance(emptying, str)
            if isinstance(emptying, str):
                return emptying
            above_joints = emptying
        return _PourChecked(take_direction, take_joints, above_joints, turn_deg)

    def _cannot_empty(self, state: PlanningState, arm: str, source: Any, in_gripper: pin.SE3 | None, lip_in_gripper: pin.SE3,
                      start: pin.SE3, turns: list[tuple], direction: np.ndarray, above_at: np.ndarray
                      ) -> str | np.ndarray:
        """Why the arm could not tip the source as far as its shape needs to empty it about
        its lip (else the arm's joints over the tilt-approach the emptying goes from), going the way `approach` and `tilt` go: from the arm's joints over
        the tilt-approach as rehearsed (``above_at``), the lip straight down to ``start``, along
        the tilt's ``turns`` and on about the lip, each line kept off obstacles. Reached one IK
        solution at a time, the tilt's poses say little of this: an arm that follows the lines
        can end at a joint limit where another configuration of the same pose would not."""
        robot, frame = self.robot, f"{arm}_planned_lip"
        robot.add_tool_frame(frame, PR2_GRIPPER_FRAMES[arm], lip_in_gripper)
        base = state.senses.base
        mask = robot.joint_mask(PR2_ARM_JOINTS[arm])
        emptied = tilted(turns[-1][1], direction, math.radians(self._extra_deg))
        lines = pour_lines(start, [(pose, speeds) for _, pose, speeds in turns], emptied)
        over = pin.SE3(start.rotation, start.translation + np.array([0.0, 0.0, ABOVE_TILT_APPROACH_M])) \
            * lip_in_gripper.inverse()
        with self._rehearsal(state, arm, source, in_gripper) as rehearsal:
            # from the configuration rehearsed, else from a few others over the same pose
            positions, first = rehearsal.going_on(
                arm, over, above_at, lambda q, guard: follow(robot, q, frame, base, lines, mask, guard),
                EMPTYING_RESTARTS, EMPTYING_SEED)
        if positions is not None:
            return positions[mask]
        return (f"cannot tip the {source.name} {self._extra_deg:.0f} deg past the pour's angle to empty "
                f"it ({first.reason})")

    def _cannot_take(self, state: PlanningState, arm: str, source: Any, taking: list[tuple[str, pin.SE3]]
                     ) -> str | np.ndarray:
        """Why ``arm`` cannot take the source from where the robot (as it sees itself) stands:
        the way to it, the grasp and the lift, each reached, and each clear of everything from
        the one before (the fingers may touch the source); else the arm's joints over the way
        in that the straight way in goes from (:meth:`_cannot_go_in`)."""
        reached, problem = reach_each(state, arm, taking)
        if problem is not None:
            return problem
        with Rehearsal(state, {}, {}, {(f"{arm} gripper", source.name): TOUCH}) as rehearsal:
            start = previous = state.senses.joint_positions()
            way_in = None
            for k, (what, pose, found) in enumerate(reached):
                previous, hit = rehearsal.settle(arm, pose, found, previous)
                if hit is not None:
                    return f"at {what}: {hit.describe('would be')}"
                # the move to the way in from where the arm is, straight in joint space, as
                # pick_up tries first
                hit = rehearsal.path_clash(start, previous, TAKE_PATH_SAMPLES) if k == 0 else None
                if hit is not None:
                    return f"on the way to the source: {hit.describe('would be')}"
                way_in = previous if k == 0 else way_in
            return self._cannot_go_in(state, arm, rehearsal, way_in, taking[0][1], taking[1][1])

    def _cannot_go_in(self, state: PlanningState, arm: str, rehearsal: Rehearsal, way_in: np.ndarray, before: pin.SE3,
                      grasp: pin.SE3) -> str | np.ndarray:
        """Why the gripper cannot go straight from ``before`` in to the ``grasp``, as pick_up
        goes, else the arm's joints at ``before`` it goes from: from ``way_in`` (as rehearsed), else from a few other configurations over
        the same pose (:meth:`Rehearsal.going_on`)."""
        robot, base = self.robot, state.senses.base
        mask = robot.joint_mask(PR2_ARM_JOINTS[arm])
        line = [(grasp, {**SPEED, "path_tolerance_m": PATH_TOLERANCE_M})]

        def go_in(positions: np.ndarray, guard: Guard) -> None:
            follow(robot, positions, PR2_GRIPPER_FRAMES[arm], base, line, mask, guard)

        positions, first = rehearsal.going_on(arm, before, way_in, go_in, TAKE_RESTARTS, TAKE_SEED)
        if positions is not None:
            return positions[mask]
        return f"cannot go straight in to the source's grasp ({first.reason if first else 'no clear arm configuration'})"

    def _clash(self, state: PlanningState, arm: str, source: Any, in_gripper: pin.SE3 | None, reached: list[tuple]
               ) -> tuple[str | None, np.ndarray | None]:
        """Why the arm would collide bringing the source (held at ``in_gripper`` once taken;
        None: held already) over the target and tilting it, each pose from the one before
        (None: clear), and the arm's joints at the first pose (over the tilt-approach)."""
        world = state.senses
        with self._rehearsal(state, arm, source, in_gripper) as rehearsal:
            previous = world.joint_positions()
            settled = []
            for what, target_pose, found in reached:
                previous, hit = rehearsal.settle(arm, target_pose, found, previous)
                if hit is not None:
                    return f"at {what}: {hit.describe('would be')}", None
                settled.append(previous)
        return None, settled[0]

    def _rehearsal(self, state: PlanningState, arm: str, source: Any, in_gripper: pin.SE3 | None) -> Rehearsal:
        """The scene as the pour makes it: ``arm`` holding the source at ``in_gripper`` (None:
        it holds it already), its fingers on it."""
        held = {} if in_gripper is None else {arm: (source.name, in_gripper)}
        fingers = {} if in_gripper is None else {arm: 2 * float(source.half[0])}
        return Rehearsal(state, held, fingers, {(f"{arm} gripper", source.name): TOUCH})


