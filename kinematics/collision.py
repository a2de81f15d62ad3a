"""The robot's collision geometry and everything around it, for clearance queries and for IK
that keeps away from obstacles.

Pinocchio and coal: the PR2 URDF's collision meshes as their convex hulls (what PyBullet
collides, so a replay there agrees), on the reduced model's joints, the fingers as an open
gripper has them; self-collision pairs as the SRDF that example-robot-data ships leaves them.
Obstacles (a counter, a wall, a cup) are boxes and cylinders at poses in the world; a held
object is a body fixed to its gripper. Everything the queries return is in the URDF root frame
(base_footprint), as the rest of ``kinematics`` is; :meth:`CollisionScene.set_base` says where
that frame stands in the world.

Each pair of bodies has a *floor*: the least distance allowed between them (m). It is
:data:`SAFETY_MARGIN_M` unless an :class:`Allowance` lowers it (the fingers on the object they
grasp) or raises it (a blade kept above the board). A pair closer than its floor is a
collision. A cheap first pass (a bounding sphere per moving body against each obstacle's box)
leaves only the near pairs for coal's exact distance.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from .reproducible import einsum, matmul, norm
from .steps import step as planning_step
from .robot import (PR2_FINGER_JOINTS, PR2_FINGER_OPEN_RAD, PR2_GRIPPER_FRAMES, PR2_TASK_JOINTS, RobotModel,
                    pr2_urdf_path)

__all__ = ["CollisionScene", "CollisionModel", "Shape", "Allowance", "Proximity", "PathCheck", "pr2_srdf_path", "load_robot_geometry",
           "SAFETY_MARGIN_M", "CHECK_STEP_M", "INFLUENCE_M", "LEAVING_TOLERANCE_M", "TOUCH"]

#: The least clearance a motion keeps to anything it may not touch (m): a replay with other
#: convex hulls, and the tracking error of the controller, stay clear of contact.
SAFETY_MARGIN_M = 0.005
#: No point of any moving body moves further than this between two checks of a motion (m).
CHECK_STEP_M = 0.01
#: Pairs nearer than this become constraints of a collision-avoiding IK step (m).
INFLUENCE_M = 0.05
#: How much deeper than it started a contact the robot is already in may get (m): the IK's rounding.
LEAVING_TOLERANCE_M = 0.001
#: The floor of a contact allowed at any depth (the fingers on what they grasp).
TOUCH = -math.inf
#: The fraction of the way to its floor a pair may close in one IK step (a velocity damper).
_DAMPER = 0.5
#: How far above the safety margin the IK's constraints hold a pair that keeps it (m): they are
#: linear in the step and the distance is not, so a pair held at the margin ended a hair under
#: it, and the check of the path refused the motion ("would pass 5 mm from the sink_area (it
#: keeps 5 mm)"). Pairs with a floor of their own (a blade over its board) are held at it.
AIM_ABOVE_MARGIN_M = 0.0005


def pr2_srdf_path() -> Path:
    """The PR2's SRDF from example-robot-data (its self-collision pairs to leave out)."""
    return pr2_urdf_path().parents[1] / "srdf" / "pr2.srdf"


@lru_cache(maxsize=1)
def pinned_coal() -> Any:
    """coal, its box support pinned: the first query made in this process.

    coal 3.0's support function of a Box keeps, in a function-local static, whether the first
    direction it is ever asked about has a zero component, and if so inflates every box's far
    side by 1e-10 from then on (src/narrowphase/support_functions.cpp, ``static const
    CoalScalar inflate``). Every distance to a box a process measures then depends on which
    query it made first, a pair 1e-10 nearer or further in one process than in another: a run
    would not be a function of its files and its seed (a sweep's worker, a test session and a
    fresh process each make a different first query). Asked here, before any other query, about
    a box along an axis, every process measures boxes alike."""
    import coal

    box = coal.Box(1.0, 1.0, 1.0)
    coal.distance(box, coal.Transform3s(), box, coal.Transform3s(np.eye(3), np.array([3.0, 0.0, 0.0])),
                  coal.DistanceRequest(), coal.DistanceResult())
    return coal


@dataclass(frozen=True)
class Shape:
    """A box (``half`` its half extents) or a cylinder about its z axis (``half``: radius,
    radius, half length), in its own frame."""

    kind: str
    half: tuple[float, float, float]

    @classmethod
    def box(cls, half: Sequence[float]) -> "Shape":
        return cls("box", tuple(float(h) for h in half))

    @classmethod
    def cylinder(cls, radius: float, length: float) -> "Shape":
        return cls("cylinder", (float(radius), float(radius), float(length) / 2))

    def geometry(self) -> Any:
        import coal

        if self.kind == "cylinder":
            return coal.Cylinder(self.half[0], 2 * self.half[2])
        return coal.Box(*(2 * np.asarray(self.half)))


@dataclass(frozen=True)
class Allowance:
    """Which contacts a motion may make: floors (m) by (body, obstacle) name. A body name may
    be a link, a held object, or ``"<arm> gripper"`` for the palm and fingers of that arm."""

    floors: Mapping[tuple[str, str], float] = field(default_factory=dict)

    def floor(self, body: str, group: str, obstacle: str) -> float:
        floors = self.floors
        for key in ((body, obstacle), (group, obstacle), (obstacle, body), (obstacle, group)):
            if key in floors:
                return floors[key]
        return SAFETY_MARGIN_M

    def merged(self, other: Mapping[tuple[str, str], float]) -> "Allowance":
        return Allowance({**self.floors, **other})

    @cached_property
    def key(self) -> tuple:
        """What it allows, as a key: two allowances with the same floors give the same floors
        to every pair (a planner makes a new one per question, most of them alike)."""
        return tuple(sorted(self.floors.items()))


@dataclass(frozen=True)
class Proximity:
    """The distance between two bodies (m; negative: how deep one is in the other), the floor
    of that pair, and for an IK constraint its witnesses (the joint each nearest point moves
    with, the point in the base frame, +1 for ``body`` and -1 for the other) and the normal
    pushing ``body`` away."""

    distance_m: float
    body: str
    obstacle: str
    floor_m: float = SAFETY_MARGIN_M
    witnesses: tuple | None = None
    normal: np.ndarray | None = None

    @property
    def colliding(self) -> bool:
        return self.distance_m < self.floor_m

    def describe(self, way: str = "would pass") -> str:
        """In words: "the right upper arm would pass 120 mm into the sink_area"."""
        body, other = _words(self.body), _words(self.obstacle)
        if self.distance_m < 0:
            return f"the {body} {way} {-self.distance_m * 1000:.0f} mm into the {other}"
        return (f"the {body} {way} {self.distance_m * 1000:.0f} mm from the {other} "
                f"(it keeps {self.floor_m * 1000:.0f} mm)")


def _words(name: str) -> str:
    """A link name as words ("r_upper_arm_link" -> "right upper arm"), others unchanged."""
    if name.endswith("_link"):
        name = name[: -len("_link")]
        side = {"l": "left", "r": "right"}.get(name[:1]) if name[1:2] == "_" else None
        words = name[2:] if side else name
        return f"{side + ' ' if side else ''}{words.replace('_', ' ')}"
    return name


@dataclass(frozen=True)
class PathCheck:
    """A motion's check: the first collision (None: it is free; an allowed contact deeper than
    allowed is one too; with ``stop_at_first`` off, the deepest), the configuration it is at and
    how many configurations were checked. The clearance a run reports is measured tick by tick
    as the motion runs (cutpour.running.clearance), not here."""

    collision: Proximity | None
    at: int
    checks: int


@dataclass
class _Body:
    """A geometry that moves with the robot (a link's hull, a held object) or stands still
    (an obstacle: joint 0, placed in the world)."""

    name: str
    joint: int
    placement: pin.SE3  # in its joint's frame; for an obstacle, in the world
    geometry: Any
    center: np.ndarray  # of its bounding sphere, in its own frame
    radius: float
    half: np.ndarray  # of its bounding box, in its own frame
    arm: str = ""  # the arm it belongs to ('' for the body, the head, obstacles)
    group: str = ""  # "<arm> gripper" for palm and fingers


@dataclass(frozen=True)
class SceneState:
    """A :class:`CollisionScene`'s world at one moment (see :meth:`CollisionScene.snapshot`)."""

    base: pin.SE3
    obstacles: tuple
    held: dict
    finger_angles: dict


class CollisionScene:
    """The collision geometry of a :class:`RobotModel` and of the world around it.

    Not thread-safe (it shares the robot model's ``data`` in :meth:`constraints`); build one
    per planner.
    """

    def __init__(self, robot: RobotModel, self_collisions: bool = True):
        import coal  # shapes only: the queries ask pinned_coal

        self.robot = robot
        links, self_pairs = _robot_bodies()
        # each scene its own bodies (set_fingers moves a finger's), sharing the hulls
        self.links: list[_Body] = [replace(body) for body in links]
        self.self_pairs: list[tuple[int, int]] = list(self_pairs) if self_collisions else []
        self.obstacles: list[_Body] = []
        self.held: dict[str, _Body] = {}  # by arm
        self._moved_by = self._supports()
        self._reach = self._joint_reach()
        self.base = pin.SE3.Identity()
        self._data = robot.model.createData()
        self._request = coal.DistanceRequest()
        self._result = coal.DistanceResult()
        self._obstacle_arrays: tuple | None = None
        self._pair_cache: dict = {}
        self._finger_angles = {"left": round(PR2_FINGER_OPEN_RAD, 2), "right": round(PR2_FINGER_OPEN_RAD, 2)}
        self._floor_cache: dict = {}
        self._last_floors: tuple = (None, None, None, None, None)
        self._robot_cache: _RobotArrays | None = None
        self._moving_cache: dict[bytes, _Moving] = {}
        self._reach_cache: dict[tuple, np.ndarray] = {}

    def state_key(self) -> tuple:
        """Everything a distance in this scene depends on besides the joints, as a key: where
        the base stands, each obstacle's and each held object's name, shape, size and pose,
        the fingers' angles. Two scenes with equal keys answer every query alike."""
        def body(b: _Body) -> tuple:
            return (b.name, b.group, b.joint, type(b.geometry).__name__, np.asarray(b.half, dtype=float).tobytes(),
                    b.placement.homogeneous.tobytes())

        return (self.base.homogeneous.tobytes(), tuple(body(o) for o in self.obstacles),
                tuple((arm, body(b)) for arm, b in sorted(self.held.items())), tuple(sorted(self._finger_angles.items())))

    def snapshot(self) -> "SceneState":
        """Where the base, the obstacles, the held objects and the fingers are now, to
        :meth:`load` into another scene of the same robot (the shapes are shared, not copied)."""
        return SceneState(self.base.copy(), tuple(self.obstacles), dict(self.held), dict(self._finger_angles))

    def load(self, state: "SceneState") -> None:
        """Put this scene in ``state`` (another scene's :meth:`snapshot`)."""
        self.set_base(state.base)
        self.obstacles = list(state.obstacles)
        self._obstacle_arrays = None
        for arm, angle in state.finger_angles.items():
            self.set_fingers(arm, angle)
        if self.held.keys() != state.held.keys() or any(self.held[a] is not b for a, b in state.held.items()):
            self.held = dict(state.held)
            self._bodies_changed()

    def set_fingers(self, arm: str, angle: float) -> None:
        """Put ``arm``'s finger links at ``angle`` (rad, :func:`~cutpour.kinematics.robot.pr2_finger_angle`
        of its opening): a gripper closed on a knife reaches lower than an open one."""
        key = round(float(angle), 2)
        if self._finger_angles.get(arm) == key:
            return
        placements = _finger_placements(key)
        for body in self.links:
            if body.arm == arm and body.name in placements:
                body.placement = placements[body.name]
        self._finger_angles[arm] = key
        self._robot_cache = None
        self._update_reach()

    def lowest_finger_point(self, arm: str, angle: float) -> float:
        """How far beyond ``arm``'s gripper frame (along its approach axis, m) its fingers
        reach at ``angle``: how high over a worktop a grasp must be for them to stay clear."""
        placements = _finger_placements(round(float(angle), 2))
        frame = self.robot.model.frames[self.robot.frame_id(PR2_GRIPPER_FRAMES[arm])]
        reach = -math.inf
        for body in self.links:
            if body.arm == arm and body.name in placements:
                in_frame = frame.placement.inverse() * placements[body.name]
                reach = max(reach, float(np.max(matmul(np.asarray(body.geometry.points()), in_frame.rotation[0])
                                                + in_frame.translation[0])))
        return reach

    # -- the world -----------------------------------------------------------------------------

    def set_base(self, base_world: pin.SE3) -> None:
        """Where the robot's base_footprint stands in the world."""
        self.base = base_world.copy()
        self._obstacle_arrays = None

    def set_obstacles(self, obstacles: Iterable[tuple[str, Shape, pin.SE3]]) -> None:
        """The obstacles (name, shape, pose in the world), replacing those set before. Several
        may share a name (the pieces of a worktop around its sink)."""
        self.obstacles = [_Body(name, 0, pose.copy(), shape.geometry(), np.zeros(3), float(norm(shape.half)),
                                np.asarray(shape.half)) for name, shape, pose in obstacles]
        self._obstacle_arrays = None

    def remove_obstacle(self, name: str) -> None:
        """Take the obstacles called ``name`` out of the scene (an object about to be held)."""
        self.obstacles = [b for b in self.obstacles if b.name != name]
        self._obstacle_arrays = None

    def hold(self, arm: str, name: str, shape: Shape, in_gripper: pin.SE3) -> None:
        """``arm``'s gripper holds object ``name`` at ``in_gripper`` (its pose in the gripper frame)."""
        frame = self.robot.model.frames[self.robot.frame_id(PR2_GRIPPER_FRAMES[arm])]
        self.held[arm] = _Body(name, frame.parentJoint, frame.placement * in_gripper, shape.geometry(), np.zeros(3),
                               float(norm(shape.half)), np.asarray(shape.half), arm=arm,
                               group=f"{arm} held")
        self._bodies_changed()

    def let_go(self, arm: str) -> None:
        if self.held.pop(arm, None) is not None:
            self._bodies_changed()

    def _bodies_changed(self) -> None:
        """What is cached of the robot's bodies no longer holds: a grasp or a release changed them."""
        self._pair_cache.clear()
        self._floor_cache.clear()
        self._moving_cache.clear()
        self._robot_cache = None
        self._update_reach()

    def _update_reach(self) -> None:
        """How far each joint may move a point of the bodies it carries, for the bodies now."""
        key = (tuple(sorted(self._finger_angles.items())),
               tuple((arm, b.joint, b.placement.act(b.center).tobytes(), b.radius) for arm, b in sorted(self.held.items())))
        if key not in self._reach_cache:  # a planner holds and lets go of the same few things over and over
            self._reach_cache[key] = self._joint_reach()
        self._reach = self._reach_cache[key]

    # -- queries -------------------------------------------------------------------------------

    def moving_bodies(self, moving: np.ndarray | None) -> list[_Body]:
        """The robot's bodies (links, held objects) that the joints of mask ``moving`` carry
        (None: every body, the base's too)."""
        bodies = self._robot().bodies
        return [bodies[i] for i in self._moving(moving).indices]

    def _moving(self, moving: np.ndarray | None) -> "_Moving":
        """The indices in :meth:`_robot`'s bodies of those the joints of mask ``moving`` carry."""
        key = b"" if moving is None else np.asarray(moving, dtype=bool).tobytes()
        found = self._moving_cache.get(key)
        if found is None:
            bodies = self._robot().bodies
            if moving is None:
                indices = list(range(len(bodies)))
            else:
                joints = {int(j) for j in np.flatnonzero(moving)}
                indices = [i for i, b in enumerate(bodies) if self._moved_by[b.joint] & joints]
            found = self._moving_cache[key] = _Moving(indices)
        return found

    def proximities(self, positions: np.ndarray, allowance: Allowance, moving: np.ndarray | None,
                    within: float = INFLUENCE_M, robot_pairs: bool = True) -> list[Proximity]:
        """Exact distances of the pairs with a body that ``moving`` carries that come within
        ``within`` of their floor (0: the pairs in collision), nearest to their floor first."""
        return self._proximities(self._placed(positions), allowance, self._moving(moving), within, with_points=False,
                                 robot_pairs=robot_pairs)

    def contacts_in(self, positions: np.ndarray, allowance: Allowance, moving: np.ndarray | None
                    ) -> dict[tuple[str, str], float]:
        """The contacts the bodies ``moving`` carries are in at ``positions`` (nearer than their
        floor: something was moved into them), as floors that let each be left, never deepened
        (by more than LEAVING_TOLERANCE_M)."""
        return {(p.body, p.obstacle): p.distance_m - LEAVING_TOLERANCE_M
                for p in self.proximities(positions, allowance, moving, within=0.0) if p.colliding}

    def clearance(self, positions: np.ndarray, allowance: Allowance | None = None,
                  moving: np.ndarray | None = None, within: float = INFLUENCE_M) -> Proximity:
        """The least clearance (m) of the bodies ``moving`` carries (default: every body) to
        anything they may not touch, as a :class:`Proximity`; when nothing is within
        ``within``, a Proximity of that distance between no bodies."""
        found = self.proximities(positions, allowance or Allowance(), moving, within)
        return _least(found, within)

    def fixed_collision(self, positions: np.ndarray, allowance: Allowance, moving: np.ndarray, joint: int,
                        deeper_than: float = 0.0) -> Proximity | None:
        """The deepest collision at ``positions``, more than ``deeper_than`` past its floor,
        of a body on ``joint`` (the last joint of an arm: its hand and what it holds) with a
        body that the joints of ``moving`` do not carry (an obstacle, the other arm, the
        torso). With a frame on ``joint`` held at a pose, such a pair is where it is whatever
        ``moving``'s joints are: no configuration that reaches the pose is clear of it. None:
        there is no such collision."""
        carried = self._moving(moving)
        bodies = self._robot().bodies
        hand = _Moving([i for i in carried.indices if bodies[i].joint == joint])
        if not hand.indices:
            return None
        moved = {bodies[i].name for i in carried.indices}
        found = [p for p in self._proximities(self._placed(positions), allowance, hand, 0.0, with_points=False)
                 if p.obstacle not in moved and p.distance_m - p.floor_m < -deeper_than]
        return min(found, key=lambda p: p.distance_m - p.floor_m) if found else None

    def _placed(self, positions: np.ndarray) -> pin.Data:
        """The scene's own data with the joints at ``positions`` (a configuration checked: a
        planning step)."""
        planning_step()
        pin.forwardKinematics(self.robot.model, self._data, self.robot.to_q(positions))
        return self._data

    def check_path(self, waypoints: np.ndarray, allowance: Allowance, stop_at_first: bool = True) -> PathCheck:
        """Check the configurations of a piecewise-linear joint path, finely enough that no
        point of a moving body moves more than :data:`CHECK_STEP_M` between two checks (a bound
        from each joint's reach, so it holds in every configuration).

        Those nearer to a checked configuration than its clearance (by that bound) cannot be in
        collision, and are skipped (:func:`_past_the_clear`): the answer is that of a check of
        every one. The planning steps are still one per configuration, skipped or not: the
        thinking a check takes is the length of its path, which is what a planner's time is
        modelled by (cutpour.kinematics.steps), not how this code finds the answer."""
        waypoints = np.atleast_2d(np.asarray(waypoints, dtype=float))
        moving = np.any(np.abs(waypoints - waypoints[0]) > 1e-12, axis=0)
        bodies = self._moving(moving)
        first, at, checks = None, -1, 0
        if not bodies.indices:
            return PathCheck(None, -1, 0)
        configs, moves = self._configurations(waypoints)
        model, data = self.robot.model, self._data
        clear = _Clearance()
        index = 0
        while index < len(configs):
            planning_step()
            pin.forwardKinematics(model, data, self.robot.to_q(configs[index]))
            found = self._proximities(data, allowance, bodies, 0.0, with_points=False, clear=clear)  # those in collision
            checks += 1
            hit = next((p for p in found if p.colliding), None)
            if hit is not None and (first is None or hit.distance_m - hit.floor_m < first.distance_m - first.floor_m):
                first, at = hit, index
                if stop_at_first:
                    break
            skipped = _past_the_clear(moves, index, clear)
            for _ in range(skipped - index - 1):
                planning_step()  # a configuration skipped thinks as long as one checked (steps.py)
            index = skipped
        return PathCheck(first, at, checks)

    def configurations(self, waypoints: np.ndarray) -> list[np.ndarray]:
        """The configurations a check of the piecewise-linear path through ``waypoints``
        may visit: each segment cut so that ``|dq| @ reach`` (the furthest any point of a body
        can move) stays within :data:`CHECK_STEP_M`."""
        return self._configurations(waypoints)[0]

    def _configurations(self, waypoints: np.ndarray) -> tuple[list[np.ndarray], list[float]]:
        """:meth:`configurations`, and for each after the first the furthest any point of a
        body moves from the one before it (m)."""
        waypoints = np.atleast_2d(np.asarray(waypoints, dtype=float))
        configs, moves = [waypoints[0]], []
        for a, b in zip(waypoints[:-1], waypoints[1:]):
            sweep = float(matmul(np.abs(b - a), self._reach))
            n = max(1, math.ceil(sweep / CHECK_STEP_M))
            configs.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
            moves.extend([sweep / n] * n)
        return configs, moves

    def constraints(self, positions: np.ndarray, allowance: Allowance, moving: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray] | None:
        """Rows ``G dq <= h`` that keep every pair within :data:`INFLUENCE_M` from closing on
        its floor faster than a damper allows, in one IK step ``dq``. The robot model's data
        must hold the joint Jacobians at ``positions`` (``pin.computeJointJacobians``)."""
        model, data = self.robot.model, self.robot.data
        rows, bounds = [], []
        for near in self._proximities(data, allowance, self._moving(moving), INFLUENCE_M, with_points=True):
            if near.floor_m == TOUCH:
                continue
            row = np.zeros(self.robot.nv)
            for joint, point, sign in near.witnesses:
                if joint == 0:
                    continue
                jacobian = pin.getJointJacobian(model, data, joint, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
                lever = point - data.oMi[joint].translation
                linear = jacobian[:3] - matmul(pin.skew(lever), jacobian[3:])
                row += sign * matmul(near.normal, linear)
            rows.append(-row)
            aim = near.floor_m + (AIM_ABOVE_MARGIN_M if near.floor_m == SAFETY_MARGIN_M else 0.0)
            bounds.append(_DAMPER * (near.distance_m - aim))
        if not rows:
            return None
        return np.array(rows), np.array(bounds)

    # -- internals -----------------------------------------------------------------------------

    def _supports(self) -> list[set[int]]:
        """For each joint of the model, the velocity indices of the joints that move it."""
        model = self.robot.model
        moved = []
        for jid in range(model.njoints):
            moved.append({model.joints[j].idx_v for j in model.supports[jid] if j > 0})
        return moved

    def _joint_reach(self) -> np.ndarray:
        """Per joint (velocity index), how far a point of a body it carries (a link, a held
        object) can be from it: the link lengths down the chain plus the body's size (m), so
        that a step of ``dq`` moves no point further than ``|dq| @ reach``, in any
        configuration. A prismatic joint moves points by its own travel."""
        model = self.robot.model
        reach = np.zeros(self.robot.nv)
        bodies = [*self.links, *self.held.values()]
        for jid in range(1, model.njoints):
            joint = model.joints[jid]
            if joint.shortname().startswith("JointModelP") and "Planar" not in joint.shortname():
                reach[joint.idx_v] = 1.0
                continue
            longest = 0.0
            for body in bodies:
                if jid not in model.supports[body.joint]:
                    continue
                chain = [j for j in model.supports[body.joint] if j > jid]
                length = sum(norm(model.jointPlacements[j].translation) for j in chain)
                length += norm(body.placement.act(body.center)) + body.radius
                longest = max(longest, length)
            reach[joint.idx_v] = longest
        return reach

    def _arrays(self) -> tuple:
        """Obstacles in the base frame: their poses as coal takes them, rotations, translations,
        half extents of their boxes; and their names and groups (what their floors depend on)."""
        import coal

        if self._obstacle_arrays is None:
            to_base = self.base.inverse()
            items = list(self.obstacles)
            poses = [to_base * o.placement for o in items]
            self._obstacle_arrays = (
                items, [coal.Transform3s(p.rotation, p.translation) for p in poses],
                np.array([p.rotation for p in poses]).reshape(-1, 3, 3),
                np.array([p.translation for p in poses]).reshape(-1, 3),
                np.array([o.half for o in items]).reshape(-1, 3),
                tuple((o.name, o.group) for o in items),
            )
        return self._obstacle_arrays

    def _robot(self) -> "_RobotArrays":
        """The robot's bodies (its links, then what its grippers hold) as arrays for the first
        pass, rebuilt when a grasp, a release or the fingers change them."""
        if self._robot_cache is None:
            bodies = [*self.links, *self.held.values()]
            joints, slot = np.unique(np.array([b.joint for b in bodies], dtype=int), return_inverse=True)
            self._robot_cache = _RobotArrays(
                bodies, [int(j) for j in joints], slot.ravel(),
                np.array([b.placement.act(b.center) for b in bodies]).reshape(-1, 3),
                np.array([b.radius for b in bodies]))
        return self._robot_cache

    def _proximities(self, data: pin.Data, allowance: Allowance, moving: "_Moving", within: float,
                     with_points: bool, robot_pairs: bool = True, clear: "_Clearance | None" = None
                     ) -> list[Proximity]:
        """Exact distances (coal) of the pairs with a robot body of ``moving`` that come within
        ``within`` of their floor (0: those nearer than it), among those whose bounding spheres
        do. The spheres' centres are computed in numpy for every body at once; the exact poses
        coal is given, only for the bodies of a near pair, as Pinocchio composes them. The IK
        asks this at every step: it is written for few Python objects per call. The first pass
        only spares coal pairs it would find too far: the answer is coal's for every pair (and
        coal's answers do not depend on what it was asked before: pinned_coal).

        ``clear``, when given, is set to how near to their floors the pairs come at least, the
        obstacles' and the robot's own apart: coal's distance for the pairs it was asked about,
        the first pass's bound for the others (what a path's check may skip by)."""
        coal = pinned_coal()
        if clear is not None:
            clear.obstacle_m = clear.robot_m = math.inf

        items, obstacle_transforms, rotations, translations, halves, names = self._arrays()
        robot = self._robot()
        robot_bodies, radii = robot.bodies, robot.radii
        oMi = data.oMi
        placed = np.array([oMi[j].homogeneous for j in robot.joints])[robot.slot]  # each body's joint
        centers = einsum("bij,bj->bi", placed[:, :3, :3], robot.centers) + placed[:, :3, 3]
        floors = self._floors(allowance, robot, items, names, moving)
        reach = (within if clear is None else max(within, _CLEARANCE_MEASURED_M)) + _FIRST_PASS_SLACK_M
        indices = moving.indices
        # first pass: each moving body's bounding sphere against each obstacle's box
        near_rows = near_items = near_pairs = _NONE
        obstacle_floors = pair_floors = _NONE_FLOAT
        if items and indices:
            rows = moving.array
            local = einsum("mji,bmj->bmi", rotations, centers[rows][:, None, :] - translations[None])
            outside = np.maximum(np.abs(local) - halves[None], 0.0)
            near_floors = floors.obstacle[rows]
            gap = np.sqrt(einsum("bmi,bmi->bm", outside, outside)) - radii[rows][:, None] - near_floors
            near = gap < reach
            near_rows, near_items = np.nonzero(near)
            obstacle_floors = near_floors[near_rows, near_items]
            if clear is not None:
                clear.obstacle_m = float(gap[~near].min(initial=math.inf))
        if robot_pairs and floors.pair_list:
            apart = centers[floors.firsts] - centers[floors.seconds]
            gap = np.sqrt(einsum("pi,pi->p", apart, apart)) - floors.pair_reach
            near = gap < reach
            near_pairs = np.flatnonzero(near)
            pair_floors = floors.pair[near_pairs]
            if clear is not None:
                clear.robot_m = float(gap[~near].min(initial=math.inf))
        transforms: dict[int, Any] = {}  # each robot body's pose for coal, made once

        def transform(i: int) -> Any:
            found = transforms.get(i)
            if found is None:
                body = robot_bodies[i]
                placed_body = oMi[body.joint] * body.placement
                found = transforms[i] = coal.Transform3s(placed_body.rotation, placed_body.translation)
            return found

        # body, the other, its pose for coal, floor
        candidates: list[tuple[int, _Body, Any, float]] = [
            (indices[row], items[m], obstacle_transforms[m], floor)
            for row, m, floor in zip(near_rows.tolist(), near_items.tolist(), obstacle_floors.tolist())]
        pair_list = floors.pair_list
        for k, floor in zip(near_pairs.tolist(), pair_floors.tolist()):
            a, b = pair_list[k]
            candidates.append((a, robot_bodies[b], transform(b), floor))
        found: list[Proximity] = []
        request, result = self._request, self._result
        distance_of = coal.distance
        obstacles = len(near_rows)
        for k, (i, other, other_transform, floor) in enumerate(candidates):
            body = robot_bodies[i]
            result.clear()
            distance = distance_of(body.geometry, transform(i), other.geometry, other_transform, request, result)
            if clear is not None:
                clear.nearer(distance - floor, k < obstacles)
            if distance - floor >= within:
                continue
            if with_points:
                witnesses = ((body.joint, np.asarray(result.getNearestPoint1()), 1.0),
                             (other.joint, np.asarray(result.getNearestPoint2()), -1.0))
                found.append(Proximity(float(distance), body.name, other.name, floor, witnesses,
                                       -np.asarray(result.normal)))
            else:
                found.append(Proximity(float(distance), body.name, other.name, floor))
        found.sort(key=lambda p: p.distance_m - p.floor_m)
        return found

    def _floors(self, allowance: Allowance, robot: "_RobotArrays", items: list[_Body], names: tuple,
                moving: "_Moving") -> "_Floors":
        """The floors of every robot body against every obstacle, the robot pairs to check
        (moving body first) and their floors; a pair allowed to touch at any depth has the floor
        -inf, which the first pass never keeps. Kept by what decides them: the allowance's
        floors, the robot's bodies, the obstacles' names and groups, the moving bodies."""
        last = self._last_floors  # an IK solve or a path's check asks with the same objects each step
        if last[0] is allowance and last[1] is robot and last[2] is names and last[3] is moving:
            return last[4]
        key = (allowance.key, names, moving.key)
        cached = self._floor_cache.get(key)
        # the cache keeps the robot's bodies it was made for, which a grasp or a release replaces
        if cached is not None and cached[0] is robot:
            self._last_floors = (allowance, robot, names, moving, cached[1])
            return cached[1]
        robot_bodies = robot.bodies

        def floor(a: _Body, b: _Body) -> float:
            value = allowance.floor(a.name, a.group, b.name)
            if value == SAFETY_MARGIN_M and b.group:
                value = allowance.floor(a.name, a.group, b.group)
            return value

        obstacle_floors = np.array([[floor(body, obstacle) for obstacle in items] for body in robot_bodies]
                                   ).reshape(len(robot_bodies), len(items))
        pair_list = self._pairs_between(robot_bodies, moving.key)
        pairs = np.array(pair_list, dtype=int).reshape(-1, 2)
        firsts, seconds = pairs[:, 0].copy(), pairs[:, 1].copy()
        pair = np.array([floor(robot_bodies[a], robot_bodies[b]) for a, b in pair_list], dtype=float)
        reach = robot.radii[firsts] + robot.radii[seconds] + pair
        value = _Floors(obstacle_floors, pair, pair_list, firsts, seconds, reach)
        if len(self._floor_cache) >= _FLOOR_CACHE_SIZE:
            self._floor_cache.pop(next(iter(self._floor_cache)))
        self._floor_cache[key] = (robot, value)
        self._last_floors = (allowance, robot, names, moving, value)
        return value

    def _pairs_between(self, robot_bodies: list[_Body], moving: frozenset[int]) -> list[tuple[int, int]]:
        """Pairs of two robot bodies with at least one of them moving (the moving one first):
        the SRDF's self-collision pairs, and each held object against the robot's links (but
        its own gripper's) and against the object the other gripper holds."""
        key = (moving, tuple(sorted((arm, id(b)) for arm, b in self.held.items())))
        cached = self._pair_cache.get(key)
        if cached is not None:
            return cached
        pairs = set(self.self_pairs)
        links = len(self.links)
        for k, (arm, thing) in enumerate(self.held.items()):
            i = links + k
            for j, other in enumerate(robot_bodies):
                if j != i and not (other.arm == arm and other.joint == thing.joint):
                    pairs.add((min(i, j), max(i, j)))
        out = []
        for a, b in sorted(pairs):
            if a in moving:
                out.append((a, b))
            elif b in moving:
                out.append((b, a))
        self._pair_cache[key] = out
        return out


class _Clearance:
    """How near to their floors a configuration's pairs come at least (m): the robot's bodies
    against the obstacles, and against each other."""

    def __init__(self) -> None:
        self.obstacle_m = self.robot_m = math.inf

    def nearer(self, clearance: float, obstacle: bool) -> None:
        if obstacle:
            self.obstacle_m = min(self.obstacle_m, clearance)
        else:
            self.robot_m = min(self.robot_m, clearance)


#: How near their floors (by the first pass's bounds) the pairs are that coal measures for a
#: clearance (m): a path's check skips by the least, and a bound is looser than a distance.
_CLEARANCE_MEASURED_M = 0.03
#: What a path's check takes off a configuration's clearance before it skips by it (m): coal's
#: distances are exact to its solver's tolerance, far below this.
_SKIP_SLACK_M = 1e-4


def _past_the_clear(moves: list[float], index: int, clear: _Clearance) -> int:
    """The first configuration after ``index`` that its check must visit: those before it are
    nearer to ``index`` than its clearance, so no pair can have closed on its floor there. A
    point of a moving body moves at most ``moves[j]`` from configuration j to j + 1, so a pair
    with an obstacle closes by at most the sum of the moves, a pair of two robot bodies (both
    may move) by at most twice that."""
    obstacle_m, robot_m = clear.obstacle_m - _SKIP_SLACK_M, (clear.robot_m - _SKIP_SLACK_M) / 2
    reach = min(obstacle_m, robot_m)
    moved, nxt = 0.0, index + 1
    while nxt <= len(moves):
        moved += moves[nxt - 1]
        if moved >= reach:
            break
        nxt += 1
    return nxt


#: How far beyond the distances asked for the first pass keeps pairs (m). Its spheres hold
#: their bodies' hulls whole (and a box, its box), so its bounds are never more than coal's
#: distances, which are exact to far less than this.
_FIRST_PASS_SLACK_M = 0.001
#: No pairs, for a query the first pass finds nothing near in (indices; floors).
_NONE = np.zeros(0, dtype=int)
_NONE_FLOAT = np.zeros(0, dtype=float)


#: How many (allowance, obstacles, moving bodies) the floors are kept for: a run alternates
#: between a few (the planner's motion and the clearance monitor's every body) tick by tick.
_FLOOR_CACHE_SIZE = 16


class _Moving:
    """The robot's bodies a mask of joints moves: their indices in :meth:`CollisionScene._robot`'s
    bodies, as a list, an array and a set."""

    def __init__(self, indices: list[int]):
        self.indices = indices
        self.array = np.array(indices, dtype=int)
        self.key = frozenset(indices)


@dataclass(frozen=True)
class _Floors:
    """What :meth:`CollisionScene._floors` keeps: the floors of every robot body against every
    obstacle; the robot pairs to check (moving body first, as a list and as two index arrays)
    and their floors."""

    obstacle: np.ndarray
    pair: np.ndarray
    pair_list: list[tuple[int, int]]
    firsts: np.ndarray  # the pairs' two bodies, for the first pass
    seconds: np.ndarray
    pair_reach: np.ndarray  # how near their bounding spheres' centres may come: both radii and the floor


@dataclass(frozen=True)
class _RobotArrays:
    """The robot's bodies for the first pass: each body's index in ``joints`` (``slot``), the
    centre of its bounding sphere in its joint's frame, its radius."""

    bodies: list[_Body]
    joints: list[int]
    slot: np.ndarray
    centers: np.ndarray
    radii: np.ndarray


def load_robot_geometry() -> None:
    """Read the PR2's collision meshes and make their hulls now: a run does it with the
    robot's model, before its first tick, as a robot has its own geometry in memory before it
    plans (made by the first planner that builds a scene, they would be 60 ms without a step,
    the longest a run thinks)."""
    _robot_bodies()


@lru_cache(maxsize=1)
def _robot_bodies() -> tuple[tuple[_Body, ...], tuple[tuple[int, int], ...]]:
    """The PR2's links as bodies with the fingers open (each mesh's convex hull made once a
    process: a scene's own are copies of these, sharing the hulls) and the pairs of them that
    may collide with each other (all but the SRDF's disabled ones)."""
    import coal

    reduced, model = _geometry(PR2_FINGER_OPEN_RAD)
    links = []
    for obj in model.geometryObjects:
        shape = obj.geometry
        if isinstance(shape, coal.BVHModelBase):
            shape.buildConvexHull(True, "Qt")  # the true hull: GJK needs its neighbours to be right
            shape = shape.convex
            points = np.asarray(shape.points())
        else:
            points = _box_corners(np.asarray(getattr(shape, "halfSide", np.full(3, 0.05))))
        link = obj.name.rsplit("_", 1)[0]
        lo, hi = points.min(axis=0), points.max(axis=0)
        center = (lo + hi) / 2
        links.append(_Body(
            link, obj.parentJoint, obj.placement.copy(), shape, center,
            float(np.max(np.linalg.norm(points - center, axis=1))), (hi - lo) / 2,
            arm={"l": "left", "r": "right"}.get(link[:1], "") if link[1:2] == "_" else "",
            group=(f"{'left' if link[0] == 'l' else 'right'} gripper"
                   if "_gripper_" in link and link[1:2] == "_" else "")))
    model.addAllCollisionPairs()
    pin.removeCollisionPairs(reduced, model, str(pr2_srdf_path()))
    return tuple(links), tuple((p.first, p.second) for p in model.collisionPairs)


@lru_cache(maxsize=1)
def _unreduced_geometry() -> tuple[pin.Model, Any]:
    """The PR2's every joint and its collision geometry, read from the URDF and its meshes once
    a process (about 40 ms): each finger angle's geometry is reduced from it in well under a
    millisecond, so a gripper closing on a new object costs a planner no atomic stall."""
    full = pin.buildModelFromUrdf(str(pr2_urdf_path()))
    package_dir = str(pr2_urdf_path().parents[4])  # package://example-robot-data/... resolves below it
    geometry = pin.buildGeomFromUrdf(full, str(pr2_urdf_path()), pin.GeometryType.COLLISION,
                                     package_dirs=[package_dir])
    return full, geometry


@lru_cache(maxsize=64)
def _geometry(finger_angle: float) -> tuple[pin.Model, Any]:
    """The PR2's collision geometry with every finger at ``finger_angle`` (rad), on the model
    reduced as :meth:`RobotModel.pr2` reduces it (the same joints, so the same indices)."""
    full, geometry = _unreduced_geometry()
    fingers = {name for names in PR2_FINGER_JOINTS.values() for name in names}
    q_lock = pin.neutral(full)
    for name in sorted(fingers):
        q_lock[full.joints[full.getJointId(name)].idx_q] = finger_angle
    to_lock = [i for i in range(1, full.njoints) if full.names[i] not in PR2_TASK_JOINTS]
    return pin.buildReducedModel(full, geometry, to_lock, q_lock)


@lru_cache(maxsize=64)
def _finger_placements(finger_angle: float) -> dict[str, pin.SE3]:
    """Where each finger link's geometry sits on its joint with the fingers at ``finger_angle``."""
    _, model = _geometry(finger_angle)
    return {obj.name.rsplit("_", 1)[0]: obj.placement for obj in model.geometryObjects if "finger" in obj.name}


def _least(found: list[Proximity], otherwise: float) -> Proximity:
    """The nearest of the pairs that may not touch at all (the clearance a report gives)."""
    free = [p for p in found if p.floor_m == SAFETY_MARGIN_M]
    if not free:
        return Proximity(otherwise, "", "")
    return min(free, key=lambda p: p.distance_m)


def _box_corners(half: np.ndarray) -> np.ndarray:
    return np.array([[sx * half[0], sy * half[1], sz * half[2]] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])


class CollisionModel:
    """A robot and fixed boxes only: the clearance between any link and any box (the
    benchmark's and the model test's view of :class:`CollisionScene`)."""

    def __init__(self, robot: RobotModel, self_collisions: bool = False):
        self.scene = CollisionScene(robot, self_collisions=self_collisions)
        self._boxes: list[tuple[str, Shape, pin.SE3]] = []
        self.robot = robot

    @property
    def obstacles(self) -> list[str]:
        return [name for name, _, _ in self._boxes]

    def add_box(self, name: str, pose_in_base: pin.SE3, half_extents: np.ndarray) -> None:
        """A fixed box obstacle (a counter, a wall) at ``pose_in_base``."""
        self._boxes.append((name, Shape.box(half_extents), pose_in_base))
        self.scene.set_obstacles(self._boxes)

    def clearance(self, positions: np.ndarray) -> Proximity:
        """The least distance between a robot link and a box at ``positions``."""
        found = self.scene.proximities(self.robot.check_positions(positions), Allowance({}), None, within=math.inf)
        obstacle_pairs = [p for p in found if p.obstacle in self.obstacles]
        return _least(obstacle_pairs, math.inf)
