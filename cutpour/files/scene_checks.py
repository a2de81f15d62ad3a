"""The scene must be possible: checks of a scenario's placements against its kitchen and its
objects' shapes, made before anything is built.

An object placed ``on`` a surface must stand on it: its centre over the surface and most of
its footprint too (and nothing of it over the sink basin); no two objects may take the same
space; the robot's base must stand clear of the furniture, the walls and the objects.
Footprints are the shapes' outlines seen from above (a box's rectangle turned by its yaw, a
container's or an upright cylinder's circle), with shapely doing the geometry.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from shapely import affinity
from shapely.geometry import MultiPoint, Point, box
from shapely.geometry.base import BaseGeometry

from cutpour.kinematics.reproducible import matmul

from cutpour.files.diagnostics import Diagnostic, Location
from cutpour.geometry import furniture_boxes
from cutpour.files.knowledge import ObjectKnowledge

__all__ = ["check_scene", "PR2_BASE_HALF_M", "PR2_BASE_TOP_M", "surface_outline", "basin_outline", "footprint_outline"]

#: Half the side of the PR2's square base (m): its collision mesh's bounding box in the URDF.
PR2_BASE_HALF_M = 0.337
#: The height up to which the base (with the fixed parts merged into it) takes room (m).
PR2_BASE_TOP_M = 0.71
#: Overlaps smaller than this are touching, not taking the same space (m^2: 1 mm x 1 mm).
OVERLAP_M2 = 1e-6
#: An object stands on a surface when its centre is this far inside the surface's edge (m)
#: and at least this share of its footprint is over the surface: a knife's handle may stick
#: out over the edge, as it does in a kitchen, but what would tip over or float is refused.
SUPPORT_MARGIN_M = 0.01
EDGE_M = 1e-4  # what a footprint may overlap an edge by and still be inside (m)
SUPPORTED_SHARE = 0.5

Where = Callable[..., Location]


@dataclass
class _Footprint:
    """What an object takes of the room: its outline from above and its height range (m)."""

    name: str
    outline: BaseGeometry
    bottom: float
    top: float


def surface_outline(center: tuple[float, float], size: tuple[float, float]) -> BaseGeometry:
    return box(center[0] - size[0] / 2, center[1] - size[1] / 2, center[0] + size[0] / 2, center[1] + size[1] / 2)


def basin_outline(kitchen) -> BaseGeometry | None:
    sink = kitchen.sink
    return None if sink is None else surface_outline(sink.center, sink.size)


def footprint_outline(knowledge: ObjectKnowledge, xy: tuple[float, float], rotation: np.ndarray) -> BaseGeometry:
    """The footprint of an object at ``xy`` turned by ``rotation``: a circle for a round
    shape standing upright, else the outline of its bounding box's corners seen from above."""
    radius = knowledge.shape.round_footprint
    if radius is not None and abs(rotation[2, 2]) > 1 - 1e-9:
        return Point(xy).buffer(radius, quad_segs=16)
    half = np.array(knowledge.shape.half_extents())
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    seen = matmul(corners, rotation.T) + np.array([*xy, 0.0])
    return MultiPoint(seen[:, :2]).convex_hull


def _rotation(yaw_deg: float, rpy_deg: tuple[float, float, float] | None = None) -> np.ndarray:
    import pinocchio as pin

    if rpy_deg is not None:
        return pin.rpy.rpyToMatrix(*np.radians(rpy_deg))
    return pin.rpy.rpyToMatrix(0.0, 0.0, math.radians(yaw_deg))


def _footprints(scenario, kitchen, knowledge: dict[str, ObjectKnowledge]) -> dict[str, _Footprint]:
    found = {}
    for name, placed in scenario.objects.items():
        known = knowledge.get(placed.type)
        if known is None:
            continue
        half_z = known.shape.half_extents()[2]
        if placed.pose is not None:
            rotation = _rotation(0.0, placed.pose.rpy_deg)
            outline = footprint_outline(known, tuple(placed.pose.xyz[:2]), rotation)
            extent = float(np.abs(matmul(rotation, np.diag(known.shape.half_extents()))).sum(axis=1)[2])
            found[name] = _Footprint(name, outline, placed.pose.xyz[2] - extent, placed.pose.xyz[2] + extent)
        elif placed.on in kitchen.surfaces:
            height = kitchen.surfaces[placed.on].height
            outline = footprint_outline(known, tuple(placed.at), _rotation(placed.yaw_deg))
            found[name] = _Footprint(name, outline, height, height + 2 * half_z)
    return found


def _span(outline: BaseGeometry) -> str:
    x0, y0, x1, y1 = outline.bounds
    return f"x {x0:.2f} to {x1:.2f} m, y {y0:.2f} to {y1:.2f} m"


def check_scene(scenario, kitchen, knowledge: dict[str, ObjectKnowledge], where: Where) -> list[Diagnostic]:
    """Every impossible placement of ``scenario`` in ``kitchen`` (``where(*keys)`` locates a
    key path of the scenario file)."""
    problems: list[Diagnostic] = []
    prints = _footprints(scenario, kitchen, knowledge)
    basin = basin_outline(kitchen)
    for name, placed in scenario.objects.items():
        foot = prints.get(name)
        if foot is None or placed.on is None:
            continue
        surface = kitchen.surfaces[placed.on]
        top = surface_outline(surface.center, surface.size)
        centre = foot.outline.centroid
        if not centre.within(top.buffer(-SUPPORT_MARGIN_M)) or \
                foot.outline.intersection(top).area < SUPPORTED_SHARE * foot.outline.area:
            problems.append(Diagnostic(where("objects", name, "at"), f"the {name} at {list(placed.at)} is not on the "
                                       f"{placed.on}: its footprint spans {_span(foot.outline)}",
                                       expected=f"a place inside the {placed.on}, which spans {_span(top)}"))
        elif basin is not None and kitchen.sink.surface == placed.on and \
                foot.outline.intersection(basin).area > OVERLAP_M2:
            problems.append(Diagnostic(where("objects", name, "at"), f"the {name} at {list(placed.at)} stands over "
                                       f"the sink basin of the {placed.on} (it would fall in)",
                                       expected=f"a place beside the basin, which spans {_span(basin)}"))
    names = list(prints)
    for i, first in enumerate(names):
        for second in names[i + 1:]:
            a, b = prints[first], prints[second]
            if min(a.top, b.top) - max(a.bottom, b.bottom) <= 1e-4:
                continue
            shared = a.outline.intersection(b.outline).area
            if shared > OVERLAP_M2:
                key = "pose" if scenario.objects[second].pose is not None else "at"
                problems.append(Diagnostic(where("objects", second, key), f"the {second} and the {first} take the same "
                                           f"space ({shared * 1e4:.1f} cm2 of their footprints overlap)",
                                           expected=f"places at least their sizes apart: the {first} spans "
                                           f"{_span(a.outline)}, the {second} {_span(b.outline)}"))
    problems += _check_solids(scenario, kitchen, prints, where)
    problems += _check_base(scenario, kitchen, prints, where)
    return problems


#: How far an object may reach into the kitchen's solids and still be touching them (m):
#: an object on a surface sits exactly on its top.
INTO_M = 1e-3


def _solids(kitchen) -> list[tuple[str, BaseGeometry, float, float]]:
    """The kitchen's solid parts as the world builds them (its furniture boxes: the surfaces
    down to the floor, a sink's surface in pieces around its basin, the walls), each as (what,
    outline from above, bottom, top) in m."""
    solids = []
    for part in furniture_boxes(kitchen):
        if part.part_of == "walls":
            centre = [round((part.low[0] + part.high[0]) / 2, 6), round((part.low[1] + part.high[1]) / 2, 6)]
            what = f"the wall at {centre}"
        else:
            what = f"the {part.part_of}"
        solids.append((what, box(part.low[0], part.low[1], part.high[0], part.high[1]), part.low[2], part.high[2]))
    return solids


def _depth_into(outline: BaseGeometry, solid: BaseGeometry) -> float:
    """How far (m) the outline reaches into the solid from above: the deepest of its corners
    inside, or, when the solid lies within it, the solid's own extent."""
    corners = [Point(c) for c in outline.exterior.coords] if hasattr(outline, "exterior") else []
    inside = [solid.boundary.distance(c) for c in corners if solid.contains(c)]
    if inside:
        return max(inside)
    shared = outline.intersection(solid)
    x0, y0, x1, y1 = shared.bounds if not shared.is_empty else (0, 0, 0, 0)
    return min(x1 - x0, y1 - y0)


def _into_solids(foot: _Footprint, solids) -> tuple[str, float] | None:
    """The kitchen solid the footprint takes room in, and how far (m), or None."""
    if foot.bottom < -INTO_M:
        return "the floor", -foot.bottom
    for what, outline, bottom, top in solids:
        height = min(foot.top, top) - max(foot.bottom, bottom)
        if height <= INTO_M or foot.outline.intersection(outline).area <= OVERLAP_M2:
            continue
        depth = min(height, _depth_into(foot.outline, outline))
        if depth > INTO_M:
            return what, depth
    return None


def _check_solids(scenario, kitchen, prints: dict[str, _Footprint], where: Where) -> list[Diagnostic]:
    """No object starts inside a surface, a wall or the floor, nor does a ``moved`` fault put one
    there from where it starts: physics would push it out somewhere (or let it fall away)."""
    solids = _solids(kitchen)
    problems = []
    for name, foot in prints.items():
        placed = scenario.objects[name]
        found = _into_solids(foot, solids)
        if found is not None:
            key = "pose" if placed.pose is not None else "at"
            problems.append(Diagnostic(where("objects", name, key), f"the {name} reaches {found[1] * 1000:.0f} mm "
                                       f"into {found[0]}", expected="a place where it takes no room of the kitchen's "
                                       "surfaces, walls and floor"))
    for i, fault in enumerate(scenario.faults):
        if getattr(fault, "kind", None) != "moved" or fault.object not in prints:
            continue
        foot = prints[fault.object]
        dx, dy, dz = fault.offset
        moved = _Footprint(foot.name, affinity.translate(foot.outline, dx, dy), foot.bottom + dz, foot.top + dz)
        found = _into_solids(moved, solids)
        if found is not None:
            problems.append(Diagnostic(where("faults", i, "offset"), f"the moved fault would put the {fault.object} "
                                       f"{found[1] * 1000:.0f} mm into {found[0]} (from where it starts)",
                                       expected="an offset that leaves it free of the kitchen's surfaces, walls and floor"))
    return problems


def _check_base(scenario, kitchen, prints: dict[str, _Footprint], where: Where) -> list[Diagnostic]:
    base = scenario.robot.base
    square = affinity.rotate(box(-PR2_BASE_HALF_M, -PR2_BASE_HALF_M, PR2_BASE_HALF_M, PR2_BASE_HALF_M),
                             base.yaw_deg, origin=(0, 0))
    square = affinity.translate(square, *base.xy)
    blocked = [(f"the {name}", surface_outline(s.center, s.size)) for name, s in kitchen.surfaces.items()]
    blocked += [(f"the wall at {list(w.center)}", surface_outline(w.center, w.size)) for w in kitchen.walls]
    blocked += [(f"the {f.name}", f.outline) for f in prints.values() if f.bottom < PR2_BASE_TOP_M]
    problems = []
    if kitchen.floor is not None:
        room = box(kitchen.floor.x[0], kitchen.floor.y[0], kitchen.floor.x[1], kitchen.floor.y[1])
        if not square.buffer(-EDGE_M).within(room):
            problems.append(Diagnostic(where("robot", "base", "xy"), f"the robot's base at {list(base.xy)} is not "
                                       "on the kitchen's floor", expected=f"a place on the floor, which spans "
                                       f"{_span(room)}"))
    for what, outline in blocked:
        shared = square.intersection(outline).area
        if shared > OVERLAP_M2:
            problems.append(Diagnostic(where("robot", "base", "xy"), f"the robot's base at {list(base.xy)} stands in "
                                       f"{what} ({shared * 1e4:.0f} cm2 of its {2 * PR2_BASE_HALF_M:.3f} m square "
                                       "footprint)", expected=f"a place clear of {what}, which spans {_span(outline)}"))
    return problems
