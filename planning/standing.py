"""Where to stand: base poses facing the worktop that holds what a task needs, nearest first,
and how far what a task needs is from the shoulders there; a resolver checks a place with
``state.standing_at(pose)``, the robot's view as it would be from there.

A resolver checks its key poses (a knife's grasp, the hold, the slices) from where the robot
stands; when they are not all reachable it checks them from each candidate place along the
worktop's edges the base can stand at, and writes the first that works (``stand``), which
``move_base`` then drives to. The place the robot stands at is the first candidate: a task
that needs no driving does not drive.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
import shapely
from shapely import affinity
from shapely.geometry import box

from cutpour.kinematics.base_motion import base_placement
from cutpour.plans import Stand
from cutpour.kinematics.base_planner import standable
from cutpour.files.scene_checks import PR2_BASE_HALF_M, surface_outline
from cutpour.kinematics.reproducible import norm
from cutpour.kinematics.steps import step as planning_step

from .scene import planning_scene, surface_under
from .state import here_pose

if TYPE_CHECKING:
    from .state import PlanningState

__all__ = ["from_shoulders", "from_the_nearest", "stand_candidates", "stand_value", "here_pose", "within_reach", "first_place", "FirstPlace", "SHOULDER_REACH_M", "STAND_OFF_M", "STAND_STEP_M", "STAND_SPAN_M", "TURNED_TO"]

#: How far outside a worktop's edge the base's centre stands (m): half the PR2's base and 2 cm
#: (the base planner keeps 5 mm of the furniture, a drive ends within 1 cm of its goal).
STAND_OFF_M = PR2_BASE_HALF_M + 0.02
#: How far apart the places along an edge are (m).
STAND_STEP_M = 0.10
#: How far beyond the span of what is needed, along an edge, places are tried (m): the arms'
#: reach to the side.
STAND_SPAN_M = 0.6
#: How far the base turns from facing a worktop to put an arm's side to it (rad,
#: counter-clockwise): the right side a quarter turn to the left.
TURNED_TO = {"right": math.pi / 2, "left": -math.pi / 2}
#: How much further off the edge than STAND_OFF_M a base with a side to the worktop may stand,
#: the nearest that is clear first (m): a parked arm reaches 7 cm out at the side.
TURNED_BACK_OFF_M = (0.0, 0.03, 0.06, 0.09, 0.12)


def stand_value(pose: np.ndarray) -> Stand:
    """A base pose (x, y, yaw rad) as ``move_base`` takes it."""
    return Stand.of(pose[0], pose[1], pose[2])


def stand_candidates(state: PlanningState, points: list[np.ndarray], side_to: tuple[str, ...] = ()) -> list[np.ndarray]:
    """Places to stand (x, y, yaw) to work at the worktop under the first of ``points``:
    where the robot stands now first, then along each edge of that worktop the base fits at
    (on the floor, clear of the other furniture), facing it, within STAND_SPAN_M of the
    points' span along the edge, where the base with the arms as they are keeps clear of the
    objects, nearest to the robot first. Then, for each arm in ``side_to``, the same places
    with the base turned a quarter turn, that arm's side to the worktop, as near it as the
    arms as they are let it stand: that shoulder up to 0.24 m nearer the edge than facing it
    (0.15 m with the arms parked), for the arm to reach further in (to take a thing; a cut or
    a pour needs both arms, or the target in front of the robot)."""
    here = state.here()
    kitchen = state.kitchen
    surface = surface_under(state, pin.SE3(np.eye(3), np.asarray(points[0], dtype=float)))
    if kitchen is None or surface is None:
        return [here]
    top = kitchen.surfaces[surface]
    (cx, cy), (sx, sy) = top.center, top.size
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    blocked = np.array([*(surface_outline(s.center, s.size) for s in kitchen.surfaces.values()),
                        *(surface_outline(w.center, w.size) for w in kitchen.walls)], dtype=object)
    room = box(kitchen.floor.x[0], kitchen.floor.y[0], kitchen.floor.x[1], kitchen.floor.y[1]) \
        if kitchen.floor is not None else None
    # where the base, the arms as they are, would come too near an object at the edge: no place
    scene, _ = planning_scene(state)
    floor = (*kitchen.floor.x, *kitchen.floor.y) if kitchen.floor is not None else None
    joints = state.joint_positions()
    # the same map for every search from this state (a resolver asks along a worktop a few times)
    free = state.cache.free_spaces((scene.state_key(), joints.tobytes(), floor),
                                   lambda: standable(scene, joints, floor))

    def fits(x: float, y: float, yaw: float) -> bool:
        planning_step()  # a candidate place checked
        square = affinity.rotate(box(x - PR2_BASE_HALF_M, y - PR2_BASE_HALF_M, x + PR2_BASE_HALF_M, y + PR2_BASE_HALF_M),
                                 yaw, use_radians=True)
        if room is not None and not square.within(room):
            return False
        if (shapely.area(shapely.intersection(square, blocked)) > 1e-9).any():
            return False
        return free((x, y, yaw))

    found = []
    # (fixed coordinate of the base's centre, along which axis it runs, which way is away from
    # the worktop, yaw facing it)
    edges = [(cx - sx / 2 - STAND_OFF_M, 1, -1.0, 0.0), (cx + sx / 2 + STAND_OFF_M, 1, 1.0, math.pi),
             (cy - sy / 2 - STAND_OFF_M, 0, -1.0, math.pi / 2), (cy + sy / 2 + STAND_OFF_M, 0, 1.0, -math.pi / 2)]
    turns = (0.0, *(TURNED_TO[arm] for arm in side_to))
    for fixed, along, away, facing in edges:
        span = (min(ys), max(ys)) if along == 1 else (min(xs), max(xs))
        lo, hi = span[0] - STAND_SPAN_M, span[1] + STAND_SPAN_M
        for t, turn in itertools.product(np.arange(lo, hi + 1e-9, STAND_STEP_M), turns):
            yaw = math.remainder(facing + turn, 2 * math.pi)
            # a side to the worktop: back off as far as the parked arm reaches out at that side
            for back in (0.0,) if turn == 0.0 else TURNED_BACK_OFF_M:
                x, y = (fixed + away * back, t) if along == 1 else (t, fixed + away * back)
                if fits(x, y, yaw):
                    found.append((turn != 0.0, np.array([x, y, yaw])))
                    break
    # facing the worktop first: a side to it only where no facing place will do
    found.sort(key=lambda p: (p[0], float(norm(p[1][:2] - here[:2]))))
    return [here] + [pose for _, pose in found]


#: How far (horizontally) from a shoulder the PR2's gripper reaches (m): a place to stand
#: from which a needed point is further from both shoulders is not tried.
SHOULDER_REACH_M = 0.85


def within_reach(state: PlanningState, stand: np.ndarray, points: list[np.ndarray], arm: str | None = None) -> bool:
    """Whether every point is within SHOULDER_REACH_M of a shoulder (``arm``'s, when given),
    the base at ``stand``."""
    return all(from_shoulders(state, stand, p, arm) <= SHOULDER_REACH_M for p in points)


def from_shoulders(state: PlanningState, stand: np.ndarray, point: np.ndarray, arm: str | None = None) -> float:
    """How far (horizontally, m) ``point`` is from the nearer shoulder (``arm``'s, when
    given), the base at ``stand``."""
    base = base_placement(stand)
    shoulders = [(base * state.robot.frame_pose(state.joint_positions(), f"{side[0]}_shoulder_pan_link")).translation
                 for side in ((arm,) if arm else ("right", "left"))]
    return min(float(norm((point - s)[:2])) for s in shoulders)


def from_the_nearest(state: PlanningState, nearest: tuple[np.ndarray, list[str]] | None, candidates: list[np.ndarray],
                     points: dict[str, np.ndarray]) -> str:
    """What a resolver says of the nearest other place it tried (its pose and why not there),
    or, when no place had everything within SHOULDER_REACH_M of a shoulder, how far the
    furthest thing is from the nearer shoulder at the place where it comes closest."""
    if nearest is not None:
        (x, y, _), reasons = nearest
        return f" (from the nearest, [{x:.2f}, {y:.2f}]: " + "; ".join(reasons) + ")"
    best = None
    for stand in candidates[1:]:
        far = max(((from_shoulders(state, stand, p), name) for name, p in points.items()), key=lambda d: d[0])
        if best is None or far[0] < best[0][0]:
            best = (far, stand)
    if best is None:
        return " (the base fits at no place along it)"
    (distance, name), (x, y, _) = best
    return (f" (where it comes closest, [{x:.2f}, {y:.2f}], the {name} is {distance:.2f} m from a shoulder; "
            f"an arm reaches {SHOULDER_REACH_M:.2f} m)")


@dataclass(frozen=True)
class FirstPlace:
    """What :func:`first_place` found: the place (x, y, yaw; None when none did), its index
    among the candidates (0: where the robot stands), what the check there gave, why not
    from where the robot stands, and the nearest other place tried with why not there."""

    stand: np.ndarray | None
    index: int
    found: Any
    here_reasons: list[str]
    nearest: tuple[np.ndarray, list[str]] | None


def first_place(state: PlanningState, candidates: list[np.ndarray], points: list[np.ndarray],
                check: Callable[[PlanningState], tuple[Any, list[str]]], arm: str | None = None) -> FirstPlace:
    """The first of ``candidates`` (where the robot stands first, see :func:`stand_candidates`)
    from which ``check`` finds the task (a true first value), asked of the robot's view from
    there; the others only where every one of ``points`` is within reach of a shoulder
    (``arm``'s, when given). The one search for where to stand of every resolver: each gives
    only its key points and its check, which says why not (its second value) where it fails."""
    here_reasons: list[str] = []
    nearest = None
    for k, stand in enumerate(candidates):
        if k > 0 and not within_reach(state, stand, points, arm):
            continue
        found, reasons = check(state.standing_at(stand))
        if k == 0:
            here_reasons = reasons
        elif nearest is None:
            nearest = (stand, reasons)
        if found:
            return FirstPlace(stand, k, found, here_reasons, nearest)
    return FirstPlace(None, -1, None, here_reasons, nearest)
