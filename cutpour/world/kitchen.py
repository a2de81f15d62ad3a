"""The kitchen's furniture as static PyBullet boxes: worktops, walls, and a sink basin cut into
its worktop (a hollow that things fall into and rest in, at the basin's depth)."""

from __future__ import annotations

from cutpour.geometry import BASIN_COLOR, WALL_COLOR, WORKTOP_COLOR, FurnitureBox, furniture_boxes
from cutpour.files.scenario import Kitchen

from .bodies import static_box

__all__ = ["build_kitchen", "furniture_boxes", "FurnitureBox", "WORKTOP_COLOR", "WALL_COLOR", "BASIN_COLOR"]


def build_kitchen(client: int, kitchen: Kitchen) -> dict[str, list[int]]:
    """The bodies of every surface (by name, a surface with the sink in several pieces) and of
    the walls (``"walls"``)."""
    bodies: dict[str, list[int]] = {name: [] for name in kitchen.surfaces}
    bodies["walls"] = []
    for box in furniture_boxes(kitchen):
        bodies[box.part_of].append(static_box(client, box.center, box.half, box.color))
    return bodies
