"""``states.npz``: the robot and every object at every tick, for any tool to replay a run (a
viewer, an independent collision check) without cutpour.

The arrays (docs/states.md): ``t`` (T,) simulated s; ``joint_names`` (J,) and ``q`` (T, J),
every joint the world moves (torso, arms, the grippers' finger joints, radians and metres);
``base`` (T, 3) x, y, yaw; ``object_names`` (N,), every object that existed (slices appear as
they are cut); per object ``<name>.pose`` (T, 7) xyz + quaternion xyzw and ``<name>.extents``
(T, 3) its bounding box, NaN while it does not exist; ``object_shapes`` (N,) what each box
bounds (``box``, ``cylinder_x``/``_y``/``_z``, ``container``); ``held`` (T, 2) the index into
``object_names`` held by the right and the left gripper (-1 none); ``clearance`` (T,) the
least clearance (m) of the robot and what it holds to anything they may not touch, as the
planner's collision model measures it (capped at its 5 cm range; NaN before the first
motion); per container ``<name>.beads`` (T,) the beads inside it; ``grippers`` (T, 2, 3) where
the right and the left gripper's tool frame is in the world (m); ``clearance_between`` (T, 2)
the two bodies of that clearance ("" when nothing was within range), as cutpour.running.clearance
measures it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pybullet

__all__ = ["StateRecorder", "FINGER_JOINTS", "finger_angle"]

from cutpour.kinematics.robot import PR2_FINGER_JOINTS as FINGER_JOINTS
from cutpour.kinematics.robot import PR2_GRIPPER_FRAMES
from cutpour.kinematics.robot import pr2_finger_angle as finger_angle


def shape_name(knowledge: Any) -> str:
    """What an object's extents bound: ``box``, ``cylinder_x``/``_y``/``_z`` (its axis) or
    ``container`` (a cup or a bottle standing along z)."""
    shape = knowledge.shape
    if shape.container is not None:
        return "container"
    if shape.cylinder is not None:
        return f"cylinder_{shape.cylinder.axis}"
    return "box"


class StateRecorder:
    """Collects a world's state once per tick and writes states.npz."""

    def __init__(self, world: Any, clearance: Any = None):
        self.world = world
        self.measure_clearance = clearance  # () -> this tick's cutpour.running.clearance.Measured
        self.clearance: list[float] = []
        self.clearance_between: list[tuple[str, str]] = []
        self.joint_names = [*world.kinematics.joint_names, *FINGER_JOINTS["right"], *FINGER_JOINTS["left"]]
        self.t: list[float] = []
        self.q: list[np.ndarray] = []
        self.base: list[tuple[float, float, float]] = []
        self.held: list[tuple[int, int]] = []
        self.objects: dict[str, dict[int, tuple[np.ndarray, np.ndarray]]] = {}  # name -> tick -> (pose, extents)
        self.shapes: dict[str, str] = {}
        self.beads: dict[str, list[int]] = {}
        self.grippers: list[list[np.ndarray]] = []

    def record(self) -> None:
        world = self.world
        tick = len(self.t)
        self.t.append(float(world.time))
        fingers = [finger_angle(world.openings[arm]) for arm in ("right", "left") for _ in range(4)]
        self.q.append(np.concatenate([world.positions, fingers]))
        base = world.base
        self.base.append((float(base.translation[0]), float(base.translation[1]),
                          math.atan2(base.rotation[1, 0], base.rotation[0, 0])))
        for name, thing in world.objects.items():
            position, orientation = pybullet.getBasePositionAndOrientation(thing.body, physicsClientId=world.client)
            self.shapes.setdefault(name, shape_name(thing.knowledge))
            self.objects.setdefault(name, {})[tick] = (np.array([*position, *orientation]), 2 * thing.half)
        names = list(self.objects)
        self.held.append(tuple(names.index(world.holding(arm)) if world.holding(arm) in names else -1
                               for arm in ("right", "left")))
        for name, thing in world.objects.items():
            if thing.knowledge.shape.container is not None:
                self.beads.setdefault(name, [0] * tick)
        for name, counts in self.beads.items():  # as the world's own bead record counted them
            counts.append(world.bead_counts.get(name, 0))
        measured = self.measure_clearance() if self.measure_clearance else None
        self.clearance.append(float(measured.distance_m) if measured is not None else math.nan)
        self.clearance_between.append((measured.body, measured.obstacle) if measured is not None else ("", ""))
        self.grippers.append([world.frame_pose(PR2_GRIPPER_FRAMES[arm]).translation.copy() for arm in ("right", "left")])

    def write(self, path: Path) -> None:
        """states.npz, of every tick recorded whole (a run stopped at once by a second Ctrl-C
        may have been part way through recording one: that one is left out)."""
        ticks = min(len(self.t), len(self.q), len(self.base), len(self.held), len(self.clearance),
                    len(self.clearance_between), len(self.grippers))
        arrays: dict[str, np.ndarray] = {
            "t": np.array(self.t[:ticks]), "joint_names": np.array(self.joint_names),
            "q": np.array(self.q[:ticks]).reshape(ticks, -1),
            "base": np.array(self.base[:ticks]).reshape(ticks, 3), "object_names": np.array(list(self.objects)),
            "held": np.array(self.held[:ticks], dtype=np.int32).reshape(ticks, 2),
            "clearance": np.array(self.clearance[:ticks], dtype=float),
            "clearance_between": np.array(self.clearance_between[:ticks], dtype=str).reshape(ticks, 2),
            "object_shapes": np.array([self.shapes[n] for n in self.objects]),
            "grippers": np.array(self.grippers[:ticks], dtype=float).reshape(ticks, 2, 3),
        }
        for name, frames in self.objects.items():
            pose, extents = np.full((ticks, 7), np.nan), np.full((ticks, 3), np.nan)
            for tick, (p, e) in frames.items():
                if tick < ticks:
                    pose[tick], extents[tick] = p, e
            arrays[f"{name}.pose"], arrays[f"{name}.extents"] = pose, extents
        for name, counts in self.beads.items():
            arrays[f"{name}.beads"] = np.array((counts + [0] * (ticks - len(counts)))[:ticks], dtype=np.int32)
        np.savez_compressed(path, **arrays)

