"""The leaves of cutting: resolve_cut, hold, approach, slice_down, slice_up (thesis chapters
4-5, as atomic motions); those it shares with pouring (pick_up, retract, place, ...) are in
:mod:`.manipulation`.

Poses come from object knowledge: a tool's grip and edge, a food's box (the thesis' slice-up
and slice-down poses, derived from the shape when the YAML has none). Every motion is
solved with cutpour.kinematics; every failure says what could not be done and why.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from cutpour.kinematics.reproducible import norm
from cutpour.kinematics.robot import PR2_GRIPPER_OPENING_M
from cutpour.planning.cut import SLICING_SPEED, CutChoice, CutSearch
from cutpour.planning.cut_geometry import blade_edge, blade_target, handle_to_robot, hold_grasp, slice_height
from cutpour.planning.grasps import edge_frame
from cutpour.planning.reach import scene_object
from cutpour.planning.scene import Contacts, closing_on, cutting
from cutpour.planning.standing import stand_value
from cutpour.language.registry import Param
from cutpour.plans import SlicePlan

from .manipulation import ARM, OBJECT
from .motion import SPEED, MotionLeaf, NodeFailure, ResolverLeaf, Segment, close_on, first_that_plans
from .pouring import tilt_approach_segments
from .rearranging import write_move

__all__ = ["ResolveCut", "Hold", "Approach", "SliceDown", "SliceUp", "CUTTING_LEAVES"]
SLICE = Param("slice", "slice_plan", doc="one slice of the cut's plan, usually \"{slice}\"")
SAW_STROKES = 6
SAW_AMPLITUDE_M = 0.025
BLADE_STOPPED_M = 0.003  # the blade this far above its slice-down pose: the food stopped it (m)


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
    OUTPUT_TYPES = {"tool": "object", "knife_arm": "str", "hold_arm": "str", "slices": "list", "hold_x": "float",
                    "stand": "stand", "knife_stand": "stand", "food_arm": "str", "food_stand": "stand", "food_at": "xy"}

    def resolve(self) -> None:
        state = self.state
        world = state.senses
        food = scene_object(state, self.value("object"))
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
        scene_object(state, tool)
        arm = self.value("arm")
        free = [a for a in ("right", "left") if world.holding(a) in (None, tool)]
        choices = free if arm == "auto" else [arm]
        if not choices:
            raise NodeFailure("no free arm for the knife")
        thickness = self.value("thickness")
        thickness = cut.thickness if thickness == "auto" else float(thickness)
        search = CutSearch(self.robot)
        if self.value("move_food"):
            found, move = search.move_food(state, food, cut, thickness, choices, tool)
            self._write(found)
            write_move(self, "food", food.name, move.arm, move.stand, move.spot)
        else:
            self._write(search.search(state, food, cut, thickness, choices, tool, self.value("move")))

    def _write(self, found: CutChoice) -> None:
        self.write("stand", stand_value(found.stand))
        self.write("knife_stand", stand_value(found.knife_stand))
        self.write("tool", found.tool)
        self.write("knife_arm", found.knife_arm)
        self.write("hold_arm", found.hold_arm)
        self.write("hold_x", found.hold_x)
        self.write("slices", found.slices)
        self.feedback_message = (f"{len(found.slices)} slices of {found.thickness * 1000:.0f} mm with the {found.tool} "
                                 f"in the {found.knife_arm} hand, the {found.hold_arm} hand holds"
                                 + ("" if found.here else f", standing at {stand_value(found.stand).xy}"))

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
        food = scene_object(self.state, self.value("object"))
        if 2 * food.half[1] > PR2_GRIPPER_OPENING_M + 1e-9:
            raise NodeFailure(f"the {food.name} is {2 * food.half[1] * 100:.1f} cm wide: wider than the gripper opens")
        grasp, above = hold_grasp(self.state, arm, food, world.detect(food.name), float(self.value("x")))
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
        food = scene_object(self.state, self.value("object"))
        plan = self.slice()
        # which way round the resolver chose; a slice written by hand without it, the natural
        # way (asked only then: a look at the food is a detection, noisy under a fault)
        turned = plan.turned if plan.turned is not None else handle_to_robot(self.world, food)
        return blade_target(self.world, food, np.array(plan.at), height, turned)

    def slice(self) -> SlicePlan:
        """This leaf's slice of the cut's plan."""
        return SlicePlan.read(self.value("slice"))

    def contacts(self) -> Contacts | None:
        """The blade in the food it cuts (an approach to pour holds no blade)."""
        arm = self.value("arm")
        if blade_edge(self.state, arm) is None:
            return None
        return cutting(self.world.holding(arm), self.value("object"))

    def blade(self) -> str:
        arm = self.value("arm")
        if blade_edge(self.state, arm) is None:
            raise NodeFailure(f"the {arm} gripper holds no knife")
        return edge_frame(arm)

    def food_half(self) -> np.ndarray:
        return scene_object(self.state, self.value("object")).half

    def height(self, pose_name: str) -> float:
        """The blade's height over the food's centre for the slice-up or slice-down pose: the
        knowledge's pose when it has one (the thesis' 0.085 / 0.002 for bread, measured from
        the bottom), else derived from the box (3 cm above the top, 2 mm above the bottom)."""
        return slice_height(scene_object(self.state, self.value("object")), pose_name)


class Approach(_BladeLeaf):
    """Bring the held tool to where it works: the knife's edge over the next slice (``pose:
    slice_up``, the thesis' slice-up pose), or the source's lip over the target's opening
    (``pose: tilt_approach``, with ``object`` the target and ``pour`` the plan)."""

    NODE_TYPE = "approach"
    PARAMS = (
        ARM, OBJECT,
        Param("pose", "str", "slice_up", "slice_up or tilt_approach", choices=("slice_up", "tilt_approach")),
        Param("slice", "slice_plan", None, "with slice_up: one slice of the cut's plan, usually \"{slice}\""),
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
        what = f"knife over slice {self.slice().index}"
        line, move = self.line_to(arm, frame, up, what), self.move_to(arm, frame, up, what)
        # the cut down as slice_down plans it: kept off the worktop and the other arm
        cut_down = self.line_to(arm, frame, down, f"slice {self.slice().index} down",
                                linear_speed=SLICING_SPEED)

        # the slice-up pose, in a configuration from which the straight cut down exists: the
        # straight line when near, else IK solutions tried one after another
        over = self.slice().over_joints  # as resolve_cut found it
        plan = self.reach_for(
            arm, line, move, cut_down.plans, f"{what}: no arm configuration over the slice can cut straight down",
            seed=self.slice().index, velocity_scale=SPEED["velocity_scale"],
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
        index = self.slice().index

        def check() -> None:
            """The blade got down to the slice-down pose (the joint states say so), or the food
            stopped it above the board."""
            edge = blade_edge(self.state, arm)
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
        return [self.line_to(self.value("arm"), frame, target, f"slice {self.slice().index} up")]


CUTTING_LEAVES = (ResolveCut, Hold, Approach, SliceDown, SliceUp)
