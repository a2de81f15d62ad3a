"""How a container pours, worked out from its shape: the tilt at which what it holds reaches
its lip (where the flow begins), and the tilt past which nothing can stay in it (the most a
pour needs to empty it).

Both come from one function, how much the container holds below its lip at a tilt: the part
of its inside lower than the lowest point of its opening, as a liquid would keep (beads
settle nearly as level as one: they roll). The inside is the knowledge's shape: a body
``radius - wall`` wide from the floor up, a bottle's shoulder narrowing to its neck, the neck.
Knowledge may override either angle (``pour: {angle_deg, max_angle_deg}``).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from cutpour.files.knowledge import Container, ObjectKnowledge
from cutpour.geometry import floor_thickness_for

__all__ = ["PACKING", "REPOSE_DEG", "EMPTYING_MARGIN_DEG", "CLOGGING_BEADS", "held_below_lip", "flow_angle_deg", "emptying_angle_deg", "contents_volume"]

#: The fraction of a heap of beads that is beads (random loose packing of spheres: 0.55-0.60).
PACKING = 0.58
#: The steepest slope beads stay on (deg): a heap's surface, and a wall the last of them lie on,
#: slope this much before they roll (measured: a cup's 60 beads of 3 mm, tipped at 12 deg/s,
#: begin to flow at 102 deg, where a liquid's level would reach the lip at 82 deg).
REPOSE_DEG = 20.0
#: Past the tilt at which nothing is below the lip and beads roll off the wall, how much
#: further a source may be tipped for the last of them, wedged where the floor meets the wall (deg).
EMPTYING_MARGIN_DEG = 20.0
#: A neck narrower than this many beads across clogs: beads wedge into an arch across it
#: (granular flow through an orifice jams below five to six grain diameters), so a bottle is
#: tipped as far as upside down, where the weight above breaks the arches.
CLOGGING_BEADS = 6.0
#: The most a source is ever tipped (deg): upside down.
MOST_DEG = 180.0
#: How finely the inside is sampled (points along each axis): 1% of the volume or better.
_GRID = 48


@lru_cache(maxsize=None)
def _inside(container: Container) -> tuple[np.ndarray, float, float, float]:
    """Sample points of the inside (x, z from the floor, in its own frame; the tilt turns x
    down), the volume each stands for (m^3), the opening's inner radius and the rim's height
    above the floor (m)."""
    c = container
    floor = floor_thickness_for(c)
    r_body = c.radius - c.wall
    r_open = (c.neck.radius - c.wall) if c.neck else r_body
    top = c.total_height - floor
    body_top = c.height - c.shoulder_height - floor

    def radius_at(z: np.ndarray) -> np.ndarray:
        if c.neck is None:
            return np.full_like(z, r_body)
        shoulder = np.clip((z - body_top) / max(c.shoulder_height, 1e-9), 0.0, 1.0)
        narrowing = r_body + (r_open - r_body) * shoulder
        return np.where(z >= c.height - floor, r_open, narrowing)

    step = 2 * r_body / _GRID
    axis = (np.arange(_GRID) + 0.5) * step - r_body
    zs = (np.arange(math.ceil(top / step)) + 0.5) * step
    zs = zs[zs < top]
    x, y, z = np.meshgrid(axis, axis, zs, indexing="ij")
    keep = x ** 2 + y ** 2 <= radius_at(z) ** 2
    return np.column_stack([x[keep], z[keep]]), step ** 3, r_open, top


def held_below_lip(container: Container, tilt_deg: float) -> float:
    """How much the container holds below its lip tipped by ``tilt_deg`` (m^3)."""
    points, volume, r_open, top = _inside(container)
    a = math.radians(tilt_deg)
    height = points[:, 1] * math.cos(a) - points[:, 0] * math.sin(a)
    lip = top * math.cos(a) - r_open * math.sin(a)
    return float(np.count_nonzero(height < lip)) * volume


def contents_volume(particles: int, radius: float) -> float:
    """What ``particles`` beads of ``radius`` take up heaped (m^3)."""
    return particles * 4.0 / 3.0 * math.pi * radius ** 3 / PACKING


def _first_tilt_holding_at_most(container: Container, volume: float) -> float:
    """The least tilt (deg, to 0.5) at which the container holds no more than ``volume``
    below its lip (it holds less the more it is tipped)."""
    lo, hi = 0.0, MOST_DEG
    if held_below_lip(container, lo) <= volume:
        return lo
    while hi - lo > 0.5:
        mid = (lo + hi) / 2
        if held_below_lip(container, mid) <= volume:
            hi = mid
        else:
            lo = mid
    return hi


def flow_angle_deg(knowledge: ObjectKnowledge, particles: int, radius: float) -> float:
    """The tilt (deg) at which ``particles`` beads of ``radius`` inside begin to flow over the
    lip: where a liquid as much as they take up would reach it, and REPOSE_DEG more (the
    knowledge's ``pour.angle_deg`` when it gives one)."""
    if knowledge.pour is not None and knowledge.pour.angle_deg is not None:
        return float(knowledge.pour.angle_deg)
    container = knowledge.shape.container
    return _cached_flow(container, particles, radius)


@lru_cache(maxsize=None)
def _cached_flow(container: Container, particles: int, radius: float) -> float:
    return min(MOST_DEG, _first_tilt_holding_at_most(container, contents_volume(particles, radius)) + REPOSE_DEG)


def emptying_angle_deg(knowledge: ObjectKnowledge, radius: float) -> float:
    """The tilt (deg) past which nothing stays inside: none of it below the lip, REPOSE_DEG more
    for what lies on a slope, and EMPTYING_MARGIN_DEG; upside down for a neck that beads of
    ``radius`` clog (the knowledge's ``pour.max_angle_deg`` when it gives one)."""
    if knowledge.pour is not None and knowledge.pour.max_angle_deg is not None:
        return float(knowledge.pour.max_angle_deg)
    return _cached_emptying(knowledge.shape.container, radius)


@lru_cache(maxsize=None)
def _cached_emptying(container: Container, radius: float) -> float:
    neck = container.neck
    if neck is not None and 2 * (neck.radius - container.wall) < CLOGGING_BEADS * 2 * radius:
        return MOST_DEG
    return min(MOST_DEG, _first_tilt_holding_at_most(container, 0.0) + REPOSE_DEG + EMPTYING_MARGIN_DEG)
