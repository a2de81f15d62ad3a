"""What a planner plans from: the robot's beliefs at one moment, and the what-ifs made from them.

A :class:`PlanningState` is what the robot knows (its senses, read when a planner asks: where
the base stands, the joints, detection), what it remembers (its grasps) and its map (the
kitchen, its furniture). A what-if is another state, never a change to the world:
``state.standing_at(pose)`` is the robot's view with its base elsewhere, ``with_torso_at``
with the torso at another height, ``with_object_moved`` with one object put somewhere else.
A planner that checks a place to stand asks the state for it and passes it on; nothing
swaps what the running tree senses.

The senses are a :class:`Senses`: the running world's (``cutpour.robot_interface``), or a
:class:`Snapshot`, a fixed scene a test writes down (planners are tested on it in
milliseconds, with no simulator).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import pinocchio as pin

from cutpour.kinematics.base_motion import base_placement
from cutpour.kinematics.exceptions import MotionError

if TYPE_CHECKING:
    from cutpour.geometry import FurnitureBox
    from cutpour.kinematics import RobotModel
    from cutpour.kinematics.collision import CollisionScene
    from cutpour.robot_interface import Seen
    from cutpour.files.scenario import Kitchen

__all__ = ["Senses", "HeldThing", "Memory", "PlanningCache", "PlanningState", "Snapshot", "SeenObject", "scenario_state", "here_pose"]


class Senses(Protocol):
    """What the robot senses, the half of ``RobotInterface`` a planner may use (no acting)."""

    @property
    def base(self) -> pin.SE3: ...

    def joint_positions(self) -> np.ndarray: ...

    def visible(self) -> list[str]: ...

    def perceive(self, name: str) -> "Seen | None": ...

    def detect(self, name: str) -> pin.SE3: ...

    def holding(self, arm: str) -> str | None: ...

    def gripper_opening(self, arm: str) -> float: ...

    def beads_seen(self, container: str) -> int: ...


@dataclass
class HeldThing:
    """An object the robot took, and where it sits in the gripper as the robot saw it then."""

    name: str
    in_gripper: pin.SE3  # the object's pose in the gripper's frame
    half: np.ndarray | None = None  # its half extents then (m)

    def shortened(self, half: np.ndarray) -> "HeldThing":
        """The same grasp of the piece left after slices were cut off its far end: a food
        cut along its x axis keeps the piece the gripper holds, so its centre moves towards
        the gripper by what it lost (half of each slice)."""
        if self.half is None or half[0] >= self.half[0] - 1e-9:
            return self
        grip_x = self.in_gripper.inverse().translation[0]  # the gripper along the object's x
        shift = math.copysign(self.half[0] - half[0], grip_x)
        return HeldThing(self.name, self.in_gripper * pin.SE3(np.eye(3), np.array([shift, 0.0, 0.0])),
                         np.array(half, dtype=float))


@dataclass
class Memory:
    """The robot's own record of its grasps (not the world's): what each arm took, at which
    offset, where each object was when it was picked up and where the robot stood then (to
    put it back there), and what each gripper last let go of (its fingers are still around
    it until they move away)."""

    grasps: dict[str, HeldThing] = field(default_factory=dict)
    picked_from: dict[str, pin.SE3] = field(default_factory=dict)
    picked_at: dict[str, Any] = field(default_factory=dict)  # where the base stood (x, y, yaw)
    let_go: dict[str, str] = field(default_factory=dict)
    tipped_deg: dict[str, float] = field(default_factory=dict)  # how far each arm's source is tipped now
    tip_stopped: dict[str, str] = field(default_factory=dict)  # why a tilt could tip its source no further
    tilted_from: dict[str, Any] = field(default_factory=dict)  # each arm's joints and the base where its tilt began


class KeptAnswers:
    """Answers kept by the exact question they answer, at most ``size`` of them (the oldest goes
    first; None: no bound). A search asks the same question again and again (the same pose
    from the same joints, for each place and side it tries), and an answer depends on nothing
    but its question, so a kept one is the one asking again would give. A MotionError is an
    answer too: it is raised again."""

    def __init__(self, size: int | None = None):
        self.size = size
        self._answers: dict[tuple, Any] = {}

    def __call__(self, question: tuple, answer_it: Any) -> Any:
        """The answer to ``question``: the kept one, else ``answer_it()``'s, kept."""
        answers = self._answers
        if question not in answers:
            try:
                answer = answer_it()
            except MotionError as error:
                answer = error
            if self.size is not None and len(answers) >= self.size:
                answers.pop(next(iter(answers)))
            answers[question] = answer
        answer = answers[question]
        if isinstance(answer, MotionError):
            raise answer
        return answer


#: How many answers kept off obstacles a run keeps: a place search asks a few hundred, and each
#: question holds the scene's state (a few kilobytes).
CLEAR_WAYS_KEPT = 4096
#: How many maps of where the base may stand a run keeps (each the shapes of the headings asked
#: of it): a resolver asks for places along a worktop a few times from one state.
FREE_SPACES_KEPT = 32


@dataclass
class PlanningCache:
    """What planning builds once a run and keeps: the collision scene (its shapes are made once;
    each planning question brings it up to date), the kitchen's furniture boxes, and answers by
    their exact question: the arms' plain IK (``reaches``) and the IK and the straight lines kept
    off obstacles (``clear_ways``, their questions with the scene's state in them), and where
    the base may stand with the arms as they are (``free_spaces``, by the scene's state and the
    joints)."""

    scene: "CollisionScene | None" = None
    furniture: "list[FurnitureBox] | None" = None
    reaches: KeptAnswers = field(default_factory=KeptAnswers)
    clear_ways: KeptAnswers = field(default_factory=lambda: KeptAnswers(CLEAR_WAYS_KEPT))
    free_spaces: KeptAnswers = field(default_factory=lambda: KeptAnswers(FREE_SPACES_KEPT))


@dataclass(frozen=True)
class _WhatIf:
    """The senses of a what-if: ``of``'s, with the base at ``base``, joints set by
    ``joints`` (index, value) and objects detected at ``moved`` (name, pose)."""

    of: Senses
    base_at: pin.SE3 | None = None
    joints: tuple[tuple[int, float], ...] = ()
    moved: tuple[tuple[str, pin.SE3], ...] = ()

    @property
    def base(self) -> pin.SE3:
        return self.base_at if self.base_at is not None else self.of.base

    def joint_positions(self) -> np.ndarray:
        positions = self.of.joint_positions()
        for index, value in self.joints:
            positions[index] = value
        return positions

    def visible(self) -> list[str]:
        return self.of.visible()

    def perceive(self, name: str) -> "Seen | None":
        return self.of.perceive(name)

    def detect(self, name: str) -> pin.SE3:
        for moved, pose in self.moved:
            if moved == name:
                return pose
        return self.of.detect(name)

    def holding(self, arm: str) -> str | None:
        return self.of.holding(arm)

    def gripper_opening(self, arm: str) -> float:
        return self.of.gripper_opening(arm)

    def beads_seen(self, container: str) -> int:
        return self.of.beads_seen(container)


@dataclass(frozen=True)
class PlanningState:
    """The robot's beliefs a planner plans from (see the module's docstring): ``senses`` read
    when asked, ``memory`` its record of grasps, ``kitchen`` its map, ``robot`` its own
    kinematic model and ``cache`` what planning keeps between questions."""

    robot: "RobotModel"
    senses: Senses
    memory: Memory
    kitchen: "Kitchen | None" = None
    cache: PlanningCache = field(default_factory=PlanningCache)

    # -- what-ifs -----------------------------------------------------------------------------

    def _what_if(self, **changes: Any) -> "PlanningState":
        senses = self.senses if isinstance(self.senses, _WhatIf) else _WhatIf(self.senses)
        return dataclasses.replace(self, senses=dataclasses.replace(senses, **changes))

    def _overrides(self, kind: str) -> tuple:
        return getattr(self.senses, kind) if isinstance(self.senses, _WhatIf) else ()

    def standing_at(self, pose: np.ndarray) -> "PlanningState":
        """The robot's view with its base at ``pose`` (x, y, yaw rad), the arms as they are."""
        return self._what_if(base_at=base_placement(pose))

    def with_torso_at(self, height: float) -> "PlanningState":
        """The robot's view with its torso at ``height`` (m), everything else as it is."""
        from cutpour.kinematics import PR2_TORSO

        index = self.robot.joint_index(PR2_TORSO)
        kept = tuple(j for j in self._overrides("joints") if j[0] != index)
        return self._what_if(joints=(*kept, (index, height)))

    def with_object_moved(self, name: str, pose: pin.SE3) -> "PlanningState":
        """The robot's view with object ``name`` at ``pose`` (a resolver's plan to move it)."""
        kept = tuple(m for m in self._overrides("moved") if m[0] != name)
        return self._what_if(moved=(*kept, (name, pose)))

    # -- what it senses and remembers ---------------------------------------------------------

    @property
    def base(self) -> pin.SE3:
        return self.senses.base

    def joint_positions(self) -> np.ndarray:
        return self.senses.joint_positions()

    @property
    def grasps(self) -> dict[str, HeldThing]:
        return self.memory.grasps

    def holds(self, arm: str) -> HeldThing | None:
        """``arm``'s grasp by the robot's record, where it still feels the object in its fingers."""
        held = self.memory.grasps.get(arm)
        return held if held is not None and self.senses.holding(arm) == held.name else None

    def frame_pose(self, frame: str, positions: np.ndarray | None = None) -> pin.SE3:
        """Where a frame of the robot is in the world, from the planner's model at the joint
        states read back (or at ``positions``)."""
        joints = self.senses.joint_positions() if positions is None else positions
        return self.senses.base * self.robot.frame_pose(joints, frame)

    def here(self) -> np.ndarray:
        """Where the base stands: (x, y, yaw)."""
        return here_pose(self.senses)


def here_pose(senses: Senses) -> np.ndarray:
    """Where the base stands, as ``senses`` has it: (x, y, yaw)."""
    base = senses.base
    return np.array([base.translation[0], base.translation[1], math.atan2(base.rotation[1, 0], base.rotation[0, 0])])


@dataclass(frozen=True)
class SeenObject:
    """One object of a :class:`Snapshot`: what perception knows of it and where it is."""

    seen: "Seen"
    pose: pin.SE3


@dataclass
class Snapshot:
    """Senses written down: a base pose, joint positions, objects and what each gripper holds,
    with no simulator behind them (detection exact). Planners' unit tests plan on it."""

    base: pin.SE3
    joints: np.ndarray
    objects: Mapping[str, SeenObject] = field(default_factory=dict)
    held: Mapping[str, str] = field(default_factory=dict)
    openings: Mapping[str, float] = field(default_factory=dict)
    beads: Mapping[str, int] = field(default_factory=dict)
    time: float = 0.0  # when it was sensed (s, the robot's clock)
    #: more looks at each object, taken at the same moment, that ``detect`` hands out in turn
    #: (a plan that averages a few detections averages these: cutpour.planning.reach.looked_at)
    looks: Mapping[str, list[pin.SE3]] = field(default_factory=dict)
    _looked: dict[str, int] = field(default_factory=dict)

    def joint_positions(self) -> np.ndarray:
        return np.array(self.joints, dtype=float)

    def visible(self) -> list[str]:
        return list(self.objects)

    def perceive(self, name: str) -> "Seen | None":
        thing = self.objects.get(name)
        return None if thing is None else thing.seen

    def detect(self, name: str) -> pin.SE3:
        looks = self.looks.get(name)
        if looks:
            k = self._looked.get(name, 0)
            self._looked[name] = k + 1
            return looks[k % len(looks)].copy()
        return self.objects[name].pose.copy()

    def holding(self, arm: str) -> str | None:
        return self.held.get(arm)

    def gripper_opening(self, arm: str) -> float:
        from cutpour.kinematics.robot import PR2_GRIPPER_OPENING_M

        return self.openings.get(arm, PR2_GRIPPER_OPENING_M)

    def beads_seen(self, container: str) -> int:
        return self.beads.get(container, 0)

    def release(self, arm: str) -> None:
        """``arm``'s gripper opens: it holds nothing now. What it held stays where the
        snapshot has it (a test that moved the hand puts it where the hand let it go)."""
        self.held = {held_by: name for held_by, name in self.held.items() if held_by != arm}


class Sensed(Snapshot):
    """What the robot sensed as a planner began to think (:meth:`of`): read-only, for a
    planner cannot act (what a leaf does on a plan's answer, it does once it has thought:
    ``Leaf.afterwards``)."""

    @classmethod
    def of(cls, world: Any) -> "Sensed":
        """What ``world`` (a ``RobotInterface``) senses now, written down: LOOKS looks at each
        object it sees, one at each gripper, one into each container. A planner that thinks over
        ticks plans from it (cutpour.planning.thinking), not from a world that moves on meanwhile."""
        from cutpour.planning.reach import LOOKS

        objects, looks = {}, {}
        for name in world.visible():
            looks[name] = [world.detect(name) for _ in range(LOOKS)]
            objects[name] = SeenObject(world.perceive(name), looks[name][0])
        held = {arm: world.holding(arm) for arm in ("left", "right")}
        return cls(world.base.copy(), world.joint_positions(), objects,
                   {arm: name for arm, name in held.items() if name is not None},
                   {arm: world.gripper_opening(arm) for arm in held},
                   {name: world.beads_seen(name) for name, thing in objects.items()
                    if thing.seen.knowledge.shape.container is not None},
                   world.time, looks)

    def release(self, arm: str) -> None:
        raise RuntimeError(f"a planner cannot act: it opened the {arm} gripper while it thought "
                           "(an action on a plan's answer belongs in Leaf.afterwards)")


def scenario_state(scenario: Any, kitchen: "Kitchen", knowledge: Mapping[str, Any], robot: "RobotModel",
                   memory: Memory | None = None) -> PlanningState:
    """The planning state of a scenario as it begins, with no simulator: the base where the
    scenario puts it, the torso at its height, the arms parked, each object where the file
    places it (on its surface, or at its pose), nothing held. What a planner decides from it is
    what it decides at a run's first tick, but for detection's noise and objects settling."""
    from cutpour.geometry import placed_pose
    from cutpour.kinematics import PR2_TORSO
    from cutpour.robot_interface import Seen

    placement = scenario.robot
    base = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, math.radians(placement.base.yaw_deg)),
                   np.array([*placement.base.xy, 0.0]))
    joints = robot.neutral()
    joints[robot.joint_index(PR2_TORSO)] = placement.torso
    objects = {}
    for name, placed in scenario.objects.items():
        known = knowledge[placed.type]
        half = np.array(known.shape.half_extents())
        pose = placed_pose(placed, kitchen, half)
        objects[name] = SeenObject(Seen(name, known, half), pose)
    snapshot = Snapshot(base, robot.parked(joints), objects)
    return PlanningState(robot, snapshot, memory or Memory(), kitchen)
