"""PyBullet bodies built from kitchen and object knowledge: surfaces, boxes, knives, cylinders."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pybullet

from cutpour.knowledge import ObjectKnowledge

__all__ = ["static_box", "dynamic_box", "object_body", "half_extents"]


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
    shape = knowledge.shape
    if shape.box is not None:
        return np.array(shape.box) / 2
    if shape.cylinder is not None:
        c = shape.cylinder
        half = np.array([c.radius, c.radius, c.radius])
        half["xyz".index(c.axis)] = c.length / 2
        return half
    if shape.container is not None:
        c = shape.container
        height = c.height + (c.neck.height if c.neck else 0.0)
        return np.array([c.radius, c.radius, height / 2])
    raise ValueError(f"{knowledge.type}: mesh shapes need their extents (not supported yet)")


def object_body(client: int, knowledge: ObjectKnowledge, position: Sequence[float],
                orientation: Sequence[float]) -> int:
    """The body of an object: its bounding box (a knife's box is its blade and handle)."""
    half = half_extents(knowledge)
    return dynamic_box(client, position, orientation, half, knowledge.mass, knowledge.color)
