"""Paths for the base on the floor: A* over a grid of base positions, the robot's footprint (the
base and the arms as they are, what the grippers hold included) kept clear of the obstacles,
then every pose along the path checked with the collision model.

Seen from above: an obstacle is its outline and the heights of its bottom and top; the robot,
against it, is the outline of those of its bodies (the bounding boxes of its hulls, what it
holds included) that reach into those heights. So arms held above a counter may pass over it,
a base may not come nearer it than the margin, an arm at a cup's height keeps off the cup, and
the base may stand under a slice that lies at the worktop's edge.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pinocchio as pin
import shapely
from shapely.geometry import Polygon

from .base_motion import base_placement, wrap_angle
from .collision import SAFETY_MARGIN_M, Allowance, CollisionScene, _box_corners
from .exceptions import MotionError
from .reproducible import matmul, norm
from .steps import step as planning_step, steps_for

__all__ = ["plan_base_path", "standable", "free_space", "footprint", "GRID_M"]

#: How far the search keeps the robot's outline from obstacles (m): the safety margin that
#: every pose is then checked against with the collision model, and a centimetre for the
#: hulls' bounding outlines and the grid.
DRIVE_MARGIN_M = SAFETY_MARGIN_M + 0.01
#: The robot's parts lower than this stand on the floor and must stay on it (m): the base.
FLOOR_BAND_M = 0.3
#: How finely headings are told apart when the free space is built for one (rad): at the
#: base's corners, 0.47 m from its centre, that is 2 mm.
_HEADING_RESOLUTION_RAD = 0.005
#: The grid of base positions the search runs on (m).
GRID_M = 0.05
#: How far apart the poses of a path are checked with the collision model (m, rad).
_CHECK_M, _CHECK_RAD = 0.02, 0.05


def footprint(scene: CollisionScene, positions: np.ndarray, below: float = math.inf) -> Polygon:
    """The outline seen from above, in the base frame, of the robot's bodies at ``positions``
    that reach lower than ``below`` (m above the floor): one hull of all of them."""
    parts = footprint_parts(scene, positions, below)
    return shapely.multipoints(np.concatenate(parts)).convex_hull if parts else Polygon()


def footprint_parts(scene: CollisionScene, positions: np.ndarray, below: float = math.inf,
                    above: float = -math.inf) -> list[np.ndarray]:
    """The robot's parts lower than ``below``, seen from above: one outline for the base and
    the torso, one for each link of the arms and for what they hold (base frame): the outline
    of their hulls' vertices under that height and of where the hulls cross it. An arm held
    above a counter has none; nor has a body wholly under ``above`` (the base, against a slice
    lying on the worktop over it)."""
    robot = scene.robot
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, robot.to_q(positions))
    groups: dict[str, list[np.ndarray]] = {}
    for body in [*scene.links, *scene.held.values()]:
        planning_step()  # a body seen from above (about 0.2 ms)
        pose = data.oMi[body.joint] * body.placement
        points = np.asarray(body.geometry.points()) if hasattr(body.geometry, "points") else _corners(body)
        placed = matmul(pose.rotation, points.T).T + pose.translation
        if placed[:, 2].max() < above:
            continue
        under = placed[:, 2] < below
        low = placed[under]
        if low.size and (~under).any():
            # where the hull crosses the height: on the segments between a vertex under it and
            # one over it (their hull holds the convex body's cross-section)
            high = placed[~under]
            share = (below - low[:, None, 2]) / (high[None, :, 2] - low[:, None, 2])
            crossing = low[:, None, :] + share[..., None] * (high[None, :, :] - low[:, None, :])
            low = np.concatenate([low, crossing.reshape(-1, 3)])
        if len(low):
            # an arm's links each on its own: the hull of a whole arm reaching over a cup would
            # take in the cup under it
            groups.setdefault((body.arm, body.name if body.arm else ""), []).append(low[:, :2])
    parts = []
    for points in groups.values():
        outline = shapely.multipoints(np.concatenate(points)).convex_hull
        if outline.geom_type == "Polygon":
            parts.append(np.asarray(outline.exterior.coords)[:-1])
    return parts


def _corners(body) -> np.ndarray:
    """The corners of a body's bounding box, in its own frame."""
    return _box_corners(np.asarray(body.half)) + body.center


def _from_above(body) -> tuple[Polygon, float, float]:
    """An obstacle's outline seen from above (world) and the heights of its bottom and top."""
    world = matmul(body.placement.rotation, _corners(body).T).T + body.placement.translation
    return shapely.multipoints(world[:, :2]).convex_hull, float(world[:, 2].min()), float(world[:, 2].max())


def _obstacles(scene: CollisionScene, margin: float) -> dict[tuple[float, float], list[np.ndarray]]:
    """Every obstacle's outline seen from above (world, grown by ``margin``), grouped by the
    heights of its bottom and its top (to the cm), each group under the lowest bottom and the
    highest top of its own (not the rounded ones: a part of the robot the margin over the
    tallest of them is clear of them all)."""
    groups: dict[tuple[float, float], tuple[float, float, list[np.ndarray]]] = {}
    for body in scene.obstacles:
        outline, bottom, top = _from_above(body)
        flat = np.asarray(outline.buffer(margin, join_style=2).exterior.coords)[:-1]
        key = (round(bottom, 2), round(top, 2))
        low, high, flats = groups.get(key, (bottom, top, []))
        groups[key] = (min(low, bottom), max(high, top), [*flats, flat])
    return {(low, high): flats for low, high, flats in groups.values()}


class _FreeSpace:
    """Where the base's origin may be, per heading: outside every obstacle grown by each of the
    robot's bodies turned to that heading (their Minkowski sums, exact for these convex pieces), and
    inside the floor shrunk by the base's outline. One point test per query."""

    def __init__(self, layers: list[tuple[list[np.ndarray], list[np.ndarray]]], base: np.ndarray,
                 floor: tuple[float, float, float, float] | None):
        self.layers, self.base, self.floor = layers, base, floor
        self._cache: dict[int, tuple] = {}
        self._by_yaw: dict[float, tuple] = {}

    def _at(self, yaw: float) -> tuple:
        known = self._by_yaw.get(yaw)  # the search asks for the same few headings many times
        if known is not None:
            return known
        k = int(round(yaw / _HEADING_RESOLUTION_RAD))
        if k not in self._cache:
            angle = k * _HEADING_RESOLUTION_RAD
            turn = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
            sums, owners = [], []
            for outlines, boxes in self.layers:
                for outline in outlines:
                    turned = matmul(outline, turn.T)
                    for corners in boxes:
                        sums.append((corners[:, None, :] - turned[None, :, :]).reshape(-1, 2))
                        owners.append(np.full(len(sums[-1]), len(owners)))
            steps_for(len(sums), _PIECES_PER_STEP)  # a heading's space costs steps by its pieces
            blocked = None
            if sums:
                # a line through a piece's points has their hull, and is built straight from the array
                pieces = shapely.convex_hull(shapely.linestrings(np.concatenate(sums), indices=np.concatenate(owners)))
                blocked = shapely.union_all(pieces)
                shapely.prepare(blocked)
            bounds = None
            if self.floor is not None and len(self.base):
                turned = matmul(self.base, turn.T)
                bounds = (self.floor[0] - turned[:, 0].min(), self.floor[1] - turned[:, 0].max(),
                          self.floor[2] - turned[:, 1].min(), self.floor[3] - turned[:, 1].max())
            self._cache[k] = (blocked, bounds)
        self._by_yaw[yaw] = self._cache[k]
        return self._cache[k]

    def free_turning(self, x: float, y: float, yaws: Sequence[float]) -> bool:
        """Whether the base may stand at (x, y) at each of ``yaws``."""
        blocked = []
        for yaw in yaws:
            shapes, bounds = self._at(yaw)
            if not _on_floor(bounds, x, y):
                return False
            if shapes is not None:
                blocked.append(shapes)
        return not blocked or not shapely.contains_xy(np.array(blocked, dtype=object), x, y).any()

    def free_along(self, points: np.ndarray, yaw: float) -> bool:
        """Whether the base may stand at each of ``points`` (x, y) at ``yaw``."""
        blocked, bounds = self._at(yaw)
        x, y = points[:, 0], points[:, 1]
        return bool(np.all(_on_floor(bounds, x, y))) and (blocked is None or not shapely.contains_xy(blocked, x, y).any())

    def free(self, pose: Sequence[float]) -> bool:
        blocked, bounds = self._at(float(pose[2]))
        x, y = float(pose[0]), float(pose[1])
        return _on_floor(bounds, x, y) and (blocked is None or not shapely.contains_xy(blocked, x, y))


def _on_floor(bounds: tuple[float, float, float, float] | None, x: Any, y: Any) -> Any:
    """Whether the base's origin at (x, y) (numbers or arrays of them) keeps the base on the
    floor: within ``bounds`` (x low, x high, y low, y high; None: no floor)."""
    if bounds is None:
        return True
    return (bounds[0] <= x) & (x <= bounds[1]) & (bounds[2] <= y) & (y <= bounds[3])


def free_space(scene: CollisionScene, positions: np.ndarray, floor: tuple[float, float, float, float] | None,
               margin: float = DRIVE_MARGIN_M) -> _FreeSpace:
    """Where the base, carrying the arms at ``positions``, can stand (x, y, yaw): seen from
    above, each part of the robot ``margin`` clear of every obstacle that reaches as high as it
    does, within ``floor``."""
    # against each band of heights an obstacle fills, the robot's parts that reach into it: an
    # arm over a counter passes over it, the base under a worktop passes under what lies on it
    layers = []
    for (bottom, top), boxes in _obstacles(scene, margin).items():
        parts = footprint_parts(scene, positions, top + margin, bottom - margin)
        if parts:
            layers.append((parts, boxes))
    base_outline = footprint(scene, positions, below=FLOOR_BAND_M)  # what stands on the floor: the base
    return _FreeSpace(layers, np.asarray(base_outline.exterior.coords)[:-1] if not base_outline.is_empty
                      else np.zeros((0, 2)), floor)


def standable(scene: CollisionScene, positions: np.ndarray, floor: tuple[float, float, float, float] | None,
              margin: float = DRIVE_MARGIN_M) -> Callable[[Sequence[float]], bool]:
    """Whether the base, carrying the arms at ``positions``, can stand at a pose (x, y, yaw)
    (:func:`free_space`)."""
    return free_space(scene, positions, floor, margin).free


def plan_base_path(scene: CollisionScene, positions: np.ndarray, start: Sequence[float], goal: Sequence[float],
                   floor: tuple[float, float, float, float] | None, allowance: Allowance | None = None,
                   margin: float = DRIVE_MARGIN_M) -> np.ndarray:
    """Waypoints (x, y, yaw) from ``start`` to ``goal`` for a base carrying the arms at
    ``positions``: turn to the goal's yaw where that is clear (at the start, else at the goal),
    and go around the obstacles on the grid, within ``floor`` (x low, x high, y low, y high).
    :class:`MotionError` with the reason when there is no way."""
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    space = free_space(scene, positions, floor, margin)
    free = space.free

    # a turn is checked at its ends and at the headings of one lattice between them (from the
    # start's, finer than _CHECK_RAD), which the search's turns all share: the free space is
    # built once for each
    step = (2 * math.pi / _HEADINGS) / math.ceil(2 * math.pi / _HEADINGS / _CHECK_RAD)

    def turn_free(at: Sequence[float], a: float, b: float) -> bool:
        lo, hi = (a, b) if a <= b else (b, a)
        first = math.floor((lo - start[2]) / step + 1e-9) + 1
        last = math.ceil((hi - start[2]) / step - 1e-9) - 1
        between = [start[2] + j * step for j in range(first, last + 1)]
        return space.free_turning(float(at[0]), float(at[1]), [a, *between, b])

    yaw_goal = start[2] + wrap_angle(goal[2] - start[2])
    if not free(goal):
        what = _in_the_way(scene, positions, goal, margin) or ["the floor's edge"]
        raise MotionError(f"the base cannot stand at [{goal[0]:.2f}, {goal[1]:.2f}] turned {math.degrees(goal[2]):.0f} "
                          f"deg: the robot, arms as they are, would come within {margin * 1000:.0f} mm of "
                          + ", ".join(what))
    route = _search(space, turn_free, start, np.array([*goal[:2], yaw_goal]))
    if route is not None:
        return _checked(scene, positions, np.array(route), allowance or Allowance())
    if not free(start):
        what = _in_the_way(scene, positions, start, margin) or ["the floor's edge"]
        raise MotionError(f"the base cannot leave [{start[0]:.2f}, {start[1]:.2f}]: the robot, arms as they are, is "
                          f"within {margin * 1000:.0f} mm of " + ", ".join(what) + " where it stands")
    whole = footprint(scene, positions)
    raise MotionError(f"no way on the floor for the base from [{start[0]:.2f}, {start[1]:.2f}] to "
                      f"[{goal[0]:.2f}, {goal[1]:.2f}]: the robot, {_size(whole)} seen from above with the arms as "
                      f"they are, does not pass between the furniture and the objects")


def _in_the_way(scene: CollisionScene, positions: np.ndarray, pose: np.ndarray, margin: float) -> list[str]:
    """What the robot at base ``pose`` comes within ``margin`` of (seen from above, each obstacle
    against the robot's bodies that reach into the heights it fills), with which body."""
    turn = np.array([[math.cos(pose[2]), -math.sin(pose[2])], [math.sin(pose[2]), math.cos(pose[2])]])
    names = []
    for body in scene.obstacles:
        outline, bottom, top = _from_above(body)
        outline = outline.buffer(margin, join_style=2)  # grown as the free space grows it (mitred)
        for part in footprint_parts(scene, positions, top + margin, bottom - margin):
            placed = shapely.multipoints(matmul(part, turn.T) + pose[:2]).convex_hull
            if placed.intersects(outline):
                names.append(f"the {body.name}")
                break
    return sorted(set(names))


def _size(outline: Polygon) -> str:
    x0, y0, x1, y1 = outline.bounds
    return f"{x1 - x0:.2f} x {y1 - y0:.2f} m"


#: The headings the search turns between (rad): eight, a turn on the spot of 45 degrees each.
_HEADINGS = 8


def _search(space: _FreeSpace, turn_free, start: np.ndarray, goal: np.ndarray) -> list[np.ndarray] | None:
    """A* over (grid cell, heading): a step to a neighbouring cell at the heading it has, or a
    turn on the spot to the next heading; straight to the goal where that line is free. Then
    the fewest straight legs (a turn is a leg of its own) whose every pose is free."""
    free = space.free
    if not free(start):
        return None
    if turn_free(start, start[2], goal[2]) and _line_free(space, start[:2], goal[:2], goal[2]):
        legs = [start] + ([np.array([*start[:2], goal[2]])] if abs(goal[2] - start[2]) > 1e-9 else []) + [goal]
        return legs
    turn = 2 * math.pi / _HEADINGS

    def key(x: int, y: int, h: int) -> tuple[int, int, int]:
        return x, y, h % _HEADINGS

    def pose(k: tuple[int, int, int]) -> np.ndarray:
        return np.array([k[0] * GRID_M, k[1] * GRID_M, start[2] + k[2] * turn])

    first = key(int(round(start[0] / GRID_M)), int(round(start[1] / GRID_M)), 0)
    to_goal = _distances_to_goal(space, [start[2] + h * turn for h in range(_HEADINGS)], goal)

    def rest(k: tuple[int, int, int]) -> float:
        """What is left to drive from ``k`` at least: on the grid, around what blocks the base
        at every heading (with no floor to bound that grid, the straight line)."""
        if to_goal is None:
            return float(norm(pose(k)[:2] - goal[:2]))
        return to_goal.get((k[0], k[1]), math.inf)

    known: dict = {}

    def ok(k: tuple[int, int, int]) -> bool:
        if k not in known:
            known[k] = free(pose(k))
        return known[k]

    frontier = [(0.0, first)]
    came: dict = {first: None}
    cost = {first: 0.0}
    found = None
    while frontier and len(came) < _MAX_STATES:
        _, here = heapq.heappop(frontier)
        planning_step()  # one state expanded: its ten neighbours' footprints checked
        at = pose(here)
        # the last leg: straight to the goal at this heading, then the turn to the goal's there
        if norm(at[:2] - goal[:2]) < END_CELLS * GRID_M and _line_free(space, at[:2], goal[:2], at[2]) \
                and turn_free(goal, at[2], at[2] + wrap_angle(goal[2] - at[2])):
            found = here
            break
        steps = [(key(here[0] + dx, here[1] + dy, here[2]), math.hypot(dx, dy) * GRID_M)
                 for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]
        steps += [(key(here[0], here[1], here[2] + d), TURN_COST_M) for d in (-1, 1)]
        for step, length in steps:
            new = cost[here] + length
            if step in cost and new >= cost[step]:
                continue
            left = rest(step)
            if left == math.inf:  # no way to the goal from there, at any heading
                continue
            if not ok(step):
                continue
            if step[2] != here[2] and not turn_free(at, at[2], pose(step)[2]):
                continue
            cost[step], came[step] = new, here
            heapq.heappush(frontier, (new + left, step))
    if found is None:
        return None
    chain = []
    while found is not None:
        chain.append(pose(found))
        found = came[found]
    chain.reverse()
    at = chain[-1]
    final_turn = at[2] + wrap_angle(goal[2] - at[2])
    route = [start] + chain[1:] + [np.array([*goal[:2], at[2]]), np.array([*goal[:2], final_turn])]
    # the fewest legs: from each kept pose, the furthest at the same heading in a free line
    kept, i = [route[0]], 0
    while i < len(route) - 1:
        j = i + 1
        while (j + 1 < len(route) and abs(route[j + 1][2] - route[i][2]) < 1e-9
               and _line_free(space, route[i][:2], route[j + 1][:2], route[i][2])):
            j += 1
        kept.append(route[j])
        i = j
    return [p for k, p in enumerate(kept) if k == 0 or np.abs(p - kept[k - 1]).max() > 1e-9]


def _distances_to_goal(space: _FreeSpace, headings: list[float], goal: np.ndarray) -> dict[tuple[int, int], float] | None:
    """For each cell of the floor's grid from which the goal can be driven to, how far that is
    at least (m): the shortest way over the grid's eight neighbours (the moves the search makes)
    through cells where the base may stand at one of ``headings`` at least, from the cells the
    search may end at (within END_CELLS of the goal: their straight distance to it). A lower
    bound of what the search's way costs from there, so the search that steers by it finds a
    way as short as the straight line's did, having tried only cells near that way; a cell
    missing from it has no way to the goal, and the search does not go there. None with no floor
    (the grid would have no end)."""
    if space.floor is None:
        return None
    x_lo, x_hi, y_lo, y_hi = space.floor
    xs = np.arange(math.ceil(x_lo / GRID_M), math.floor(x_hi / GRID_M) + 1)
    ys = np.arange(math.ceil(y_lo / GRID_M), math.floor(y_hi / GRID_M) + 1)
    cx, cy = np.meshgrid(xs, ys, indexing="ij")
    px, py = cx.ravel() * GRID_M, cy.ravel() * GRID_M
    free = np.zeros(px.shape, dtype=bool)
    for yaw in headings:
        steps_for(len(px), _CELLS_PER_STEP)
        blocked, bounds = space._at(yaw)
        here = np.asarray(_on_floor(bounds, px, py), dtype=bool) & ~free
        if blocked is not None and here.any():
            here[here] = ~shapely.contains_xy(blocked, px[here], py[here])
        free |= here
    open_cells = set(zip(cx.ravel()[free].tolist(), cy.ravel()[free].tolist()))
    gx, gy = goal[0] / GRID_M, goal[1] / GRID_M
    distance: dict[tuple[int, int], float] = {}
    frontier = []
    for ix in range(math.floor(gx - END_CELLS), math.ceil(gx + END_CELLS) + 1):
        for iy in range(math.floor(gy - END_CELLS), math.ceil(gy + END_CELLS) + 1):
            d = math.hypot(ix - gx, iy - gy)
            if d < END_CELLS:
                frontier.append((d * GRID_M, (ix, iy)))
    heapq.heapify(frontier)
    moves = [(dx, dy, math.hypot(dx, dy) * GRID_M) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]
    settled = 0
    while frontier:
        d, cell = heapq.heappop(frontier)
        if cell in distance:
            continue
        distance[cell] = d
        settled += 1
        if settled % _CELLS_PER_STEP_SETTLED == 0:
            planning_step()
        for dx, dy, length in moves:
            other = (cell[0] + dx, cell[1] + dy)
            if other in open_cells and other not in distance:
                heapq.heappush(frontier, (d + length, other))
    return distance


#: The search ends within this many cells of the goal, where the straight line to it is free.
END_CELLS = 3
#: How many cells of the floor's grid tested at a heading cost a planning step (about 0.1 ms).
_CELLS_PER_STEP = 500
#: How many cells settled in the grid's shortest ways to the goal cost a planning step.
_CELLS_PER_STEP_SETTLED = 40
#: How many convex pieces of a heading's free space cost a planning step to grow and join
#: (about 0.05 ms each, measured on bread_island_far_side's drives: 73 pieces in 4 to 5 ms).
_PIECES_PER_STEP = 5
#: What a turn of 45 degrees on the spot costs in the search, as metres driven.
TURN_COST_M = 0.1
#: The most states the search visits before it gives up.
_MAX_STATES = 60000


def _line_free(space: _FreeSpace, a: np.ndarray, b: np.ndarray, yaw: float) -> bool:
    """Whether the base may stand at each pose along the line from ``a`` to ``b`` at ``yaw``."""
    steps = max(1, math.ceil(float(norm(b - a)) / _CHECK_M))
    share = np.arange(steps + 1)[:, None] / steps
    return space.free_along(a[None, :] + share * (b - a)[None, :], yaw)


def _checked(scene: CollisionScene, positions: np.ndarray, waypoints: np.ndarray, allowance: Allowance) -> np.ndarray:
    """The path's poses checked with the collision model (robot and held objects against the
    obstacles): MotionError naming the bodies and the depth when one collides."""
    base = scene.base
    try:
        for a, b in zip(waypoints[:-1], waypoints[1:]):
            n = max(1, math.ceil(max(np.hypot(*(b[:2] - a[:2])) / _CHECK_M, abs(b[2] - a[2]) / _CHECK_RAD)))
            for k in range(n + 1):
                x, y, yaw = a + (b - a) * (k / n)
                scene.set_base(base_placement((x, y, yaw)))
                hits = [p for p in scene.proximities(positions, allowance, None, within=0.0, robot_pairs=False)
                        if p.colliding]
                if hits:
                    raise MotionError(f"driving, {hits[0].describe()}")
    finally:
        scene.set_base(base)
    return waypoints
