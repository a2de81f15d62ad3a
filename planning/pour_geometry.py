"""The poses of a pour (thesis 4.2, 5.5.2), from the two containers' shapes: the source's lip,
the side grasp that takes a container, the tilt-approach over the target and the tilt's and
the tilt-back's waypoints about the lip, with the speeds each part of a pour moves at.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.kinematics.reproducible import matmul, norm

from .arm import SPEED
from .failure import NodeFailure
from .reach import looked_at

if TYPE_CHECKING:
    from .scene import Guard
    from .state import Senses

#: The sides of a target a pour may come from.
SIDES = ("front", "back", "left", "right")

__all__ = ["SIDES", "side_direction", "TILT_SPEED", "POURING", "CARRY", "TURNING", "UPRIGHTING", "LIFT_M", "RIM_MARGIN_M", "EMPTYING_RESTARTS", "EMPTYING_SEED", "TAKE_RESTARTS", "TAKE_SEED", "POUR_INSET_M", "TARGET_TOLERANCE_M", "CLEARANCE_M", "ABOVE_TILT_APPROACH_M", "container_geometry", "beside_target", "lip_frame", "SIDE_GRASP_PITCH_DEG", "FINGERS_CLEAR_DEG", "AWAY_GRASP_MAX_TURN_DEG", "TAKE_PLACES_TRIED", "POUR_PLACES_TRIED", "MOVER_PLACES_TRIED", "TAKE_PATH_SAMPLES", "side_grasp", "side_pickup", "fingers_clear", "pour_turn", "lip_drop", "lip_height", "approach_offset", "lip_pose", "tilt_waypoints", "untilt_waypoints", "lip_in_source", "tilted", "pour_lines", "follow", "PourAsk"]

TILT_SPEED = math.radians(40.0)  # rad/s
POURING = {"angular_speed": TILT_SPEED, "linear_speed": 0.08, "max_angular_step_rad": math.radians(4.0)}
# carrying a full source upright: slow enough that nothing sloshes out
CARRY = {"linear_speed": 0.2, "velocity_scale": 0.5}
# turns and moves while nothing flows (to horizontal, down, and all the way back)
TURNING = {"angular_speed": math.radians(90.0), "linear_speed": 0.15, "max_angular_step_rad": math.radians(4.0)}
# the turn back upright at the end of a tilt: as a person snaps a cup up to stop a pour, the
# lip rises over the beads still rolling towards it (a quarter pour of seed 21 of a sweep of its
# own ended 4 beads over turning back at TURNING's speed, 3 over at this one)
UPRIGHTING = {**TURNING, "angular_speed": math.radians(180.0)}
LIFT_M = 0.08
RIM_MARGIN_M = 0.010  # the lip this far outside the target's opening before the tilt (m): the bodies side by side keep the safety margin
#: How many other arm configurations over the tilt-approach a resolver follows the emptying
#: tip from when the one it rehearsed cannot (seeded IK restarts: reproducible).
EMPTYING_RESTARTS = 3
EMPTYING_SEED = 5
#: Arm configurations over a source's way in tried besides the rehearsed one for the straight
#: way in to its grasp, and the seed they are drawn with (reproducible).
TAKE_RESTARTS = 3
TAKE_SEED = 9
POUR_INSET_M = 0.008  # the lip inside the target's rim at the end of the tilt (m)
TARGET_TOLERANCE_M = 0.015  # how far the lip may be from where the target wants it before a tilt (m)
CLEARANCE_M = 0.01  # the source above the target's rim, where it is over it (m)
ABOVE_TILT_APPROACH_M = 0.10  # the source is carried to this far over its tilt-approach pose, then lowered (m)


def container_geometry(thing: Any) -> tuple[float, float, float]:
    """(opening radius, total height, body radius) of a container (m)."""
    c = thing.knowledge.shape.container
    if c is None:
        raise NodeFailure(f"the {thing.name} is not a container")
    opening = c.neck.radius if c.neck else c.radius
    return opening, c.total_height, c.radius


def beside_target(source: Any, target: Any, direction: np.ndarray) -> bool:
    """Whether the source, at its tilt-approach, stands beside the target (its bottom below the
    target's rim, as a cup's does) rather than above it (a bottle raised over the opening):
    then the gripper must hold it from the side away from the target."""
    _, s_height, _ = container_geometry(source)
    return float(approach_offset(source, target, direction, np.eye(3))[2]) < s_height


def lip_frame(arm: str) -> str:
    return f"{arm}_held_lip"


#: How far a side grasp points down from the horizontal (deg): the PR2's forearm, 5 cm
#: under its axis, would otherwise sweep the worktop a cup stands on.
SIDE_GRASP_PITCH_DEG = 35.0
#: The most a side grasp may point away from the pour's direction (deg): further, a finger or
#: the palm is between the source and the target.
FINGERS_CLEAR_DEG = 50.0
#: The furthest a grasp away from the pour's target may turn from a grasp from the robot (deg).
AWAY_GRASP_MAX_TURN_DEG = 135.0
#: When no one place has source and target in reach: how many places to pour from (the
#: nearest to the target) and, for each side, to take the source at are tried together, at most.
TAKE_PLACES_TRIED = 3
POUR_PLACES_TRIED = 5
#: How many places to stand at a target out of reach is tried to be moved nearer from,
#: besides where the robot stands (at NEARER_SPOTS_TRIED spots).
MOVER_PLACES_TRIED = 4
#: How many arm configurations after the start along the straight joint move to a source's way
#: in a resolver checks (the move from a parked arm sweeps the most room).
TAKE_PATH_SAMPLES = 11


def side_grasp(senses: Senses, thing: Any, pose: pin.SE3, toward: np.ndarray | None = None) -> pin.SE3:
    """The gripper pose that takes an upright container from the side, reaching towards its
    axis at 55% of its body's height (horizontally ``toward``, by default from the robot),
    pitched down by :data:`SIDE_GRASP_PITCH_DEG` so that the forearm behind it stays above the
    worktop."""
    _, total, _ = container_geometry(thing)
    body = thing.knowledge.shape.container.height
    if toward is None:
        toward = pose.translation - senses.base.translation
    toward = np.array([toward[0], toward[1], 0.0])
    pitch = math.radians(SIDE_GRASP_PITCH_DEG)
    x = toward / norm(toward) * math.cos(pitch) + np.array([0.0, 0.0, -math.sin(pitch)])
    y = np.cross([0.0, 0.0, 1.0], x)
    y /= norm(y)
    point = pose.translation + np.array([0.0, 0.0, -total / 2 + 0.55 * body])
    return pin.SE3(np.column_stack([x, y, np.cross(x, y)]), point)


def side_pickup(senses: Senses, thing: Any, pose: pin.SE3, pour_direction: np.ndarray | None = None,
                reachable: Any = None) -> tuple[pin.SE3, pin.SE3, pin.SE3]:
    """The gripper poses of picking a container up from the side: before (back and up), at
    the grasp, lifted. For a pour (``pour_direction``, source to target), from the side away
    from the target when the arm reaches it (``reachable(pose)``), so that no finger comes
    between the two: else from the robot."""
    ways = [None]
    if pour_direction is not None:
        from_robot = pose.translation - senses.base.translation
        cosine = float(matmul(pour_direction[:2], from_robot[:2])) / (norm(pour_direction[:2]) *
                                                               norm(from_robot[:2]))
        if cosine > math.cos(math.radians(AWAY_GRASP_MAX_TURN_DEG)):
            ways.insert(0, np.asarray(pour_direction, dtype=float))
    for k, toward in enumerate(ways):
        grasp = side_grasp(senses, thing, pose, toward)
        point = grasp.translation
        above = pin.SE3(grasp.rotation, point - 0.08 * grasp.rotation[:, 0] + [0, 0, 0.04])
        poses = above, grasp, pin.SE3(grasp.rotation, point + [0, 0, 0.08])
        if k == len(ways) - 1 or reachable is None or all(reachable(p) for p in poses[:2]):
            return poses
    raise AssertionError("unreachable")


def fingers_clear(grasp: pin.SE3, direction: np.ndarray) -> bool:
    """Whether a side grasp (gripper pose) points within FINGERS_CLEAR_DEG of the pour's
    ``direction``: no finger, nor the palm, between the source and the target."""
    pointing = grasp.rotation[:2, 0]
    return float(matmul(pointing, direction[:2])) >= math.cos(math.radians(FINGERS_CLEAR_DEG)) * float(norm(pointing))


def pour_turn(grasp: pin.SE3, direction: np.ndarray) -> float:
    """The turn about the vertical (rad) that makes the gripper at ``grasp`` point along the
    pour's ``direction`` (seen from above)."""
    pointing = grasp.rotation[:2, 0]
    return float(math.remainder(math.atan2(direction[1], direction[0]) - math.atan2(pointing[1], pointing[0]),
                                2 * math.pi))


def side_direction(senses: Senses, side: str, target_pose: pin.SE3) -> np.ndarray:
    """The horizontal pouring direction (source towards target) for a side of the target, as
    the robot sees it: front is between the robot and the target."""
    away = target_pose.translation - senses.base.translation
    away[2] = 0.0
    away /= norm(away)
    left = np.cross([0.0, 0.0, 1.0], away)
    return {"front": away, "back": -away, "left": -left, "right": left}[side]


def _reach(source: Any, target: Any) -> float:
    """The lip's distance from the target's axis: just over the rim for a wide source; over the
    opening's inside when the source's opening is narrower than its body (a bottle's neck)."""
    t_open, _, _ = container_geometry(target)
    s_open, _, s_body = container_geometry(source)
    return t_open + RIM_MARGIN_M - (s_body - s_open)


def _outline(source: Any) -> np.ndarray:
    """Points on the outside of the source (its frame): rings at the bottom, where the body
    ends, where a shoulder meets the neck, and the top."""
    c = source.knowledge.shape.container
    _, total, _ = container_geometry(source)
    bottom = -total / 2
    rings = [(c.radius, bottom), (c.radius, bottom + c.height - c.shoulder_height)]
    rings += [(c.neck.radius, bottom + c.height), (c.neck.radius, total / 2)] if c.neck else [(c.radius, total / 2)]
    angles = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    return np.array([(r * np.cos(a), r * np.sin(a), z) for r, z in rings for a in angles])


def _pour_frame(direction: np.ndarray) -> np.ndarray:
    """Axes of a pour: x along the pouring direction (source to target), z up."""
    return np.column_stack([direction, np.cross([0.0, 0.0, 1.0], direction), [0.0, 0.0, 1.0]])


def lip_drop(source: Any, target: Any, direction: np.ndarray, angle: float, upright: np.ndarray,
             lip_xy: np.ndarray) -> float:
    """How far below its lip the source reaches over the target's opening when tilted by
    ``angle`` (rad) about the lip from its ``upright`` orientation, the lip at ``lip_xy`` from
    the target's axis (m; 0 when nothing of it is over the target)."""
    lip = lip_in_source(source, direction, upright).translation
    axis = np.cross([0.0, 0.0, 1.0], direction)
    turn = pin.exp3(axis / norm(axis) * angle)
    relative = matmul(_outline(source) - lip, matmul(turn, upright).T)  # senses axes, from the lip
    _, _, t_body = container_geometry(target)
    over = np.linalg.norm(relative[:, :2] + lip_xy[:2], axis=1) < t_body + RIM_MARGIN_M / 2
    return float(max(0.0, -relative[over, 2].min())) if over.any() else 0.0


def lip_height(source: Any, target: Any, direction: np.ndarray, angle: float, upright: np.ndarray,
               lip_xy: np.ndarray) -> float:
    """The lip's height above the target's rim at a tilt of ``angle``: the thesis' Z = source
    height / 5, or more where the source would otherwise reach down to the rim."""
    _, s_height, _ = container_geometry(source)
    return max(s_height / 5, lip_drop(source, target, direction, angle, upright, lip_xy) + CLEARANCE_M)


def approach_offset(source: Any, target: Any, direction: np.ndarray, upright: np.ndarray) -> np.ndarray:
    """Where the lip goes before the tilt, from the centre of the target's rim in the pour's
    axes (:func:`_pour_frame`): the source's knowledge (``poses: {tilt_approach: {xyz}}``, the
    same for every side: the sides are its turns), else derived from both shapes."""
    override = source.knowledge.poses.get("tilt_approach")
    if override is not None:
        return np.array(override.xyz, dtype=float)
    reach = _reach(source, target)
    return np.array([-reach, 0.0, lip_height(source, target, direction, 0.0, upright, -reach * direction)])


def lip_pose(senses: Senses, source: Any, target: Any, direction: np.ndarray, upright: np.ndarray) -> pin.SE3:
    """Where the source's lip goes before the tilt (the source upright, ``upright`` its
    orientation, by default the present one): as the thesis does it, the source beside the
    target and its lip Z = source height / 5 above the target's rim, the lip just over the
    rim (a wide cup); a bottle's lip goes over the opening's inside, high enough for its
    bottom to clear the rim. The source's knowledge may say otherwise (:func:`approach_offset`)."""
    _, t_height, _ = container_geometry(target)
    top = looked_at(senses, target.name).translation + np.array([0.0, 0.0, t_height / 2])
    return pin.SE3(upright, top + matmul(_pour_frame(direction), approach_offset(source, target, direction, upright)))


def tilt_waypoints(senses: Senses, source: Any, target: Any, direction: np.ndarray, angle: float, upright: pin.SE3,
                   rotation: np.ndarray) -> list[tuple[str, pin.SE3, dict]]:
    """The lip poses of a tilt (each with its motion's speeds) from ``upright`` (the tilt-
    approach pose of the lip; the source upright at ``rotation``) to ``angle``: one turn about
    the lip; or, when the upright source is over the target (a bottle, raised to clear the
    rim), a turn to horizontal, down to the pouring height, and the rest of the turn there
    (nothing flows from a bottle before it is past horizontal)."""
    t_open, t_height, _ = container_geometry(target)
    axis = looked_at(senses, target.name).translation + np.array([0.0, 0.0, t_height / 2])
    lip_xy = upright.translation - axis
    # while it turns, the lip moves in over the opening: what trickles out last drops straight
    # down from it (the source's body swings up and away faster than the lip moves in); a
    # tilt-approach pose from the source's knowledge is kept as it is given
    inward = max(0.0, -float(matmul(lip_xy[:2], direction[:2])) - (t_open - POUR_INSET_M))
    if "tilt_approach" in source.knowledge.poses:
        inward = 0.0
    tipped = tilted(upright, direction, angle)
    single = [(f"tilt {math.degrees(angle):.0f} deg", pin.SE3(tipped.rotation, tipped.translation + inward * direction),
               POURING)]
    first = math.pi / 2
    if angle <= first or lip_drop(source, target, direction, 0.0, rotation, lip_xy) == 0.0:
        return single
    low = max(lip_height(source, target, direction, a, rotation, lip_xy) for a in np.linspace(first, angle, 9))
    drop = lip_xy[2] - low
    if drop < 0.005:
        return single
    level = tilted(upright, direction, first)
    lowered = pin.SE3(level.rotation, level.translation - np.array([0.0, 0.0, drop]))
    return [(f"tilt {math.degrees(first):.0f} deg", level, TURNING), ("lower to pour", lowered, TURNING),
            (f"tilt {math.degrees(angle):.0f} deg", tilted(lowered, direction, angle - first), POURING)]


def untilt_waypoints(senses: Senses, source: Any, target: Any, direction: np.ndarray, angle: float,
                     rotation: np.ndarray) -> list[tuple[str, pin.SE3, dict]]:
    """The way back of :func:`tilt_waypoints` to the tilt-approach pose (the source upright
    at ``rotation``)."""
    upright = lip_pose(senses, source, target, direction, rotation)
    poses = [pose for _, pose, _ in tilt_waypoints(senses, source, target, direction, angle, upright, rotation)]
    if len(poses) == 1:
        return [("tilt back", upright, UPRIGHTING)]
    return [("tilt back to horizontal", poses[1], TURNING), ("raise", poses[0], TURNING),
            ("tilt back upright", upright, TURNING)]


def lip_in_source(source: Any, direction: np.ndarray, upright: np.ndarray) -> pin.SE3:
    """The lip of the source's opening towards ``direction`` (senses), in the source's frame,
    the source upright at orientation ``upright``."""
    opening, height, _ = container_geometry(source)
    return pin.SE3(np.eye(3), matmul(upright.T, opening * direction) + np.array([0.0, 0.0, height / 2]))


def tilted(pose: pin.SE3, direction: np.ndarray, angle: float) -> pin.SE3:
    """``pose`` turned by ``angle`` about the horizontal axis that tips its top towards ``direction``."""
    axis = np.cross([0.0, 0.0, 1.0], direction)
    return pin.SE3(matmul(pin.exp3(axis / norm(axis) * angle), pose.rotation), pose.translation)


def pour_lines(start: pin.SE3, turns: list[tuple[pin.SE3, dict]], emptied: pin.SE3 | None) -> list[tuple[pin.SE3, dict]]:
    """The straight lines of the lip from over the tilt-approach on, each with its speeds: down
    to ``start``, along the tilt's ``turns`` (pose, speeds), and on to ``emptied`` (the tip to
    empty the source) when given; as `approach` and `tilt` move it."""
    lines = [(start, CARRY)] + [(pose, {**SPEED, **speeds}) for pose, speeds in turns]
    return lines + ([(emptied, POURING)] if emptied is not None else [])


def follow(robot: Any, positions: np.ndarray, frame: str, base: pin.SE3, lines: list[tuple[pin.SE3, dict]],
           mask: np.ndarray, guard: Guard) -> np.ndarray:
    """The arm's joints at the end of ``lines`` (senses poses of ``frame``, each a straight
    motion from the one before, kept off obstacles by ``guard``), from ``positions``:
    MotionError when one does not exist."""
    for pose, speeds in lines:
        positions = guard.line(robot, positions, {frame: base.actInv(pose)}, active=mask, **speeds)
    return positions


@dataclasses.dataclass(frozen=True)
class PourAsk:
    """What a pour asks its resolver for: the arms it may use, the side of the target (or
    "auto") and one not to try again, the two containers, the tilt (deg), and the arm that
    already holds the source (None: it is to be taken)."""

    arms: list[str]
    side: str
    avoided: str | None
    source: Any
    target: Any
    angle: float
    holder: str | None
