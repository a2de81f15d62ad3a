"""The kitchen's furniture as static PyBullet boxes: worktops, walls, and a sink basin cut into
its worktop (a hollow that things fall into and rest in, at the basin's depth)."""

from __future__ import annotations

from cutpour.scenario import Kitchen

from .bodies import static_box

__all__ = ["build_kitchen", "WORKTOP_COLOR", "WALL_COLOR", "BASIN_COLOR"]

WORKTOP_COLOR = (0.85, 0.82, 0.75, 1.0)
WALL_COLOR = (0.9, 0.9, 0.9, 1.0)
BASIN_COLOR = (0.7, 0.72, 0.75, 1.0)  # steel


def _box(client: int, x: tuple[float, float], y: tuple[float, float], z: tuple[float, float],
         color: tuple[float, ...]) -> int | None:
    """A static box spanning ``x``, ``y``, ``z`` (each a low, high pair in m); None when empty."""
    if x[1] - x[0] <= 1e-9 or y[1] - y[0] <= 1e-9 or z[1] - z[0] <= 1e-9:
        return None
    centre = ((x[0] + x[1]) / 2, (y[0] + y[1]) / 2, (z[0] + z[1]) / 2)
    half = ((x[1] - x[0]) / 2, (y[1] - y[0]) / 2, (z[1] - z[0]) / 2)
    return static_box(client, centre, half, color)


def build_kitchen(client: int, kitchen: Kitchen) -> dict[str, list[int]]:
    """The bodies of every surface (by name, a surface with the sink in several pieces) and of
    the walls (``"walls"``)."""
    bodies: dict[str, list[int]] = {}
    sink = kitchen.sink
    for name, surface in kitchen.surfaces.items():
        x = (surface.center[0] - surface.size[0] / 2, surface.center[0] + surface.size[0] / 2)
        y = (surface.center[1] - surface.size[1] / 2, surface.center[1] + surface.size[1] / 2)
        if sink is None or sink.surface != name:
            bodies[name] = [_box(client, x, y, (0.0, surface.height), WORKTOP_COLOR)]
            continue
        # the cabinet up to the basin's floor, then the worktop around the basin
        bx = (sink.center[0] - sink.size[0] / 2, sink.center[0] + sink.size[0] / 2)
        by = (sink.center[1] - sink.size[1] / 2, sink.center[1] + sink.size[1] / 2)
        floor = surface.height - sink.depth
        pieces = [_box(client, x, y, (0.0, floor), WORKTOP_COLOR)]
        rim = (floor, surface.height)
        for px, py in (((x[0], bx[0]), y), ((bx[1], x[1]), y), (bx, (y[0], by[0])), (bx, (by[1], y[1]))):
            pieces.append(_box(client, px, py, rim, WORKTOP_COLOR))
        # the basin's steel floor, seen from above
        pieces.append(_box(client, bx, by, (floor - 0.002, floor), BASIN_COLOR))
        bodies[name] = [b for b in pieces if b is not None]
    bodies["walls"] = [static_box(client, (*w.center, w.height / 2), (w.size[0] / 2, w.size[1] / 2, w.height / 2),
                                  WALL_COLOR) for w in kitchen.walls]
    return bodies
