"""The simulated kitchen: PyBullet bodies for the kitchen, the PR2 and the objects, stepped at
a fixed rate, with joint trajectories, grasps and cutting.

The PR2 is kinematic here: its arm and torso joints follow their trajectories exactly, one
physics step at a time (the trajectories already respect the velocity limits), and it does
not collide with the scene; what it holds moves with its gripper. Everything else is
simulated: objects rest on the worktops, slices fall where they are cut.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import pybullet

from cutpour.geometry import floor_thickness_for, placed_pose, slice_name
from cutpour.files.knowledge import ObjectKnowledge
from cutpour.kinematics import (PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, PR2_TORSO, JointTrajectory, RobotModel,
                                pose_from_xyz_rpy)
from cutpour.kinematics.base_motion import base_placement
from cutpour.kinematics.robot import PR2_GRIPPER_OPENING_M as GRIPPER_OPENING_M
from cutpour.robot_interface import GRAVITY_M_S2, WRIST_FORCE_RESOLUTION_N
from cutpour.files.scenario import Kitchen, Scenario
from cutpour.kinematics.reproducible import matmul, norm

from .bodies import dynamic_box, half_extents, object_body, particles
from .kitchen import build_kitchen
from .pr2 import PR2Body, connect, load_pr2
from .states import FINGER_JOINTS, finger_angle

__all__ = ["World", "SceneObject", "Grasp", "CutEvent"]

PHYSICS_HZ = 240
#: How far over its surface an object placed on one starts, to settle onto it (m).
DROP_GAP_M = 0.0005
CONTACT_M = 0.004
SOLVER_ITERATIONS = 5  # measured: as good a pour as 10, a third less time per step
GRAVITY = np.array([0.0, 0.0, -GRAVITY_M_S2])
SAWING_M = 0.06  # the blade's travel along its edge, inside a food, that saws through a tough one
SETTLE_MAX_S = 2.0  # the longest a new scene is stepped for its objects to come to rest (s)
RESTING_M_S = 0.005  # an object slower than this is at rest (m/s)
GRASP_MARGIN_M = 0.01  # how far outside an object's bounding box closing fingers still take it (m)


def _pose_from_bullet(position, orientation) -> pin.SE3:
    rotation = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    return pin.SE3(rotation, np.array(position))


def _bullet_from_pose(pose: pin.SE3) -> tuple[list, list]:
    quaternion = pin.Quaternion(pose.rotation)
    return pose.translation.tolist(), [quaternion.x, quaternion.y, quaternion.z, quaternion.w]


@dataclass
class SceneObject:
    """An object of the scene and the knowledge it was built from."""

    name: str
    knowledge: ObjectKnowledge
    body: int
    half: np.ndarray  # half extents in its own frame (m)

    @property
    def type(self) -> str:
        return self.knowledge.type


@dataclass
class Grasp:
    """An object held by a gripper: its pose in the gripper's frame is kept."""

    object: str
    offset: pin.SE3  # T_gripper^-1 T_object


@dataclass
class CutEvent:
    object: str
    slice: str
    thickness_m: float
    sim_time_s: float


@dataclass
class BeadTransfer:
    """Beads that were last inside one container (``source``) and arrived inside another
    (``target``) at ``sim_time_s``: the world's own record of what went where."""

    source: str
    target: str
    beads: int
    sim_time_s: float


@dataclass
class _Motion:
    trajectory: JointTrajectory
    indices: np.ndarray  # which degrees of freedom it moves
    started: float


@dataclass
class World:
    """One scene: build it with :meth:`build`, advance it with :meth:`step`."""

    client: int
    scenario: Scenario
    kitchen: Kitchen
    robot: PR2Body | None  # the PR2's PyBullet body, loaded only to be seen (GUI, video)
    kinematics: RobotModel
    base: pin.SE3  # the robot's base_footprint in the world
    objects: dict[str, SceneObject] = field(default_factory=dict)
    furniture: dict[str, list[int]] = field(default_factory=dict)  # surface name (and "walls") -> static bodies
    openings: dict[str, float] = field(default_factory=lambda: {"left": GRIPPER_OPENING_M, "right": GRIPPER_OPENING_M})
    grasps: dict[str, Grasp] = field(default_factory=dict)  # by arm
    cuts: list[CutEvent] = field(default_factory=list)
    time: float = 0.0
    positions: np.ndarray = field(default_factory=lambda: np.zeros(0))
    motions: dict[str, _Motion] = field(default_factory=dict)
    motions_begun: list[tuple[float, str]] = field(default_factory=list)  # (s, key) each motion commanded
    drive_motion: tuple[str, Any, float] | None = None  # the base's: (key, BasePath, started)
    contents: dict[str, list[int]] = field(default_factory=dict)  # container -> its particles' bodies
    transfers: list[BeadTransfer] = field(default_factory=list)  # the world's record of beads moving
    detection_noise: tuple[float, float, set] | None = None  # sigma m, sigma rad, objects (empty: all)
    noise_rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    force_noise_n: float = 0.0  # the wrist force sensor's noise (N, standard deviation), from a fault
    force_rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(1))
    bead_mass: dict[int, float] = field(default_factory=dict)  # bead -> its mass (kg), from its contents' knowledge
    _tough: dict[str, dict] = field(default_factory=dict)  # food -> how it resists the blade
    _sawn: dict[tuple[str, str], float] = field(default_factory=dict)  # (arm, food) -> blade travel along its edge
    _locked: set[str] = field(default_factory=set)  # arms whose joints do not follow their commands
    _bead_in: dict[int, str] = field(default_factory=dict)  # bead -> the container it was last inside
    bead_counts: dict[str, int] = field(default_factory=dict)  # container -> beads inside, at the last step
    _driven: set[str] = field(default_factory=set)  # held containers, moved by their velocities
    _armed: dict[tuple[str, str], bool] = field(default_factory=dict)
    _last_edge: dict[str, np.ndarray] = field(default_factory=dict)
    _gripper_poses: dict[str, tuple] = field(default_factory=dict)  # by arm: (joints and base, pose)
    _slices: dict[str, int] = field(default_factory=dict)

    # -- building -----------------------------------------------------------------------

    @classmethod
    def build(cls, scenario: Scenario, kitchen: Kitchen, knowledge: dict[str, ObjectKnowledge],
              gui: bool = False, show_robot: bool | None = None, leave_out: set[str] = frozenset(),
              before_bodies: Callable[[int], None] | None = None) -> "World":
        """The scene of ``scenario``. The PR2 is kinematic and collides with nothing, so its
        PyBullet body only matters to the eye: it is loaded when ``show_robot`` (default: with
        the GUI), and headless runs step faster without it. ``before_bodies`` is given the new
        client before anything is in it (a camera's renderer plugin must be loaded then)."""
        client = connect(gui)
        if before_bodies is not None:
            before_bodies(client)
        pybullet.resetSimulation(physicsClientId=client)
        pybullet.setGravity(*GRAVITY, physicsClientId=client)
        pybullet.setTimeStep(1.0 / PHYSICS_HZ, physicsClientId=client)
        # contacts from 4 mm (Bullet's default, 20 mm, pairs every bead of a pile with every
        # other: twice the cost per step for the same motion)
        pybullet.setPhysicsEngineParameter(deterministicOverlappingPairs=0, numSolverIterations=SOLVER_ITERATIONS,
                                           contactBreakingThreshold=CONTACT_M, physicsClientId=client)
        furniture = build_kitchen(client, kitchen)
        placement = scenario.robot
        yaw = math.radians(placement.base.yaw_deg)
        base = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([*placement.base.xy, 0.0]))
        robot = None
        if show_robot or (show_robot is None and gui):
            robot = load_pr2(client, (*placement.base.xy, 0.0), yaw, merge_fixed=True)
            robot.disable_collisions()
        kin = RobotModel.pr2()
        world = cls(client, scenario, kitchen, robot, kin, base, furniture=furniture)
        start = kin.neutral()
        start[kin.joint_index(PR2_TORSO)] = placement.torso
        start = kin.parked(start)
        world.positions = start
        if robot is not None:
            robot.set_joint_positions(kin.joint_names, start)
            for side in ("left", "right"):
                world.set_gripper(side, GRIPPER_OPENING_M)
        for name, placed in scenario.objects.items():
            if name not in leave_out:  # a `missing` fault
                world._add_object(name, knowledge[placed.type], placed)
        for tool in world.objects.values():  # a blade passes through food: cutting is geometric
            if tool.knowledge.tool is not None:
                for food in world.objects.values():
                    if "cut" in food.knowledge.affordances:
                        pybullet.setCollisionFilterPair(tool.body, food.body, -1, -1, 0, physicsClientId=client)
        for body in world._dynamic_bodies():
            # what rests may sleep: a pour's beads cost little until their container moves
            pybullet.changeDynamics(body, -1, activationState=pybullet.ACTIVATION_STATE_ENABLE_SLEEPING,
                                    physicsClientId=client)
        world._settle()
        for body in world._dynamic_bodies():  # settled: asleep now rather than after Bullet's 2 s
            pybullet.changeDynamics(body, -1, activationState=pybullet.ACTIVATION_STATE_SLEEP,
                                    physicsClientId=client)
        world._record_beads()  # where every bead starts
        return world

    def _settle(self) -> None:
        """Step until every object has come to rest (a quarter of a second at least, at most
        SETTLE_MAX_S: what is placed in the air falls first, into the sink if it is over it)."""
        bodies = self._dynamic_bodies()
        for step in range(int(SETTLE_MAX_S * PHYSICS_HZ)):
            pybullet.stepSimulation(physicsClientId=self.client)
            if step >= PHYSICS_HZ // 4 and step % 10 == 0 and all(
                    norm(pybullet.getBaseVelocity(b, physicsClientId=self.client)[0]) < RESTING_M_S
                    for b in bodies):
                break

    def _dynamic_bodies(self) -> list[int]:
        return [o.body for o in self.objects.values()] + self._beads()

    def _beads(self) -> list[int]:
        """Every bead of every container's contents."""
        return [b for beads in self.contents.values() for b in beads]

    def _wake(self, body: int) -> None:
        pybullet.changeDynamics(body, -1, activationState=pybullet.ACTIVATION_STATE_WAKE_UP,
                                physicsClientId=self.client)

    def _add_object(self, name: str, knowledge: ObjectKnowledge, placed) -> None:
        half = half_extents(knowledge)
        pose = placed_pose(placed, self.kitchen, half, gap_m=DROP_GAP_M)
        position, orientation = _bullet_from_pose(pose)
        body = object_body(self.client, knowledge, position, orientation)
        self.objects[name] = SceneObject(name, knowledge, body, half)
        container = knowledge.shape.container
        contents = placed.contents if placed.contents is not None else knowledge.contents
        if container is not None and contents is not None and contents.particles > 0:
            self.contents[name] = particles(self.client, pose.translation, container.radius - container.wall,
                                            pose.translation[2] - half[2] + floor_thickness_for(container),
                                            contents.particles,
                                            contents.radius, contents.mass)
            self.bead_mass.update({b: contents.mass for b in self.contents[name]})

    # -- reading --------------------------------------------------------------------------

    def object_pose(self, name: str) -> pin.SE3:
        body = self.objects[name].body
        return _pose_from_bullet(*pybullet.getBasePositionAndOrientation(body, physicsClientId=self.client))

    def frame_pose(self, frame: str, positions: np.ndarray | None = None) -> pin.SE3:
        """A kinematic frame of the robot in the world."""
        return self.base * self.kinematics.frame_pose(self.positions if positions is None else positions, frame)

    def to_base(self, pose: pin.SE3) -> pin.SE3:
        return self.base.actInv(pose)

    def holding(self, arm: str) -> str | None:
        grasp = self.grasps.get(arm)
        return grasp.object if grasp else None

    def moving(self, arm: str | None = None) -> bool:
        driving = self.drive_motion is not None
        if arm is None:
            return bool(self.motions) or driving
        return arm in self.motions or (driving and self.drive_motion[0] == arm)

    def detect(self, name: str) -> pin.SE3:
        """What detection sees of an object: its pose, with the detection noise when there is
        some (position and yaw; objects lie flat, so roll and pitch are seen right)."""
        pose = self.object_pose(name)
        if self.detection_noise is None:
            return pose
        sigma_m, sigma_rad, which = self.detection_noise
        if which and name not in which:
            return pose
        shift = self.noise_rng.normal(0.0, sigma_m, 3) * np.array([1.0, 1.0, 0.2])
        turn = pin.rpy.rpyToMatrix(0.0, 0.0, float(self.noise_rng.normal(0.0, sigma_rad)))
        return pin.SE3(matmul(turn, pose.rotation), pose.translation + shift)

    # -- what faults do (cutpour.world.injector.FaultHooks) ------------------------------------

    def seed_noise(self, seed: int) -> None:
        self.noise_rng = np.random.default_rng(seed)
        self.force_rng = np.random.default_rng([seed, 1])  # its own: detection draws as without it

    def add_detection_noise(self, sigma_m: float, sigma_rad: float, objects: set[str]) -> None:
        self.detection_noise = (sigma_m, sigma_rad, objects)

    def add_force_noise(self, sigma_n: float) -> None:
        self.force_noise_n = sigma_n

    def has_object(self, name: str) -> bool:
        return name in self.objects

    def resist(self, food: str, times: int, short_m: float) -> None:
        """``food`` stops a plain slice-down ``short_m`` above its bottom, ``times`` times."""
        self._tough[food] = {"times": times, "short": short_m}

    def lock_arm(self, arm: str) -> None:
        """The arm stops following its commands: its joints stay where they are, whatever is
        commanded (the robot finds out from the joint states it reads back)."""
        self._locked.add(arm)

    def unlock_arm(self, arm: str) -> None:
        self._locked.discard(arm)

    def displace(self, name: str, offset: np.ndarray) -> None:
        """Move an object by ``offset``, with what it holds (it is let go first if held)."""
        for arm in [a for a, g in self.grasps.items() if g.object == name]:
            self.release(arm)
        beads = self.contents.get(name, [])
        inside = [b for b, held in zip(beads, self._inside(name, self._positions(beads))) if held] \
            if beads else []  # they move with it
        for body in [self.objects[name].body, *inside]:
            position, orientation = pybullet.getBasePositionAndOrientation(body, physicsClientId=self.client)
            pybullet.resetBasePositionAndOrientation(body, (np.array(position) + offset).tolist(), orientation,
                                                     physicsClientId=self.client)
            self._wake(body)

    # -- acting ---------------------------------------------------------------------------

    def execute(self, key: str, trajectory: JointTrajectory) -> None:
        """Start following ``trajectory`` (its moving joints) from now; ``key`` names the motion."""
        moving = np.flatnonzero(np.any(np.abs(trajectory.positions - trajectory.positions[0]) > 1e-12, axis=0))
        self.motions[key] = _Motion(trajectory, moving, self.time)
        self.motions_begun.append((self.time, key))

    def stop(self, key: str) -> None:
        self.motions.pop(key, None)
        if self.drive_motion is not None and self.drive_motion[0] == key:
            self.drive_motion = None  # it stops where it is (a real base brakes in a few cm)

    def drive(self, key: str, path: Any) -> None:
        """Start driving the base along ``path`` (a BasePath of x, y, yaw) from now."""
        self.drive_motion = (key, path, self.time)
        self.motions_begun.append((self.time, key))

    def first_motion(self, key: str, since: float) -> float | None:
        """When the first motion named ``key`` commanded at or after ``since`` (s) began; None:
        none yet."""
        first = None
        for began, named in reversed(self.motions_begun):  # the latest last: only those since
            if began < since - 1e-9:
                break
            if named == key:
                first = began
        return first

    def attach(self, arm: str, name: str) -> None:
        gripper = self.frame_pose(PR2_GRIPPER_FRAMES[arm])
        self.grasps[arm] = Grasp(name, gripper.actInv(self.object_pose(name)))
        thing = self.objects[name]
        self._wake(thing.body)
        if thing.knowledge.shape.container is not None:
            # a container is driven by its velocity rather than teleported, so that what it
            # carries feels it move and stays on its bottom and walls
            self._driven.add(name)
        local = self.grasps[arm].offset.rotation  # the object's axes in the gripper's frame
        across = float(np.abs(matmul(local, 2 * self.objects[name].half))[1])  # its width between the fingers
        self.set_gripper(arm, min(across, GRIPPER_OPENING_M))

    def grasp(self, arm: str) -> str | None:
        """Close ``arm``'s fingers: the object between them (its bounding box around the
        fingertips, a round one closed across its axis) is held; else nothing is."""
        gripper = self.frame_pose(PR2_GRIPPER_FRAMES[arm])
        held_elsewhere = {g.object for a, g in self.grasps.items() if a != arm}
        best, best_distance = None, math.inf
        for name, thing in self.objects.items():
            if name in held_elsewhere:
                continue
            where = self.object_pose(name)
            local = where.actInv(gripper.translation)
            if np.any(np.abs(local) > thing.half + GRASP_MARGIN_M):
                continue
            container = thing.knowledge.shape.container
            if container is not None:  # round: the fingers must close across its axis, or it slips away
                across = abs(float(matmul(where.translation - gripper.translation, gripper.rotation[:, 1])))
                if across > 0.4 * container.radius:
                    continue
            distance = float(norm(local / (thing.half + GRASP_MARGIN_M)))
            if distance < best_distance:
                best, best_distance = name, distance
        if best is None:
            return None
        self.attach(arm, best)
        return best

    def held_mass(self, arm: str) -> float:
        """What ``arm`` holds, in kg: the object and the beads inside it (a wrist force sensor)."""
        name = self.holding(arm)
        if name is None:
            return 0.0
        body = self.objects[name].body
        mass = pybullet.getDynamicsInfo(body, -1, physicsClientId=self.client)[0]
        beads = self._beads()
        if beads:
            inside = self._inside(name, self._positions(beads))
            mass += sum(self.bead_mass[b] for b, held in zip(beads, inside) if held)
        return float(mass)

    def wrist_force(self, arm: str) -> float:
        """What ``arm``'s wrist force sensor reads (N): the weight of what the gripper holds, beads
        inside included, with the sensor's noise (a fault's), to its resolution. The hand's
        own weight is tared off; what moving the arm adds (it moves slowly while pouring) is
        left out."""
        load = GRAVITY_M_S2 * self.held_mass(arm)
        if self.force_noise_n > 0:
            load += float(self.force_rng.normal(0.0, self.force_noise_n))
        return round(load / WRIST_FORCE_RESOLUTION_N) * WRIST_FORCE_RESOLUTION_N

    def beads_inside(self, container: str) -> int:
        """How many beads (of any container) are inside ``container`` now."""
        beads = self._beads()
        if not beads or container not in self.objects or self.objects[container].knowledge.shape.container is None:
            return 0
        return int(np.count_nonzero(self._inside(container, self._positions(beads))))

    def release(self, arm: str) -> str | None:
        grasp = self.grasps.pop(arm, None)
        if grasp is not None:
            self._driven.discard(grasp.object)
            pybullet.resetBaseVelocity(self.objects[grasp.object].body, [0, 0, 0], [0, 0, 0],
                                       physicsClientId=self.client)
        self.set_gripper(arm, GRIPPER_OPENING_M)
        return grasp.object if grasp else None

    def _drive(self, body: int, pose: pin.SE3) -> None:
        """Give ``body`` the velocities that bring it to ``pose`` in one physics step (gravity,
        which the step adds, taken off). It is woken every step, since a sleeping body ignores
        its velocity, and what it carries wakes with it (Bullet wakes what touches it)."""
        self._wake(body)
        here = _pose_from_bullet(*pybullet.getBasePositionAndOrientation(body, physicsClientId=self.client))
        linear = (pose.translation - here.translation) * PHYSICS_HZ - GRAVITY / PHYSICS_HZ
        angular = pin.log3(matmul(pose.rotation, here.rotation.T)) * PHYSICS_HZ
        pybullet.resetBaseVelocity(body, linear.tolist(), angular.tolist(), physicsClientId=self.client)

    def set_gripper(self, arm: str, opening: float) -> None:
        """Open the fingers to ``opening`` m (what is seen and recorded; the grasp itself is the
        attachment)."""
        self.openings[arm] = opening
        if self.robot is None:
            return
        names = [n for n in FINGER_JOINTS[arm] if n in self.robot.joint_index]
        self.robot.set_joint_positions(names, np.full(len(names), finger_angle(opening)))

    def _positions(self, bodies: list[int]) -> np.ndarray:
        """The world positions of ``bodies`` (n x 3)."""
        return np.array([pybullet.getBasePositionAndOrientation(b, physicsClientId=self.client)[0] for b in bodies],
                        dtype=float).reshape(-1, 3)

    def _inside(self, container: str, points: np.ndarray) -> np.ndarray:
        """Which world ``points`` (n x 3) are inside ``container``'s cavity (its cylinder,
        opening up): the container's pose is read once for all of them."""
        thing = self.objects[container]
        pose = self.object_pose(container)
        local = matmul(points - pose.translation, pose.rotation)
        radius = thing.knowledge.shape.container.radius
        return (np.hypot(local[:, 0], local[:, 1]) < radius) & (np.abs(local[:, 2]) <= thing.half[2])

    def contacts(self, name: str) -> list[str]:
        """The objects (and "surface" for anything else) touching object ``name`` now."""
        bodies = {o.body: o.name for o in self.objects.values()}
        touching = set()
        for contact in pybullet.getContactPoints(bodyA=self.objects[name].body, physicsClientId=self.client):
            touching.add(bodies.get(contact[2], "surface"))
        return sorted(touching)

    def step(self, seconds: float) -> None:
        """Advance the world by ``seconds`` (whole physics steps), then note where the beads are."""
        for _ in range(max(1, round(seconds * PHYSICS_HZ))):
            self._physics_step()
        self._record_beads()

    def _bead_containers(self) -> dict[int, str | None]:
        """Every bead, and the container it is inside now (None: in the air, or spilled)."""
        beads = self._beads()
        now: dict[int, str | None] = dict.fromkeys(beads)
        if not beads:
            return now
        where = self._positions(beads)
        for name, thing in self.objects.items():
            if thing.knowledge.shape.container is not None:
                for bead, inside in zip(beads, self._inside(name, where)):
                    if inside:
                        now[bead] = name
        return now

    def _record_beads(self) -> None:
        """Keep the record of beads arriving in another container than the one they were last
        in (:class:`BeadTransfer`); a bead in the air is on its way, where it lands decides."""
        moves: dict[tuple[str, str], int] = {}
        now = self._bead_containers()
        self.bead_counts = {name: 0 for name, thing in self.objects.items() if thing.knowledge.shape.container}
        for container in now.values():
            if container is not None:
                self.bead_counts[container] += 1
        for bead, container in now.items():
            if container is None:
                continue
            last = self._bead_in.get(bead)
            if last is not None and last != container:
                moves[(last, container)] = moves.get((last, container), 0) + 1
            self._bead_in[bead] = container
        for (source, target), count in moves.items():
            self.transfers.append(BeadTransfer(source, target, count, round(self.time, 4)))

    def pour_outcomes(self) -> list[dict]:
        """Every container whose beads left it, measured from the world: where its own beads are
        now (in the container most of them went to, still in it, or spilled), with the record of
        the transfers. Nothing a node said is counted."""
        final = self._bead_containers()
        outcomes = []
        for source, beads in self.contents.items():
            ended = [final[b] for b in beads]
            if all(c == source for c in ended) and not any(t.source == source for t in self.transfers):
                continue  # nothing left it: no pour
            elsewhere = [c for c in ended if c not in (source, None)]
            target = max(set(elsewhere), key=elsewhere.count) if elsewhere else \
                next((t.target for t in self.transfers if t.source == source), None)
            n = len(beads)
            in_target = sum(1 for c in ended if c == target and target is not None)
            in_source = sum(1 for c in ended if c == source)
            moved = [t for t in self.transfers if t.source == source]
            outcomes.append({"source": source, "target": target, "particles": n,
                             "in_target": round(in_target / n, 4), "spilled": round((n - in_target - in_source) / n, 4),
                             "in_source": round(in_source / n, 4),
                             "transfers": [{"to": to, "beads": sum(t.beads for t in moved if t.target == to),
                                            "from_s": min(t.sim_time_s for t in moved if t.target == to),
                                            "to_s": max(t.sim_time_s for t in moved if t.target == to)}
                                           for to in dict.fromkeys(t.target for t in moved)]})
        return outcomes

    def _physics_step(self) -> None:
        self.time += 1.0 / PHYSICS_HZ
        finished = []
        frozen = None
        if self._locked:
            frozen = np.zeros(len(self.positions), dtype=bool)
            for arm in self._locked:
                frozen |= self.kinematics.joint_mask(PR2_ARM_JOINTS[arm])
        for key, motion in self.motions.items():
            sample = motion.trajectory.sample(self.time - motion.started)
            # a locked arm does not follow
            moving = motion.indices if frozen is None else motion.indices[~frozen[motion.indices]]
            self.positions[moving] = sample[moving]
            if self.time - motion.started >= motion.trajectory.duration:
                finished.append(key)
        for key in finished:
            del self.motions[key]
        if self.drive_motion is not None:
            key, path, started = self.drive_motion
            x, y, yaw = path.sample(self.time - started)
            self.base = base_placement((x, y, yaw))
            if self.robot is not None:
                pybullet.resetBasePositionAndOrientation(self.robot.body, [x, y, 0.0],
                                                         pybullet.getQuaternionFromEuler([0.0, 0.0, yaw]),
                                                         physicsClientId=self.client)
            if self.time - started >= path.duration:
                self.drive_motion = None
        if self.robot is not None and (self.motions or finished):
            self.robot.set_joint_positions(self.kinematics.joint_names, self.positions)
        for arm, grasp in self.grasps.items():
            pose = self._gripper_pose(arm) * grasp.offset
            body = self.objects[grasp.object].body
            if grasp.object in self._driven:
                self._drive(body, pose)
                continue
            position, orientation = _bullet_from_pose(pose)
            pybullet.resetBasePositionAndOrientation(body, position, orientation, physicsClientId=self.client)
            pybullet.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        pybullet.stepSimulation(physicsClientId=self.client)
        self._cut()

    # -- cutting --------------------------------------------------------------------------

    def blade_edge(self, arm: str) -> pin.SE3 | None:
        """The world pose of the edge of the tool ``arm`` holds, if it holds a tool."""
        name = self.holding(arm)
        if name is None or self.objects[name].knowledge.tool is None:
            return None
        edge = self.objects[name].knowledge.tool.edge
        return self.object_pose(name) * pose_from_xyz_rpy(edge.xyz, edge.rpy_deg)

    def _gripper_pose(self, arm: str) -> pin.SE3:
        """``arm``'s gripper frame in the world now. What it holds follows it every physics
        step, and the joints and the base stand still between motions: computed again only when
        either moved."""
        key = (self.positions.tobytes(), self.base.homogeneous.tobytes())
        kept = self._gripper_poses.get(arm)
        if kept is None or kept[0] != key:
            kept = self._gripper_poses[arm] = (key, self.frame_pose(PR2_GRIPPER_FRAMES[arm]))
        return kept[1]

    def _cut(self) -> None:
        if not self.grasps:
            return
        for arm in ("left", "right"):
            edge = self.blade_edge(arm)
            if edge is None:
                continue
            previous = self._last_edge.get(arm, edge.translation)
            self._last_edge[arm] = edge.translation.copy()
            motion = edge.translation - previous
            along = abs(float(matmul(motion, edge.rotation[:, 1])))  # along the blade (the edge frame's y): sawing
            # a blade cuts when it chops down, or saws its way down; a sideways sweep does not
            # (the geometric model's rule)
            descending = motion[2] < -1e-7
            chopping = descending and norm(motion[:2]) <= 0.5 * abs(motion[2])
            for food in [o for o in self.objects.values() if "cut" in o.knowledge.affordances]:
                if food.name == self.holding(arm):
                    continue
                local = self.object_pose(food.name).actInv(edge.translation)
                half = food.half
                key = (arm, food.name)
                if local[2] > half[2]:
                    self._armed[key] = True
                    self._sawn[key] = 0.0
                inside = abs(local[0]) < half[0] - 0.002 and abs(local[1]) < half[1] + 0.03
                if inside and local[2] < half[2]:
                    self._sawn[key] = self._sawn.get(key, 0.0) + along
                sawn = self._sawn.get(key, 0.0) >= SAWING_M
                tough = self._tough.get(food.name)
                if (self._armed.get(key) and tough and tough["times"] > 0 and not sawn and inside and descending
                        and local[2] <= -half[2] + tough["short"]):
                    # a tough food: the blade does not get through; the arm stops where it is
                    tough["times"] -= 1
                    self._armed[key] = False
                    self._stop_arm(arm)
                    continue
                if self._armed.get(key) and (chopping or (descending and sawn)) and inside \
                        and local[2] <= -half[2] + 0.004:
                    self._armed[key] = False
                    self._split(food, float(local[0]))

    def _stop_arm(self, arm: str) -> None:
        """Stop the motions that move ``arm`` (the blade is stuck)."""
        mask = self.kinematics.joint_mask(PR2_ARM_JOINTS[arm])
        for key in [k for k, m in self.motions.items() if np.any(mask[m.indices])]:
            del self.motions[key]

    def _split(self, food: SceneObject, x: float) -> None:
        """Split ``food`` at the plane ``x`` of its frame: the piece with the hold grasp (or the
        bigger one) keeps the name, the other becomes a new slice on the worktop."""
        pose = self.object_pose(food.name)
        half = food.half
        pieces = [(-half[0], x), (x, half[0])]
        holder = next((arm for arm, g in self.grasps.items() if g.object == food.name), None)
        if holder is not None:
            grip = self.grasps[holder].offset.inverse().translation[0]  # the gripper in the food's frame
            keep = 0 if pieces[0][0] <= grip <= pieces[0][1] else 1
        else:
            keep = 0 if (x + half[0]) >= (half[0] - x) else 1
        index = self._slices.get(food.name, 0) + 1
        self._slices[food.name] = index
        pybullet.removeBody(food.body, physicsClientId=self.client)
        names = {keep: food.name, 1 - keep: slice_name(food.name, index)}
        for i, (lo, hi) in enumerate(pieces):
            piece_half = np.array([(hi - lo) / 2, half[1], half[2]])
            # the slice falls away from the blade by a few millimetres, as a cut slice does
            shift = 0.0 if i == keep else (0.004 if i == 1 else -0.004)
            center = pose * np.array([(lo + hi) / 2 + shift, 0.0, 0.0])
            position, orientation = _bullet_from_pose(pin.SE3(pose.rotation, center))
            mass = food.knowledge.mass * (hi - lo) / (2 * half[0])
            body = dynamic_box(self.client, position, orientation, piece_half, mass, food.knowledge.color)
            for tool in self.objects.values():
                if tool.knowledge.tool is not None:
                    pybullet.setCollisionFilterPair(tool.body, body, -1, -1, 0, physicsClientId=self.client)
            self.objects[names[i]] = SceneObject(names[i], food.knowledge, body, piece_half)
        if holder is not None:
            gripper = self.frame_pose(PR2_GRIPPER_FRAMES[holder])
            self.grasps[holder] = Grasp(food.name, gripper.actInv(self.object_pose(food.name)))
        thickness = pieces[1 - keep][1] - pieces[1 - keep][0]
        self.cuts.append(CutEvent(food.name, names[1 - keep], float(thickness), self.time))

    def close(self) -> None:
        if pybullet.isConnected(self.client):
            pybullet.disconnect(self.client)
