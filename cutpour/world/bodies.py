"""PyBullet bodies built from kitchen and object knowledge: surfaces, boxes, knives, cylinders."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pybullet

from cutpour.files.knowledge import ObjectKnowledge

from .containers import container_mesh

__all__ = ["static_box", "dynamic_box", "object_body", "half_extents", "particles", "BEAD_MASS_KG"]

#: The mass of one bead of a container's contents (kg).
BEAD_MASS_KG = 0.002
#: Beads are orange, to stand out on a cream worktop and a pale cup in a video.
BEAD_COLOR = (0.98, 0.45, 0.08, 1.0)


def static_box(client: int, center: Sequence[float], half: Sequence[float], color: Sequence[float]) -> int:
    """A fixed box (a worktop, a wall)."""
    shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=list(half), physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=list(half), rgbaColor=list(color),
                                        physicsClientId=client)
    return pybullet.createMultiBody(0.0, shape, visual, list(center), physicsClientId=client)


def dynamic_box(client: int, position: Sequence[float], orientation: Sequence[float], half: Sequence[float],
                mass: float, color: Sequence[float]) -> int:
    """A movable box of ``mass`` kg with friction that keeps food where it is put."""
    shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=list(half), physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=list(half), rgbaColor=list(color),
                                        physicsClientId=client)
    body = pybullet.createMultiBody(mass, shape, visual, list(position), list(orientation), physicsClientId=client)
    pybullet.changeDynamics(body, -1, lateralFriction=1.0, spinningFriction=0.01, rollingFriction=0.001,
                            physicsClientId=client)
    return body


def half_extents(knowledge: ObjectKnowledge) -> np.ndarray:
    """Half the extents of the object's bounding box in its own frame (m)."""
    return np.array(knowledge.shape.half_extents())


def _knife(client: int, knowledge: ObjectKnowledge, position: Sequence[float], orientation: Sequence[float],
           half: np.ndarray) -> int:
    """A knife: a handle on its grip's side of the long axis and a thin steel blade on the
    edge's side, split half-way between grip and edge, inside the knife's bounding box."""
    tool = knowledge.tool
    axis = int(np.argmax(half))
    grip, edge = tool.grip.xyz[axis], tool.edge.xyz[axis]
    split = (grip + edge) / 2
    sign = 1.0 if grip > edge else -1.0
    thin = int(np.argmin(half))
    parts = []
    for lo, hi, scale, color in (
        (split, sign * half[axis], 1.0, (0.20, 0.13, 0.08, 1.0)),  # handle
        (-sign * half[axis], split, 0.45, knowledge.color),  # blade
    ):
        lo, hi = sorted((lo, hi))
        part = half.copy()
        part[axis] = (hi - lo) / 2
        part[thin] *= scale
        center = np.zeros(3)
        center[axis] = (lo + hi) / 2
        parts.append((part, center, color))
    shape = pybullet.createCollisionShapeArray(
        [pybullet.GEOM_BOX] * 2, halfExtents=[p[0].tolist() for p in parts],
        collisionFramePositions=[p[1].tolist() for p in parts], physicsClientId=client)
    visual = pybullet.createVisualShapeArray(
        [pybullet.GEOM_BOX] * 2, halfExtents=[p[0].tolist() for p in parts],
        visualFramePositions=[p[1].tolist() for p in parts], rgbaColors=[list(p[2]) for p in parts],
        physicsClientId=client)
    body = pybullet.createMultiBody(knowledge.mass, shape, visual, list(position), list(orientation),
                                    physicsClientId=client)
    pybullet.changeDynamics(body, -1, lateralFriction=1.0, physicsClientId=client)
    return body


def _cylinder(client: int, knowledge: ObjectKnowledge, position: Sequence[float],
              orientation: Sequence[float]) -> int:
    """A cylinder about its knowledge's axis (PyBullet's cylinders stand along z)."""
    c = knowledge.shape.cylinder
    turn = {"z": (0.0, 0.0, 0.0), "x": (0.0, np.pi / 2, 0.0), "y": (np.pi / 2, 0.0, 0.0)}[c.axis]
    frame = pybullet.getQuaternionFromEuler(turn)
    shape = pybullet.createCollisionShape(pybullet.GEOM_CYLINDER, radius=c.radius, height=c.length,
                                          collisionFrameOrientation=frame, physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_CYLINDER, radius=c.radius, length=c.length,
                                        visualFrameOrientation=frame, rgbaColor=list(knowledge.color),
                                        physicsClientId=client)
    body = pybullet.createMultiBody(knowledge.mass, shape, visual, list(position), list(orientation),
                                    physicsClientId=client)
    pybullet.changeDynamics(body, -1, lateralFriction=1.0, rollingFriction=0.01, physicsClientId=client)
    return body


def _container(client: int, knowledge: ObjectKnowledge, position: Sequence[float],
               orientation: Sequence[float]) -> int:
    """A hollow container: convex pieces from one mesh file (``containers``), which is also
    what is seen. Its frame is at the centre of its bounding box."""
    mesh = container_mesh(knowledge.shape.container)
    shape = pybullet.createCollisionShape(pybullet.GEOM_MESH, fileName=mesh, physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_MESH, fileName=mesh, rgbaColor=list(knowledge.color),
                                        physicsClientId=client)
    body = pybullet.createMultiBody(knowledge.mass, shape, visual, list(position), list(orientation),
                                    useMaximalCoordinates=True, physicsClientId=client)
    pybullet.changeDynamics(body, -1, lateralFriction=0.8, spinningFriction=0.01, physicsClientId=client)
    return body


def particles(client: int, center: np.ndarray, inner_radius: float, bottom_z: float, count: int,
              radius: float, mass: float = BEAD_MASS_KG, color: Sequence[float] = BEAD_COLOR
              ) -> list[int]:
    """``count`` beads of ``radius`` m and ``mass`` kg, stacked in layers inside a container
    whose inner radius and inner bottom height (world) are given."""
    shape = pybullet.createCollisionShape(pybullet.GEOM_SPHERE, radius=radius, physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_SPHERE, radius=radius, rgbaColor=list(color),
                                        physicsClientId=client)
    spacing = 2.2 * radius
    reach = inner_radius - 1.3 * radius
    grid = [(x, y) for x in np.arange(-reach, reach + 1e-9, spacing) for y in np.arange(-reach, reach + 1e-9, spacing)
            if x * x + y * y <= reach * reach]
    if not grid:  # beads as wide as the container's inside: one a layer, on its axis (never an empty layer forever)
        grid = [(0.0, 0.0)]
    bodies = []
    layer = 0
    while len(bodies) < count:
        for x, y in grid:
            if len(bodies) == count:
                break
            z = bottom_z + radius * 1.2 + layer * spacing
            body = pybullet.createMultiBody(mass, shape, visual, [center[0] + x, center[1] + y, z],
                                            useMaximalCoordinates=True, physicsClientId=client)
            # continuous collision detection: a falling bead moves more than a wall's thickness per step
            # spinning friction too, else a bead spins on forever and its container never sleeps
            pybullet.changeDynamics(body, -1, lateralFriction=0.3, rollingFriction=0.0005, spinningFriction=0.001,
                                    restitution=0.1, ccdSweptSphereRadius=0.9 * radius, physicsClientId=client)
            bodies.append(body)
        layer += 1
    return bodies


def object_body(client: int, knowledge: ObjectKnowledge, position: Sequence[float],
                orientation: Sequence[float]) -> int:
    """The body of an object: a knife as handle and blade, a container hollow, a cylinder as a
    cylinder, else its box."""
    half = half_extents(knowledge)
    if knowledge.shape.container is not None:
        return _container(client, knowledge, position, orientation)
    if knowledge.tool is not None and knowledge.shape.box is not None:
        return _knife(client, knowledge, position, orientation, half)
    if knowledge.shape.cylinder is not None:
        return _cylinder(client, knowledge, position, orientation)
    return dynamic_box(client, position, orientation, half, knowledge.mass, knowledge.color)
