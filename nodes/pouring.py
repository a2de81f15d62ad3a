"""The leaves of pouring (thesis 4.2, 5.5.2): resolve_pour, tilt, tilt_back, check_pour; the
pour reuses pick_up, approach (``pose: tilt_approach``), retract and place.

The source's lip (the point of its opening nearest the target) is the frame that moves: the
tilt-approach puts it over the target's opening, ``Z = source height / 5`` above it (the
thesis' offsets), and the tilt turns the source about the horizontal axis through its lip,
so the lip stays where it pours while the source tips towards the target.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pinocchio as pin
from py_trees.common import Status

from cutpour.kinematics import PR2_GRIPPER_FRAMES, MotionError
from cutpour.kinematics.reproducible import matmul, norm
from cutpour.files.knowledge import Contents
from cutpour.planning.pour import PourChoice, PourSearch
from cutpour.planning.pour_feel import FLOW_WINDOW_S, WristScale
from cutpour.planning.pour_geometry import (ABOVE_TILT_APPROACH_M, CARRY, SIDES, TARGET_TOLERANCE_M, PourAsk,
                                            container_geometry, follow, lip_frame, lip_in_source, lip_pose,
                                            pour_lines, pour_turn, tilt_waypoints, tilted, untilt_waypoints)
from cutpour.planning.pour_shape import emptying_angle_deg, flow_angle_deg
from cutpour.planning.reach import held_pose, scene_object
from cutpour.planning.standing import from_the_nearest, here_pose, stand_candidates
from cutpour.plans import Amount, BeadCounts, PourPlan
from cutpour.language.registry import Param

from .base import Leaf
from .motion import SPEED, MotionLeaf, NodeFailure, ResolverLeaf, Segment, first_that_plans
from .pour_by_feel import FEEL_LEAD_DEG, WEIGH_S, PourByFeel, still
from .rearranging import write_move

__all__ = ["ResolvePour", "Tilt", "TiltBack", "CheckPour", "POURING_LEAVES"]

POUR = Param("pour", "pour_plan", doc="the pour plan written by resolve_pour, usually \"{pour}\"")
ARM = Param("arm", "str", doc="left or right", choices=("left", "right"))
#: The beads' radius when the source's knowledge says nothing of its contents (m).
BEAD_RADIUS_M = 0.003


class ResolvePour(ResolverLeaf):
    """Fill in what a pour leaves open: the arm (the one holding the source, else a free arm),
    the side of the target to pour from (the first of front, left, right, back, the holding
    arm's side first, whose tilt the arm reaches), the angle (the source's knowledge, 100
    degrees by default)."""

    NODE_TYPE = "resolve_pour"
    PARAMS = (
        Param("source", "object", doc="the container to pour from", affordance="pour_from"),
        Param("target", "object", doc="the container to pour into", affordance="pour_into"),
        Param("arm", "str", "auto", "left, right or auto", choices=("auto", "left", "right")),
        Param("side", "str", "auto", "the side of the target: front, back, left, right or auto",
              choices=("auto", *SIDES)),
        Param("angle_deg", "any", "auto", "the tilt at which the contents begin to flow, in degrees, or auto: "
              "from the source's shape and what it holds (its knowledge's pour.angle_deg when given)"),
        Param("other_than", "any", None, "a pour plan (usually \"{pour}\") whose side not to try again"),
        Param("not_arm", "any", None, "an arm not to pour with (usually \"{pour_arm}\": one found not to move)"),
        Param("move", "bool", False, "whether the robot may stand elsewhere to take the source (source_stand) and "
                                     "to pour (stand); a source held, elsewhere to pour it"),
        Param("allow_short", "bool", True, "whether, when no pour found can tip the source as far as its shape "
              "needs to empty it, one that cannot may be chosen"),
        Param("raise_torso", "bool", False, "whether, when no pour found at the torso's height can tip the source "
              "as far as its shape needs to empty it (or, from where the robot stands only, none reaches the "
              "tilt), the torso may be raised to its top for one that can (torso)"),
        Param("move_target", "bool", False, "instead of a pour from here: where to put the target down nearer an "
              "edge of its worktop so that a pour into it is found there (target_at), and the arm and the place to "
              "stand at to move it (target_arm, target_stand)"),
    )
    OUTPUTS = ("pour_arm", "pour", "held", "stand", "source_stand", "target_arm", "target_stand", "target_at", "torso")
    OUTPUT_TYPES = {"pour_arm": "str", "pour": "pour_plan", "held": "bool", "stand": "stand", "source_stand": "stand",
                    "target_arm": "str", "target_stand": "stand", "target_at": "xy", "torso": "float"}

    def resolve(self) -> None:
        state = self.state
        world = state.senses
        source, target = scene_object(state, self.value("source")), scene_object(state, self.value("target"))
        container_geometry(source), container_geometry(target)
        if "pour_from" not in source.knowledge.affordances:
            raise NodeFailure(f"one cannot pour from the {source.name}")
        holder = next((a for a in ("left", "right") if world.holding(a) == source.name), None)
        arm, shunned = self.value("arm"), self.value("not_arm")
        where = world.detect(source.name).translation
        free = sorted((a for a in ("right", "left") if world.holding(a) is None and a != shunned),  # nearer first
                      key=lambda a: norm(state.frame_pose(PR2_GRIPPER_FRAMES[a]).translation - where))
        arms = [holder] if holder else (free if arm == "auto" or arm == shunned else [arm])
        if not arms:
            raise NodeFailure("no free arm to pour with" + (f" but the {shunned} one" if shunned else ""))
        angle = self.value("angle_deg")
        radius = source.knowledge.contents.radius if source.knowledge.contents else BEAD_RADIUS_M
        if angle == "auto":
            angle = flow_angle_deg(source.knowledge, world.beads_seen(source.name), radius)
        # how much further it may have to tip to empty it: as far as its shape lets anything stay
        most = max(emptying_angle_deg(source.knowledge, radius), float(angle) + FEEL_LEAD_DEG)
        side, avoid = self.value("side"), self.value("other_than")
        avoided = avoid.side if isinstance(avoid, PourPlan) else None
        # where it stands first; with `move`, places along the worktop that have both in reach
        # (a source held goes where the base goes: the target alone, the base and the arms
        # kept clear of the worktop's objects as they hold it)
        needed = {source.name: where, target.name: world.detect(target.name).translation}
        if holder:
            del needed[source.name]
        points = list(needed.values())
        moving = bool(self.value("move"))
        candidates = stand_candidates(state, points) if moving else [here_pose(world)]
        # a source held is put back from where the robot stood when it took it
        taken_at = self.memory.picked_at.get(source.name, here_pose(world)) if holder else None
        ask = PourAsk(arms, side, avoided, source, target, float(angle), holder)
        search = PourSearch(self.robot, most - float(angle), bool(self.value("allow_short")),
                            bool(self.value("raise_torso")))
        if self.value("move_target"):
            move = search.move_target(state, ask, where)
            self._write(search.choice())
            write_move(self, "target", target.name, *move)
            return
        here_reasons, nearest = search.search(state, ask, candidates, points, moving, taken_at)
        if here_reasons is None:
            self._write(search.choice())
            return
        raise NodeFailure("; ".join(here_reasons) + ("; and from no place to stand along the worktop"
                                                      + from_the_nearest(state, nearest, candidates, needed)
                                                      + ("" if holder else ", nor from one to take the source "
                                                         "and one to pour") if moving else ""))

    def _write(self, choice: PourChoice) -> None:
        self.write("pour_arm", choice.pour_arm)
        self.write("held", choice.held)
        self.write("pour", choice.pour)
        self.write("stand", choice.stand)
        self.write("source_stand", choice.source_stand)
        if choice.torso is not None:
            self.write("torso", choice.torso)
        self.feedback_message = choice.said


class Tilt(PourByFeel):
    """Pour by feel (planning/pour_feel.py): weigh the held source, tip it about its lip to a little
    short of where the shape says its contents reach the lip, then slowly on until the wrist
    feels them flow; hold it there while they flow. When the flow stops with beads left, tip
    further, slowly, until it flows again, up to the most the shape allows (the plan's
    ``max_angle_deg``). With an ``amount`` asked, end (for `tilt_back`) once what has been
    poured and what will still come out while it tilts back make it."""

    NODE_TYPE = "tilt"
    # set as it starts (segments): none of them before it first has
    _upright_z: np.ndarray | None = None
    PARAMS = (ARM, POUR,
              Param("amount", "amount", 1.0, "what to pour: a fraction of what the source holds (1: all that "
                    "will come out), or {particles: N}"),
              Param("settle", "float", 1.0, "how long nothing must have flowed for the flow to have stopped",
                    unit="s", minimum=0.0),
              Param("hold", "float", 6.0, "the longest the source is held still at one tilt while beads flow",
                    unit="s", minimum=0.0))

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        plan = self.value("pour")
        frame = lip_frame(arm)
        self._feel = self._scale = self._upright_z = self.trace_data = None
        if not self.robot.has_frame(frame) or world.holding(arm) != plan.source:
            raise NodeFailure(f"the {arm} gripper does not hold the {plan.source} at a tilt-approach")
        source, target = scene_object(self.state, plan.source), scene_object(self.state, plan.target)
        direction = np.array(plan.direction)
        # look before tipping: the lip must be where the target, as seen now, wants it
        upright = held_pose(self.state, arm).rotation
        wanted = lip_pose(world, source, target, direction, upright).translation
        off = float(norm(wanted - self.frame_pose(frame).translation))
        if off > TARGET_TOLERANCE_M:
            raise NodeFailure(f"the {target.name} is not where the {source.name} was brought: {off * 1000:.0f} mm off")
        flow_deg = float(plan.angle_deg)
        self._most_deg = max(flow_deg, float(plan.max_angle_deg))
        self._arm, self._frame, self._direction, self._source = arm, frame, direction, source
        self._upright_z = self.frame_pose(frame).rotation[:, 2].copy()
        contents = source.knowledge.contents
        self._scale = WristScale(lambda: world.wrist_force(arm), lambda: world.time, source.knowledge.mass,
                                 contents.mass if contents else Contents.model_fields["mass"].default)
        self._scale.sample()
        self._began_at = world.time
        self._flowed_at_deg: float | None = None  # where the wrist first felt beads go
        self._last_flowed_deg: float | None = None  # and where it last did
        self.memory.tipped_deg.pop(arm, None)
        self.memory.tip_stopped.pop(arm, None)
        self.memory.tilted_from[arm] = (world.joint_positions(), world.base.copy())
        # fast to a little short of where the flow begins (a bottle turned level and lowered
        # on the way, as the plan was rehearsed), then by feel
        turns = tilt_waypoints(world, source, target, direction, math.radians(flow_deg),
                               self.frame_pose(frame), upright)
        short_deg = max(0.0, flow_deg - FEEL_LEAD_DEG)
        if len(turns) > 1:
            short_deg = max(short_deg, 91.0)
        turns = tilt_waypoints(world, source, target, direction, math.radians(short_deg),
                               self.frame_pose(frame), upright)
        segments = [Segment("weigh it", lambda q: still(self.robot, q, WEIGH_S))]
        if short_deg >= 1.0:  # a source full to the brim flows at once: by feel from upright
            segments += [self.line_to(arm, frame, goal, what, **speeds) for what, goal, speeds in turns]
        segments[-1] = dataclasses.replace(segments[-1], then=self._weighed)
        return segments

    def update(self) -> Status:
        if self._scale is not None:
            self._scale.sample()
        return super().update()

    # -- what the wrist feels decides what comes next ----------------------------------------

    def tipped_deg(self) -> float:
        """How far the source is tipped from upright now (deg)."""
        z = self.frame_pose(self._frame).rotation[:, 2]
        return math.degrees(math.acos(float(np.clip(matmul(z, self._upright_z), -1.0, 1.0))))

    def terminate(self, new_status: Status) -> None:
        if self._upright_z is not None:  # how far it is tipped, for `tilt_back`
            self.memory.tipped_deg[self._arm] = self.tipped_deg()
        if new_status == Status.SUCCESS and self._feel is not None:
            feel = self._feel
            out = min(max(feel.poured(), 0.0), feel.baseline)
            if self.trace_data is not None:  # what it felt as it ended: poured, and flowing
                self.trace_data.update(out_beads=round(out, 2),
                                       flow_beads_s=round(self._scale.outflow(FLOW_WINDOW_S), 2))
            self.feedback_message = (f"{out:.0f} of {feel.baseline:.0f} beads out by feel"
                                     + (f" (asked {feel.asked:.0f})" if feel.asked is not None else "")
                                     + f", tipped to {self.tipped_deg():.0f} deg")
        super().terminate(new_status)


class TiltBack(MotionLeaf):
    """Turn the held source back upright about its lip, to where the arm was when its tilt
    began."""

    NODE_TYPE = "tilt_back"
    TIPS_CONTENTS = True
    THINKS_WITHIN_A_TICK = True  # it begins tipped: beads flow until it is upright
    PARAMS = (ARM, POUR)

    def segments(self) -> list[Segment]:
        world, arm = self.world, self.value("arm")
        plan = self.value("pour")
        frame = lip_frame(arm)
        source, target = scene_object(self.state, plan.source), scene_object(self.state, plan.target)
        direction, angle = np.array(plan.direction), math.radians(plan.angle_deg)
        # upright from as far as the tilt tipped it
        tipped = math.radians(self.memory.tipped_deg.get(arm, plan.angle_deg))
        upright = tilted(held_pose(self.state, arm), direction, -tipped).rotation
        turns = untilt_waypoints(world, source, target, direction, angle, upright)
        # back about the lip when that motion exists; else any way upright (what is left in the
        # source is little by now, and it is measured either way)
        segments = [self.line_or_move(arm, frame, goal, what, **speeds) for what, goal, speeds in turns]
        began, stood = self.memory.tilted_from.pop(arm, (None, None))
        if began is not None and np.allclose(stood.homogeneous, world.base.homogeneous, atol=1e-6):
            # upright where the tilt began, as the arm was (the base where it was then): at the
            # end of the reach the pose worked out again from the hand may be a fraction of a
            # millimetre beyond it
            what, _, speeds = turns[-1]
            there = self.state.frame_pose(frame, began)
            segments[-1] = Segment(what, first_that_plans([self.line_or_move(arm, frame, there, what, **speeds),
                                                           self._back_to(arm, frame, there, began, what)]))
        return segments

    def _back_to(self, arm: str, frame: str, there: pin.SE3, began: np.ndarray, what: str) -> Segment:
        """A move of ``arm`` to its joints in ``began`` (``frame`` at ``there``)."""
        mask = self.arm_mask(arm)

        def plan(positions: np.ndarray) -> Any:
            return self.path_to(arm, frame, there, positions, np.where(mask, began, positions), self.guard(arm),
                                what, SPEED["velocity_scale"])

        return Segment(what, plan)


class CheckPour(Leaf):
    """Succeed when what arrived in the target is the ``amount`` asked (all the source held, by
    default), within ``tolerance`` of what the source held or ``tolerance_beads``, whichever is
    more, as a camera looking into both sees it: the beads seen in the target beyond those it
    held before the pour, against those the source held (the pour plan's counts, made before
    the tilt; with no plan, the source's contents by its knowledge, the target taken as empty).
    Fails with the numbers otherwise: what arrived, what was asked, what is left and where the
    rest went."""

    NODE_TYPE = "check_pour"
    PARAMS = (
        Param("source", "object", doc="the container poured from"),
        Param("target", "object", doc="the container poured into"),
        Param("amount", "amount", 1.0, "what was asked: a fraction of what the source held, or {particles: N}"),
        Param("tolerance", "float", 0.05, "how far from the amount what arrived may be, as a fraction of what the "
              "source held", minimum=0.0),
        Param("tolerance_beads", "int", 2, "how far from the amount what arrived may be, in beads, when that is "
              "more", minimum=0),
        Param("min", "any", None, "instead of the amount less the tolerance: the least fraction that must have "
              "arrived (a number from 0 to 1)"),
        Param("pour", "pour_plan", None, "the pour plan, usually \"{pour}\" (what both held before the tilt)"),
    )

    def update(self) -> Status:
        world = self.context.world
        source, target = scene_object(self.state, self.value("source")), scene_object(self.state, self.value("target"))
        plan = self.value("pour")
        counts = plan.beads if isinstance(plan, PourPlan) else None
        if counts is None:
            contents = source.knowledge.contents
            counts = BeadCounts(contents.particles if contents else 0, 0)
        held = counts.source
        if held == 0:
            self.feedback_message = f"the {source.name} held nothing to pour"
            return Status.FAILURE
        arrived = world.beads_seen(target.name) - counts.target
        left = world.beads_seen(source.name)
        asked = Amount.of(self.value("amount")).beads_of(held)
        slack = max(float(self.value("tolerance")) * held, float(self.value("tolerance_beads")))
        least = self.value("min")
        low = float(least) * held if isinstance(least, (int, float)) and not isinstance(least, bool) else asked - slack
        high = asked + slack
        elsewhere = max(0, held - arrived - left)
        self.feedback_message = (f"{arrived} of {held} beads in the {target.name} ({arrived / held * 100:.0f}%), "
                                 f"asked {asked:.0f} ({asked / held * 100:.0f}%, {low:.0f} to {high:.0f} will do); "
                                 f"{left} left in the {source.name}, {elsewhere} elsewhere")
        arm = next((a for a in ("left", "right") if world.holding(a) == source.name), None)
        stopped = self.memory.tip_stopped.get(arm) if arm else None
        if left > 0 and stopped and arrived < low:
            self.feedback_message += f" (the tilt {stopped})"
        return Status.SUCCESS if low - 1e-9 <= arrived <= high + 1e-9 else Status.FAILURE


POURING_LEAVES = (ResolvePour, Tilt, TiltBack, CheckPour)


def tilt_approach_segments(leaf: Leaf) -> list[Segment]:
    """``approach`` with ``pose: tilt_approach``: the held source's lip to over the target's rim
    (:func:`lip_pose`), carried upright (straight up, across, down), in an arm configuration
    from which the lowering and the tilt are straight motions."""
    world, arm = leaf.world, leaf.value("arm")
    plan = leaf.value("pour")
    if plan is None:
        raise NodeFailure("approach to tilt_approach needs `pour`")
    source = scene_object(leaf.state, plan.source)
    target = scene_object(leaf.state, leaf.value("object"))
    if world.holding(arm) != source.name:
        raise NodeFailure(f"the {arm} gripper does not hold the {source.name}")
    direction = np.array(plan.direction)
    upright = held_pose(leaf.state, arm).rotation
    if plan.turn_deg:
        # turned in the hand on the way so that the gripper points where it pours
        upright = matmul(pin.rpy.rpyToMatrix(0.0, 0.0, pour_turn(leaf.frame_pose(leaf.gripper(arm)), direction)), upright)
    frame = lip_frame(arm)
    leaf.robot.add_tool_frame(frame, leaf.gripper(arm),
                              leaf.memory.grasps[arm].in_gripper * lip_in_source(source, direction, upright))
    goal = lip_pose(world, source, target, direction, upright)
    above = pin.SE3(goal.rotation, goal.translation + np.array([0.0, 0.0, ABOVE_TILT_APPROACH_M]))
    angle = math.radians(float(plan.angle_deg))
    turns = [(pose, speeds) for _, pose, speeds in
             tilt_waypoints(world, source, target, direction, angle, goal, upright)]
    what = f"the {source.name} over the {target.name}"
    kin, mask = leaf.robot, leaf.arm_mask(arm)
    slow = CARRY["velocity_scale"]

    rehearsed = [plan.above_joints] if plan.above_joints is not None else []
    # as far as `tilt` tips the source while beads are left in it, the line about its lip
    emptied = tilted(turns[-1][0], direction, math.radians(float(plan.max_angle_deg) - float(plan.angle_deg)))

    def pours_from(positions: np.ndarray, empties: bool) -> bool:
        """Whether, from ``positions`` above the target, the lowering and the tilt exist (and,
        ``empties``, the tip on to the plan's most), kept off obstacles as their motions
        will be."""
        try:
            follow(kin, positions, frame, world.base, pour_lines(goal, turns, emptied if empties else None), mask,
                   leaf.guard(arm))
            return True
        except MotionError:
            return False

    def emptying_first(line: Segment, move: Segment) -> Any:
        """A plan to an arm configuration from which the source can be tipped far enough to
        empty it (the resolver chose such a pour: not every configuration at the same pose can);
        else one from which it can at least be tilted."""
        plans = [leaf.reach_for(arm, line, move, lambda q, e=empties: pours_from(q, e), failure, seed=7,
                                velocity_scale=slow, starts=rehearsed) for empties in (True, False)]
        return first_that_plans([Segment(what, p) for p in plans])

    line = leaf.line_to(arm, frame, above, what, **CARRY)
    move = leaf.move_to(arm, frame, above, what, velocity_scale=slow)

    failure = f"{what}: no arm configuration there can lower and tilt the {source.name}"
    plan_above = emptying_first(line, move)

    down = leaf.line_to(arm, frame, goal, f"lower the {source.name}", linear_speed=0.15, velocity_scale=slow)
    here = leaf.frame_pose(frame)
    if norm(here.translation[:2] - above.translation[:2]) < 0.02:
        return [Segment(what, plan_above), down]
    # first straight up to the travel height (a straight carry keeps the source upright)
    travel = max(above.translation[2], here.translation[2]) + 0.05
    rise = pin.SE3(here.rotation, np.array([*here.translation[:2], travel]))
    over = pin.SE3(above.rotation, np.array([*above.translation[:2], travel]))
    lift, carry = leaf.line_to(arm, frame, rise, "raise", **CARRY), leaf.line_to(arm, frame, over, what, **CARRY)

    plan_carry = emptying_first(carry, move)

    def plan_rise(positions: np.ndarray) -> Any:
        try:
            return lift.plan(positions)
        except NodeFailure:
            return None  # carry from where it is

    return [Segment("raise", plan_rise), Segment(what, plan_carry), down]
