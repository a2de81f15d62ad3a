"""Geometry that the world, the planners and validation share, so that all three see one
kitchen and one container: the kitchen's furniture as solid boxes (the world builds them, the
planner's collision model and the robot's map of the kitchen are them, validation refuses what
starts inside them), a container's bottom as the world simulates it, and the names of the
slices the world cuts off a food (the planner and the checks know them by those names).

It needs no simulator: nodes/ and the planners import it, never cutpour.world.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from cutpour.files.knowledge import Container
    from cutpour.files.scenario import Kitchen, Placement

__all__ = ["placed_pose", "furniture_boxes", "FurnitureBox", "floor_thickness_for", "slice_name", "is_slice_of", "WORKTOP_COLOR",
           "WALL_COLOR", "BASIN_COLOR"]

WORKTOP_COLOR = (0.85, 0.82, 0.75, 1.0)
WALL_COLOR = (0.9, 0.9, 0.9, 1.0)
BASIN_COLOR = (0.7, 0.72, 0.75, 1.0)  # steel


@dataclass(frozen=True)
class FurnitureBox:
    """One solid box of furniture: the surface (or ``"walls"``) it belongs to, its low and high
    corners (m, world) and its colour."""

    part_of: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]
    color: tuple[float, ...] = WORKTOP_COLOR

    @property
    def center(self) -> tuple[float, float, float]:
        return tuple((a + b) / 2 for a, b in zip(self.low, self.high))

    @property
    def half(self) -> tuple[float, float, float]:
        return tuple((b - a) / 2 for a, b in zip(self.low, self.high))


def furniture_boxes(kitchen: "Kitchen") -> list[FurnitureBox]:
    """The kitchen as solid boxes: each surface a counter from the floor up (a surface with the
    sink in pieces around the basin, over a cabinet up to the basin's floor), and the walls.
    The world builds these; the robot's map of the kitchen is these."""
    boxes: list[FurnitureBox] = []

    def add(part_of: str, x, y, z, color=WORKTOP_COLOR) -> None:
        if x[1] - x[0] > 1e-9 and y[1] - y[0] > 1e-9 and z[1] - z[0] > 1e-9:
            boxes.append(FurnitureBox(part_of, (x[0], y[0], z[0]), (x[1], y[1], z[1]), color))

    sink = kitchen.sink
    for name, surface in kitchen.surfaces.items():
        x = (surface.center[0] - surface.size[0] / 2, surface.center[0] + surface.size[0] / 2)
        y = (surface.center[1] - surface.size[1] / 2, surface.center[1] + surface.size[1] / 2)
        if sink is None or sink.surface != name:
            add(name, x, y, (0.0, surface.height))
            continue
        bx = (sink.center[0] - sink.size[0] / 2, sink.center[0] + sink.size[0] / 2)
        by = (sink.center[1] - sink.size[1] / 2, sink.center[1] + sink.size[1] / 2)
        floor = surface.height - sink.depth
        add(name, x, y, (0.0, floor))
        rim = (floor, surface.height)
        for px, py in (((x[0], bx[0]), y), ((bx[1], x[1]), y), (bx, (y[0], by[0])), (bx, (by[1], y[1]))):
            add(name, px, py, rim)
        add(name, bx, by, (floor - 0.002, floor), BASIN_COLOR)  # the basin's steel floor, seen from above
    for wall in kitchen.walls:
        add("walls", (wall.center[0] - wall.size[0] / 2, wall.center[0] + wall.size[0] / 2),
            (wall.center[1] - wall.size[1] / 2, wall.center[1] + wall.size[1] / 2), (0.0, wall.height), WALL_COLOR)
    return boxes


def floor_thickness_for(container: "Container") -> float:
    """A container's bottom, as simulated: at least 12 mm, so that a falling bead (6 mm a step
    at 240 Hz after a 12 cm drop) cannot pass through it."""
    return max(container.wall, 0.012)


def slice_name(food: str, index: int) -> str:
    """The name of the ``index``-th slice cut off ``food`` (1 first)."""
    return f"{food}_slice_{index}"


def is_slice_of(name: str, food: str) -> bool:
    """Whether ``name`` is a slice cut off ``food``."""
    return name.startswith(f"{food}_slice_")


def placed_pose(placed: Placement, kitchen: Kitchen, half: np.ndarray, gap_m: float = 0.0) -> pin.SE3:
    """Where a scenario places an object: at its ``pose``, or at ``at`` on its surface, turned
    ``yaw_deg``, its bottom ``gap_m`` over the top (the world drops it from 0.5 mm, to settle)."""
    from cutpour.kinematics import pose_from_xyz_rpy

    if placed.pose is not None:
        return pose_from_xyz_rpy(placed.pose.xyz, placed.pose.rpy_deg)
    rotation = pin.rpy.rpyToMatrix(0.0, 0.0, math.radians(placed.yaw_deg))
    return pin.SE3(rotation, np.array([*placed.at, kitchen.surfaces[placed.on].height + half[2] + gap_m]))
