"""What a motion may not pass through, and which contacts it may make.

The robot plans against its own picture of the space around it: the kitchen's map (every
worktop a solid counter from the floor up, the sink basin, the walls), each object where
detection sees it now, and what its grippers hold where it remembers grasping them. The
contacts a motion may make are stated here, once for every leaf:

- the fingers (and palm) on the object their gripper holds, is closing on or has just let go
  of, at any depth;
- while holding or taking an object, those fingers, and the object itself, on the surface
  under it, no deeper than :data:`SURFACE_TOUCH_M` (a food held for cutting lies on its
  board; a cup put down touches its worktop);
- the blade in the food being cut and its slices, and no nearer to the surface under that
  food than :data:`BLADE_ABOVE_SURFACE_M`.

Everything else keeps :data:`~cutpour.kinematics.collision.SAFETY_MARGIN_M`; a contact the
robot is already in when a motion starts (a fault moved an object into its fingers) may be
left, never deepened.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.geometry import furniture_boxes, is_slice_of
from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, FrameTask, MotionError, cartesian_motion, solve_pose
from cutpour.kinematics.robot import pr2_finger_angle
from cutpour.kinematics.inverse import IKResult
from cutpour.kinematics.collision import TOUCH, Allowance, CollisionScene, PathCheck, Shape

from .reach import REACH_TOLERANCE, held_now
from .state import CLEAR_WAYS_KEPT, KeptAnswers

if TYPE_CHECKING:
    from .state import PlanningState

__all__ = ["Rehearsal", "clear_of_surface", "surface_height", "planning_scene", "allowance", "closing_on", "putting_down", "cutting", "Guard", "object_shape", "Contacts",
           "SURFACE_TOUCH_M", "BLADE_ABOVE_SURFACE_M"]

#: How deep fingers, or the object they hold, may press into the surface under it (m).
SURFACE_TOUCH_M = -0.005
#: The least height of a blade over the surface under the food it cuts (m): 2 mm, less half a
#: millimetre for the map's and detection's rounding (the slice-down pose is 2 mm up).
BLADE_ABOVE_SURFACE_M = 0.0015

_ARMS = ("left", "right")
_TURN_TO = {"z": pin.SE3.Identity(),
            "x": pin.SE3(pin.rpy.rpyToMatrix(0.0, math.pi / 2, 0.0), np.zeros(3)),
            "y": pin.SE3(pin.rpy.rpyToMatrix(-math.pi / 2, 0.0, 0.0), np.zeros(3))}


def object_shape(seen: Any) -> tuple[Shape, pin.SE3]:
    """The collision shape of a perceived object and its placement in the object's frame: a
    cylinder or a container as a cylinder (a cup is solid to the arm), anything else its box."""
    shape = seen.knowledge.shape
    if shape.cylinder is not None:
        c = shape.cylinder
        return Shape.cylinder(c.radius, 2 * seen.half["xyz".index(c.axis)]), _TURN_TO[c.axis]
    if shape.container is not None:
        return Shape.cylinder(shape.container.radius, 2 * seen.half[2]), pin.SE3.Identity()
    return Shape.box(seen.half), pin.SE3.Identity()


def planning_scene(state: PlanningState) -> tuple[CollisionScene, dict[str, pin.SE3]]:
    """The run's collision scene, brought up to date with what the robot senses and remembers,
    and where it places each object now (one detection each; a held one by its grasp)."""
    cache = state.cache
    scene = cache.scene
    if scene is None:
        scene = cache.scene = CollisionScene(state.robot)
    world = state.senses
    scene.set_base(world.base)
    held = _held(state)
    obstacles = [(box.part_of if box.part_of != "walls" else "wall", Shape.box(box.half),
                  pin.SE3(np.eye(3), np.array(box.center))) for box in _furniture(state)]
    poses: dict[str, pin.SE3] = {}
    for arm, name in held.items():
        poses[name] = state.frame_pose(PR2_GRIPPER_FRAMES[arm]) * held_now(state, arm).in_gripper
    for name in world.visible():
        if name in poses:
            continue
        shape, placement = object_shape(world.perceive(name))
        poses[name] = world.detect(name)
        obstacles.append((name, shape, poses[name] * placement))
    scene.set_obstacles(obstacles)
    for arm in _ARMS:
        scene.set_fingers(arm, pr2_finger_angle(world.gripper_opening(arm)))
    for arm in _ARMS:
        if arm in held:
            thing = state.grasps[arm]
            shape, placement = object_shape(world.perceive(thing.name))
            scene.hold(arm, thing.name, shape, thing.in_gripper * placement)
        else:
            scene.let_go(arm)
    return scene, poses


def _held(state: PlanningState) -> dict[str, str]:
    """What each gripper holds by the robot's own record of its grasps, where it still feels it."""
    out = {}
    for arm in _ARMS:
        thing = state.holds(arm)
        if thing is not None and state.senses.perceive(thing.name):
            out[arm] = thing.name
    return out


def _furniture(state: PlanningState) -> list:
    boxes = state.cache.furniture
    if boxes is None:
        boxes = state.cache.furniture = furniture_boxes(state.kitchen) if state.kitchen else []
    return boxes


def surface_under(state: PlanningState, pose: pin.SE3 | None) -> str | None:
    """The surface of the map whose footprint holds ``pose`` (its world x, y)."""
    kitchen = state.kitchen
    if kitchen is None or pose is None:
        return None
    position = pose.translation
    for name, surface in kitchen.surfaces.items():
        if all(abs(position[i] - surface.center[i]) <= surface.size[i] / 2 for i in (0, 1)):
            return name
    return None


def surface_height(state: PlanningState, surface: str | None) -> float | None:
    """The height of a surface's top in the map (m), None for no surface."""
    kitchen = state.kitchen
    return None if surface is None or kitchen is None else float(kitchen.surfaces[surface].height)


def clear_of_surface(state: PlanningState, arm: str, grasp: pin.SE3, width: float, floor_z: float | None,
                     into: float = 0.0) -> pin.SE3:
    """``grasp`` (a gripper pose from above) raised as far as it takes for the fingers, closed
    on a ``width`` m wide object, to reach no lower than ``into`` m under the height
    ``floor_z`` (a worktop; a knife's own bottom, which goes down to the board when it cuts):
    a thin knife is taken higher up its handle."""
    if floor_z is None:
        return grasp
    scene = state.cache.scene or planning_scene(state)[0]
    reach = scene.lowest_finger_point(arm, pr2_finger_angle(width))
    lowest = grasp.translation[2] + reach * grasp.rotation[2, 0]  # along the approach axis
    deficit = floor_z - into - lowest
    if deficit <= 0:
        return grasp
    return pin.SE3(grasp.rotation, grasp.translation + np.array([0.0, 0.0, deficit]))


#: How deep a grasp plans its fingertips into the surface under what it takes (m): within
#: :data:`SURFACE_TOUCH_M`, with two millimetres for the motion's tracking.
GRASP_TIPS_INTO_M = 0.003


#: Contacts a motion adds to the standing ones: a function of the planning state and of where the
#: objects are now (by name), giving floors by (body, obstacle).
Contacts = Callable[[Any, dict[str, pin.SE3]], dict[tuple[str, str], float]]


def allowance(state: PlanningState, poses: dict[str, pin.SE3], extra: Contacts | None = None) -> Allowance:
    """The contacts every motion may make now (see the module's rules), and ``extra`` ones."""
    floors: dict[tuple[str, str], float] = {}
    for arm, name in _held(state).items():
        floors[(f"{arm} gripper", name)] = TOUCH
        surface = surface_under(state, poses.get(name))
        if surface is not None:
            floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
            floors[(name, surface)] = SURFACE_TOUCH_M
    if extra is not None:
        floors.update(extra(state, poses))
    return Allowance(floors)


def closing_on(arm: str, name: str) -> Contacts:
    """The contacts of ``arm``'s fingers closing on object ``name``."""

    def contacts(state: PlanningState, poses: dict[str, pin.SE3]) -> dict[tuple[str, str], float]:
        floors = {(f"{arm} gripper", name): TOUCH}
        surface = surface_under(state, poses.get(name))
        if surface is not None:
            floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
        return floors

    return contacts


def putting_down(arm: str, name: str, surface: str | None) -> Contacts:
    """The contacts of an object put down on ``surface`` (and of the fingers letting it go)."""

    def contacts(state: PlanningState, poses: dict[str, pin.SE3]) -> dict[tuple[str, str], float]:
        if surface is None:
            return {}
        return {(name, surface): SURFACE_TOUCH_M, (f"{arm} gripper", surface): SURFACE_TOUCH_M}

    return contacts


def cutting(knife: str, food: str) -> Contacts:
    """The contacts of a blade cutting ``food``: the food and the slices cut from it; over the
    surface under the food, the blade no nearer than BLADE_ABOVE_SURFACE_M and the fingers
    holding the knife as a held object's may be (wherever the knife is when the motion is
    planned: one carried in from beside the worktop comes down to it)."""

    def contacts(state: PlanningState, poses: dict[str, pin.SE3]) -> dict[tuple[str, str], float]:
        floors = {(knife, piece): TOUCH for piece in poses if piece == food or is_slice_of(piece, food)}
        surface = surface_under(state, poses.get(food))
        if surface is not None:
            floors[(knife, surface)] = BLADE_ABOVE_SURFACE_M
            for arm, name in _held(state).items():
                if name == knife:
                    floors[(f"{arm} gripper", surface)] = SURFACE_TOUCH_M
        return floors

    return contacts


class Guard:
    """One motion's collision rules: the scene, the contacts allowed and the joints that move.
    It gives an IK step its distance constraints and checks a planned trajectory."""

    def __init__(self, scene: CollisionScene, allowed: Allowance, moving: np.ndarray,
                 kept: KeptAnswers | None = None):
        self.scene, self.allowed, self.moving = scene, allowed, moving
        self.kept = kept if kept is not None else KeptAnswers(CLEAR_WAYS_KEPT)  # the run's, from its state
        # the scene as this motion was planned in: a planner that thinks on afterwards moves the
        # shared scene about (its what-ifs), and a motion is measured by what it was planned in
        self.planned_in = scene.snapshot()

    def _question(self, robot: Any) -> tuple:
        """What an answer kept off obstacles depends on besides what was asked: the model, the
        scene's state, the contacts allowed, the joints whose bodies are kept off."""
        return (id(robot), self.scene.state_key(), self.allowed.key, np.asarray(self.moving, dtype=bool).tobytes())

    def solve(self, robot: Any, task: FrameTask, seed: np.ndarray, active: np.ndarray | None = None,
              max_iterations: int = 400) -> IKResult:
        """IK of ``task`` from ``seed``, only the ``active`` joints free (default: the moving
        ones), every step kept off obstacles by the distance constraints (:func:`solve_pose`
        with ``avoid``). A search asks the same question again and again (the same grasp from
        the same joints, for each place and side it tries): the scene keeps each answer by its
        exact question, the scene's state and the contacts allowed included."""
        seed = np.asarray(seed, dtype=float)
        active = self.moving if active is None else active
        question = (*self._question(robot), "solve", np.asarray(active, dtype=bool).tobytes(), task.frame,
                    task.target.homogeneous.tobytes(), task.position_cost.tobytes(), task.orientation_cost.tobytes(),
                    seed.tobytes(), max_iterations)
        answer = self.kept(question, lambda: solve_pose(robot, [task], seed, active=active, max_iterations=max_iterations,
                                                        avoid=self.constraints, **REACH_TOLERANCE))
        return dataclasses.replace(answer, positions=answer.positions.copy())  # the kept answer stays as it was

    def line(self, robot: Any, start: np.ndarray, goals: dict[str, pin.SE3], **options: Any) -> np.ndarray:
        """Where the joints end when each frame of ``goals`` goes straight to its goal from
        ``start``, kept off obstacles (:func:`cartesian_motion` with ``options``); MotionError
        when no such motion exists. Kept by the exact question, as :meth:`solve` keeps its
        answers: a check of a pour or a cut from each place tried follows the same lines."""
        start = np.asarray(start, dtype=float)
        frames = [(name, robot.model.frames[robot.frame_id(name)], goal) for name, goal in goals.items()]
        asked = tuple((k, v.tobytes() if isinstance(v, np.ndarray) else repr(v)) for k, v in sorted(options.items()))
        question = (*self._question(robot), "line", start.tobytes(), asked,
                    tuple((name, frame.parentJoint, frame.placement.homogeneous.tobytes(), goal.homogeneous.tobytes())
                          for name, frame, goal in frames))
        final = self.kept(question, lambda: cartesian_motion(robot, start, goals, avoid=self.constraints,
                                                             **options).final)
        return final.copy()

    @classmethod
    def for_arms(cls, state: PlanningState, arms: Iterable[str], extra: Contacts | None = None) -> "Guard":
        mask = np.zeros(state.robot.nv, dtype=bool)
        for arm in arms:
            mask |= state.robot.joint_mask(PR2_ARM_JOINTS[arm])
        scene, poses = planning_scene(state)
        allowed = allowance(state, poses, extra)
        # a contact the robot is in already (something was moved into its fingers) may be left,
        # never deepened
        stuck = scene.contacts_in(state.senses.joint_positions(), allowed, mask)
        return cls(scene, allowed.merged(stuck) if stuck else allowed, mask, state.cache.clear_ways)

    def constraints(self, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        return self.scene.constraints(positions, self.allowed, self.moving)

    def check(self, positions: np.ndarray, deepest: bool = False) -> PathCheck:
        """The path's check; ``deepest``: go on past the first collision to the deepest (what a
        failure names), else stop at the first."""
        return self.scene.check_path(positions, self.allowed, stop_at_first=not deepest)

    def first_collision(self, positions: np.ndarray) -> Any:
        """The deepest collision of the moving bodies at ``positions`` (None: clear)."""
        found = [p for p in self.scene.proximities(positions, self.allowed, self.moving, within=0.0) if p.colliding]
        return min(found, key=lambda p: p.distance_m - p.floor_m) if found else None

    def clear(self, positions: np.ndarray) -> bool:
        return self.first_collision(positions) is None


#: How much deeper than its floor a collision of a hand at a pose must be for no other arm
#: configuration over that pose to be clear of it (m): two IK answers within REACH_TOLERANCE
#: (0.1 mm, 1 mrad) of one pose put a point 0.35 m out on the hand (a held knife's tip) at
#: most 0.9 mm apart.
HAND_AT_POSE_SLACK_M = 0.002
#: How many iterations a rehearsal's IK kept off obstacles gets, over all its restarts: one
#: that fails runs them all (about 0.6 ms each), and most find their answer within a few tens.
#: On the four contract sweeps' first 12 cases (seeds 3 and 5, not the sweeps' own), the 91
#: resolvers that may move decided the same with 100 as with 400, in 30% less time.
REHEARSAL_AVOIDING_ITERATIONS = 100
#: How many other arm configurations (IK from seeded random starts) a rehearsal tries for a
#: pose the arm reaches only through something from where it is.
REHEARSAL_RESTARTS = 6
REHEARSAL_SEED = 11


class Rehearsal:
    """A resolver's plan tried in the configurations it will put both arms in at once.

    A resolver checks each key pose's reach one arm at a time; the arms meet only when both
    are where the plan puts them together (the knife over a slice while the other hand holds
    the food). Within ``with Rehearsal(...)`` the planning scene is as the plan will make it:
    the grippers holding ``held`` (by arm: the object and its pose in the gripper), taken off
    the obstacles, the fingers closed on ``fingers`` (by arm: a width, m), and ``floors``
    allowed besides the safety margin. A configuration that collides is solved again with the
    IK's distance constraints, as a motion would be.
    """

    def __init__(self, state: PlanningState, held: dict[str, tuple[str, pin.SE3]], fingers: dict[str, float],
                 floors: dict[tuple[str, str], float]):
        self.state, self.held, self.fingers, self.allowed = state, held, fingers, Allowance(floors)

    def __enter__(self) -> "Rehearsal":
        self.scene, _ = planning_scene(self.state)
        for arm, (name, in_gripper) in self.held.items():
            self.scene.remove_obstacle(name)
            shape, placement = object_shape(self.state.senses.perceive(name))
            self.scene.hold(arm, name, shape, in_gripper * placement)
        for arm, width in self.fingers.items():
            self.scene.set_fingers(arm, pr2_finger_angle(width))
        return self

    def __exit__(self, *exc: Any) -> None:
        planning_scene(self.state)  # the scene as the robot senses it again

    def clash(self, positions: np.ndarray) -> Any:
        """The deepest collision at ``positions`` (None: clear)."""
        found = [p for p in self.scene.proximities(positions, self.allowed, None, within=0.0) if p.colliding]
        return min(found, key=lambda p: p.distance_m - p.floor_m) if found else None

    def hand_in_the_way(self, arm: str, positions: np.ndarray, mask: np.ndarray) -> Any:
        """What ``arm``'s hand, or what it holds, collides with at ``positions`` (reaching a
        pose), among what the arm's joints do not move, deeper than the IK's tolerance could
        account for: the hand is where the pose puts it, so every configuration reaching that
        pose collides (None: no such collision)."""
        robot = self.state.robot
        wrist = robot.model.frames[robot.frame_id(PR2_GRIPPER_FRAMES[arm])].parentJoint
        return self.scene.fixed_collision(positions, self.allowed, mask, wrist, HAND_AT_POSE_SLACK_M)

    def path_clash(self, start: np.ndarray, end: np.ndarray, samples: int) -> Any:
        """The first collision along the straight joint move from ``start`` to ``end``, checked
        at ``samples`` configurations after the start (None: clear); a continuous joint turns
        the short way, as ``joint_motion`` turns it."""
        end = self.state.robot.nearest_turn(end, start)
        for f in np.linspace(0.0, 1.0, samples + 1)[1:]:
            hit = self.clash(start + f * (end - start))
            if hit is not None:
                return hit
        return None

    def settle(self, arm: str, target_world: pin.SE3, found: np.ndarray, seed: np.ndarray
               ) -> tuple[np.ndarray | None, Any]:
        """``seed`` with ``arm``'s joints where they reach ``target_world`` clear of everything:
        from ``seed`` on (as the motion from there goes), else as a reach check ``found``
        them; (None, the collision found) when neither is clear."""
        again = self.clear_pose(arm, target_world, seed)
        if again is not None:
            return again, None
        q = seed.copy()
        mask = self.state.robot.joint_mask(PR2_ARM_JOINTS[arm])
        q[mask] = found[mask]
        hit = self.clash(q)
        return (q, None) if hit is None else (None, hit)

    def going_on(self, arm: str, over: pin.SE3, at: np.ndarray, go: Callable[[np.ndarray, Any], Any],
                 restarts: int, seed: int) -> tuple[np.ndarray | None, MotionError | None]:
        """The first configuration with ``arm``'s gripper at ``over`` (world) from which the
        motion ``go`` exists (``go(positions, guard)`` plans it kept off obstacles by ``guard``,
        raising MotionError when it cannot): ``at`` (as rehearsed), else
        one of ``restarts`` others solved from random starts drawn with ``seed`` and clear of
        everything; (None, the first MotionError) when none. Near the end of the reach, or a
        singularity, the key poses each have an IK solution while no arm motion goes straight
        from one to the next, and one configuration's lines jump where another's do not."""
        robot = self.state.robot
        mask = robot.joint_mask(PR2_ARM_JOINTS[arm])
        guard = Guard(self.scene, self.allowed, mask, self.state.cache.clear_ways)
        task = FrameTask(PR2_GRIPPER_FRAMES[arm], self.state.senses.base.actInv(over))
        rng = np.random.default_rng(seed)
        first = None
        for attempt in range(1 + restarts):
            positions = at
            if attempt > 0:
                found = guard.solve(robot, task, np.where(mask, robot.random_positions(rng), at))
                if not found.success or self.clash(found.positions) is not None:
                    continue
                positions = found.positions
            try:
                go(positions, guard)
            except MotionError as error:
                first = first or error
                continue
            return positions, None
        return None, first

    def clear_pose(self, arm: str, target_world: pin.SE3, seed: np.ndarray) -> np.ndarray | None:
        """Joint positions putting ``arm``'s gripper at ``target_world``, the rest as in ``seed``,
        clear of everything: solved from ``seed``, else kept off what it meets on the way, as a
        motion's IK is (None: neither is clear)."""
        state = self.state
        mask = state.robot.joint_mask(PR2_ARM_JOINTS[arm])
        task = FrameTask(PR2_GRIPPER_FRAMES[arm], state.senses.base.actInv(target_world))
        result = solve_pose(state.robot, [task], seed, active=mask, max_iterations=400, **REACH_TOLERANCE)
        if result.success and self.clash(result.positions) is None:
            return result.positions
        if result.success and self.hand_in_the_way(arm, result.positions, mask) is not None:
            return None  # no other configuration over the same pose puts the hand elsewhere
        result = Guard(self.scene, self.allowed, mask, state.cache.clear_ways).solve(
            state.robot, task, seed, max_iterations=REHEARSAL_AVOIDING_ITERATIONS)
        if result.success and self.clash(result.positions) is None:
            return result.positions
        # from where the arm is, IK may only find configurations through something (an elbow
        # down into the worktop); the motion that gets there tries other arm configurations too
        rng = np.random.default_rng(REHEARSAL_SEED)
        for _ in range(REHEARSAL_RESTARTS):
            start = np.where(mask, state.robot.random_positions(rng), seed)
            result = solve_pose(state.robot, [task], start, active=mask, max_iterations=400, **REACH_TOLERANCE)
            if result.success and self.clash(result.positions) is None:
                return result.positions
        return None
