"""An independent check of a run: its ``states.npz`` replayed in PyBullet, knowing nothing of
the planner.

The PR2 of the URDF (PyBullet's convex hulls of its meshes) is set to every recorded joint
state at the recorded base pose; the kitchen's furniture is built as the world builds it, and
every object as a box of its recorded extents (a cylinder or a container as a cylinder), at
its recorded pose. PyBullet's closest points then measure how deep each robot link, and each
held object, goes into anything else. Which contacts are allowed is decided here, from the
states alone, never from a list the planner wrote:

- a gripper's palm and fingers may touch the object it holds, from
  :data:`GRASP_WINDOW_S` before it holds it (closing on it) until that long after (letting go);
- two objects held at once may touch each other (a blade in the food the other hand holds),
  and a held object the slices cut from the other (``<food>_slice_<n>``);
- nothing else: a robot link or a held object more than :data:`PENETRATION_M` inside furniture,
  an object, or a link of the other arm is a collision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cutpour.geometry import is_slice_of

__all__ = ["replay", "ReplayResult", "PENETRATION_M", "GRASP_WINDOW_S"]

#: Deeper than this into anything not allowed is a collision (m).
PENETRATION_M = 0.005
#: How long before and after holding an object its gripper's fingers may touch it (s).
GRASP_WINDOW_S = 1.0
_FAR = [100.0, 100.0, -100.0]


@dataclass
class ReplayResult:
    """Frames with a collision, of how many, and the deepest (depth m, body, other, time s)."""

    frames: int = 0
    of: int = 0
    deepest: tuple[float, str, str, float] = (0.0, "", "", 0.0)
    worst: dict[tuple[str, str], float] = field(default_factory=dict)  # deepest per pair

    def as_row(self) -> dict:
        depth, body, other, at = self.deepest
        return {"frames": self.frames, "of": self.of, "deepest_mm": round(depth * 1000, 1), "link": body,
                "into": other, "at_s": round(at, 2)}


def _gripper_link(name: str) -> str | None:
    """The arm whose gripper (palm, fingers) the link is, else None."""
    if "_gripper_" in name and name[:2] in ("l_", "r_"):
        return "left" if name[0] == "l" else "right"
    return None


def _arm_link(name: str) -> str | None:
    if name[:2] in ("l_", "r_") and any(part in name for part in ("shoulder", "upper_arm", "elbow", "forearm",
                                                                   "wrist", "gripper")):
        return "left" if name[0] == "l" else "right"
    return None


def replay(states: Path | str, kitchen: object, threshold: float = PENETRATION_M) -> ReplayResult:
    """Replay ``states`` (a states.npz) in the ``kitchen`` it was run in."""
    import pybullet

    from cutpour.world.kitchen import build_kitchen
    from cutpour.world.pr2 import load_pr2

    with np.load(states) as archive:  # every array read once: an npz decompresses on each access
        data = {key: archive[key] for key in archive.files}
    names = [str(n) for n in data["object_names"]]
    shapes = [str(s) for s in data["object_shapes"]] if "object_shapes" in data else ["box"] * len(names)
    times, held = data["t"], data["held"]
    client = pybullet.connect(pybullet.DIRECT)
    try:
        furniture = {body: name for name, bodies in build_kitchen(client, kitchen).items() for body in bodies}
        x, y, yaw = data["base"][0]
        robot = load_pr2(client, (float(x), float(y), 0.0), float(yaw))
        joints = [str(n) for n in data["joint_names"] if str(n) in robot.joint_index]
        columns = [[str(n) for n in data["joint_names"]].index(n) for n in joints]
        link_names = {index: name for name, index in robot.link_index.items()}
        link_names[-1] = "base_link"
        bodies: dict[str, int] = {}
        sizes: dict[str, np.ndarray] = {}
        shape_of = dict(zip(names, shapes))
        # when each arm holds what (to allow its fingers on it around those times)
        holding = {arm: {names[i]: times[held[:, column] == i] for i in set(held[:, column].tolist()) if i >= 0}
                   for column, arm in enumerate(("right", "left"))}
        result = ReplayResult(of=len(times))
        arm_links = {arm: [i for i, n in link_names.items() if _arm_link(n) == arm] for arm in ("left", "right")}
        for k, t in enumerate(times):
            robot.set_joint_positions(joints, data["q"][k][columns])
            pybullet.resetBasePositionAndOrientation(robot.body, [float(data["base"][k][0]), float(data["base"][k][1]),
                                                                  0.0],
                                                     pybullet.getQuaternionFromEuler([0, 0, float(data["base"][k][2])]),
                                                     physicsClientId=client)
            held_now = {arm: (names[held[k, c]] if held[k, c] >= 0 else None) for c, arm in enumerate(("right", "left"))}
            for name in names:
                pose, extents = data[f"{name}.pose"][k], data[f"{name}.extents"][k]
                if not np.isnan(extents).any() and (name not in sizes or np.abs(sizes[name] - extents).max() > 1e-6):
                    if name in bodies:  # a loaf is shorter after each cut
                        pybullet.removeBody(bodies[name], physicsClientId=client)
                    bodies[name], sizes[name] = _object_body(pybullet, client, shape_of[name], extents), extents
                if name not in bodies:
                    continue
                if np.isnan(pose).any():
                    pybullet.resetBasePositionAndOrientation(bodies[name], _FAR, [0, 0, 0, 1], physicsClientId=client)
                else:
                    pybullet.resetBasePositionAndOrientation(bodies[name], pose[:3].tolist(), pose[3:].tolist(),
                                                             physicsClientId=client)
            near = {arm: {n for n, when in holding[arm].items() if _within(when, t, GRASP_WINDOW_S)} for arm in holding}
            worst = 0.0

            def note(depth: float, body: str, other: str) -> None:
                nonlocal worst
                worst = max(worst, depth)
                key = (body, other)
                result.worst[key] = max(result.worst.get(key, 0.0), depth)
                if depth > result.deepest[0]:
                    result.deepest = (depth, body, other, float(t))

            # robot links against furniture and objects
            others = [(b, n, "furniture") for b, n in furniture.items()] + [(b, n, "object") for n, b in bodies.items()]
            for body, other, kind in others:
                for contact in pybullet.getClosestPoints(robot.body, body, 0.0, physicsClientId=client):
                    link = link_names.get(contact[3], "base_link")
                    arm = _gripper_link(link)
                    if kind == "object" and arm is not None and other in near[arm]:
                        continue
                    note(-contact[8], link, other)
            # held objects against everything but their own gripper and what they may touch
            held_names = {n for n in held_now.values() if n}
            for arm, name in held_now.items():
                if name is None:
                    continue
                other_held = held_now["left" if arm == "right" else "right"]
                allowed = set()
                if other_held:
                    allowed = {other_held} | {n for n in names if is_slice_of(n, other_held)}
                for body, other, kind in others:
                    if other == name or other in allowed or (kind == "object" and other in held_names - {name}
                                                             and other in allowed):
                        continue
                    for contact in pybullet.getClosestPoints(bodies[name], body, 0.0, physicsClientId=client):
                        note(-contact[8], name, other)
                for contact in pybullet.getClosestPoints(bodies[name], robot.body, 0.0, physicsClientId=client):
                    link = link_names.get(contact[4], "base_link")
                    if _gripper_link(link) == arm:
                        continue
                    note(-contact[8], name, link)
            # the two arms against each other: only links whose bounding boxes meet can touch
            boxes = {side: np.array([sum(pybullet.getAABB(robot.body, link, physicsClientId=client), ())
                                     for link in arm_links[side]]).reshape(-1, 6) for side in ("left", "right")}
            left, right = boxes["left"], boxes["right"]
            meet = np.all((left[:, None, :3] <= right[None, :, 3:]) & (right[None, :, :3] <= left[:, None, 3:]), axis=2)
            for i, j in zip(*np.nonzero(meet)):
                a, b = arm_links["left"][i], arm_links["right"][j]
                for contact in pybullet.getClosestPoints(robot.body, robot.body, 0.0, a, b, physicsClientId=client):
                    note(-contact[8], link_names[a], link_names[b])
            result.frames += worst > threshold
        return result
    finally:
        pybullet.disconnect(client)


def _within(times: np.ndarray, t: float, window: float) -> bool:
    """Whether any of the sorted ``times`` is within ``window`` of ``t``."""
    at = int(np.searchsorted(times, t))
    return any(abs(float(times[i]) - t) <= window for i in (at - 1, at) if 0 <= i < len(times))


def _object_body(pybullet, client: int, shape: str, extents: np.ndarray) -> int:
    """A static collision body for an object: a box of its extents, or a cylinder about the
    axis its shape names (``cylinder_z``...; a container stands along z)."""
    half = (np.asarray(extents) / 2).tolist()
    if shape.startswith("cylinder") or shape == "container":
        axis = shape[-1] if shape.startswith("cylinder_") else "z"
        radius = [h for i, h in enumerate(half) if "xyz"[i] != axis][0]
        length = 2 * half["xyz".index(axis)]
        turn = {"z": (0.0, 0.0, 0.0), "x": (0.0, math.pi / 2, 0.0), "y": (math.pi / 2, 0.0, 0.0)}[axis]
        collision = pybullet.createCollisionShape(pybullet.GEOM_CYLINDER, radius=radius, height=length,
                                                  collisionFrameOrientation=pybullet.getQuaternionFromEuler(turn),
                                                  physicsClientId=client)
    else:
        collision = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half, physicsClientId=client)
    return pybullet.createMultiBody(0.0, collision, -1, _FAR, physicsClientId=client)
