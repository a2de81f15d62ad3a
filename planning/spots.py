"""Spots to put an object at: nearer an edge of its worktop, and beside where a held object
was taken when that place is no longer free.

A pour into a target further into a worktop than an arm can tip a source over (about 0.35 m
from an edge with the torso at 0.2 m) cannot be done from anywhere along it; a person, and a
PR2, would first move the target nearer. ``resolve_pour`` with ``move_target`` looks for a
spot for it here and rehearses the pour as it would be with the target there
(``state.with_object_moved``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.files.scene_checks import basin_outline, footprint_outline, surface_outline
from cutpour.kinematics.reproducible import norm

from .failure import NodeFailure
from .poses import level_axes
from .scene import surface_under
from .standing import stand_candidates

if TYPE_CHECKING:
    from .state import PlanningState

__all__ = ["NEARER_SPOTS_TRIED", "nearer_spots", "spots_to_move_to", "NEARER_IN_M", "NEARER_CLEAR_M",
           "NEARER_SLIDES_M", "spots_beside", "BESIDE_SHIFTS_M", "BESIDE_CLEAR_M"]

#: How many spots nearer an edge a target or a food out of reach is tried at, the nearest first.
NEARER_SPOTS_TRIED = 4
#: How far from the edge a target moved nearer is put (m, its centre): well inside the reach
#: of a pour from that edge.
NEARER_IN_M = 0.20
#: How far a spot keeps the moved object's footprint from every other object's and from the
#: sink basin (m): room for the fingers that put it down and for the source beside it.
NEARER_CLEAR_M = 0.08
#: How far along the edge a spot is slid, either way, when straight in from the object the
#: place is taken (m, the nearest first).
NEARER_SLIDES_M = (0.0, 0.12, -0.12, 0.24, -0.24)
#: How much nearer an edge a spot must be than the object is (m): a move that gains less
#: does not bring a pour into reach.
NEARER_GAIN_M = 0.05
#: How far a footprint keeps inside the worktop's edge (m).
EDGE_KEEP_M = 0.04
#: How far from where it was taken an object put back may be put instead, along its own level
#: axes (m, the nearest first): a knife's place beside the food it cut, the food's end now
#: within the margin of the blade coming down.
BESIDE_SHIFTS_M = (0.05, 0.10)
#: How far such a spot keeps the object's footprint from every other object's (m).
BESIDE_CLEAR_M = 0.02


def _worktop_and_others(state: PlanningState, name: str, surface: str) -> tuple[Any, Any, list]:
    """The outline of ``surface`` shrunk by EDGE_KEEP_M, its basin's (None: none), and the
    footprints of the objects that no gripper holds (a carried one goes where the hand goes),
    ``name`` left out."""
    senses, kitchen = state.senses, state.kitchen
    top = kitchen.surfaces[surface]
    inside = surface_outline(top.center, top.size).buffer(-EDGE_KEEP_M)
    basin = basin_outline(kitchen) if kitchen.sink is not None and kitchen.sink.surface == surface else None
    others = []
    for other in senses.visible():
        if other == name or any(senses.holding(arm) == other for arm in ("left", "right")):
            continue
        there = senses.detect(other)
        others.append(footprint_outline(senses.perceive(other).knowledge, tuple(there.translation[:2]), there.rotation))
    return inside, basin, others


def spots_beside(state: PlanningState, name: str, pose: pin.SE3, surface: str | None) -> list[pin.SE3]:
    """Poses for held object ``name`` near ``pose`` (where it was taken, on ``surface``): moved
    by BESIDE_SHIFTS_M along each of its level axes, either way, its footprint inside the
    worktop, off the basin and BESIDE_CLEAR_M clear of every other object; the nearest first."""
    if state.kitchen is None or surface is None:
        return []
    inside, basin, others = _worktop_and_others(state, name, surface)
    knowledge = state.senses.perceive(name).knowledge
    spots = []
    for shift in BESIDE_SHIFTS_M:
        for axis in level_axes(pose):
            for way in (1.0, -1.0):
                at = pose.translation + way * shift * axis
                outline = footprint_outline(knowledge, tuple(at[:2]), pose.rotation)
                if not outline.within(inside) or (basin is not None and outline.intersects(basin)):
                    continue
                if any(outline.distance(o) < BESIDE_CLEAR_M for o in others):
                    continue
                spots.append(pin.SE3(pose.rotation, at))
    return spots


def nearer_spots(state: PlanningState, name: str, stands: list[np.ndarray]) -> list[np.ndarray]:
    """Where object ``name`` could be put nearer an edge of the worktop it stands on: for each
    edge the robot can stand at (one of ``stands``, the places ``stand_candidates`` gives, faces
    it), NEARER_IN_M in from it, straight in from where the object is or slid along, its
    footprint inside the worktop, off the basin, and NEARER_CLEAR_M clear of every other
    object seen; the least far from where it is first. World (x, y, z): the height it stands
    at now."""
    senses = state.senses
    kitchen = state.kitchen
    pose = senses.detect(name)
    surface = surface_under(state, pose)
    if kitchen is None or surface is None:
        return []
    top = kitchen.surfaces[surface]
    inside, basin, others = _worktop_and_others(state, name, surface)
    seen = senses.perceive(name)
    (cx, cy), (sx, sy) = top.center, top.size
    # (the axis across the edge, its coordinate, the way in, the yaw of a base facing it)
    sides = [(0, cx - sx / 2, 1.0, 0.0), (0, cx + sx / 2, -1.0, math.pi),
             (1, cy - sy / 2, 1.0, math.pi / 2), (1, cy + sy / 2, -1.0, -math.pi / 2)]
    edges = [(axis, edge, inward) for axis, edge, inward, yaw in sides
             if any(abs(math.remainder(float(p[2]) - yaw, 2 * math.pi)) < 1e-6 for p in stands)]
    spots = []
    for axis, edge, inward in edges:
        if inward * (pose.translation[axis] - edge) < NEARER_IN_M + NEARER_GAIN_M:
            continue  # near that edge already
        for slide in NEARER_SLIDES_M:
            xy = np.array(pose.translation[:2], dtype=float)
            xy[axis] = edge + inward * NEARER_IN_M
            xy[1 - axis] += slide
            outline = footprint_outline(seen.knowledge, tuple(xy), pose.rotation)
            if not outline.within(inside):
                continue
            if basin is not None and outline.distance(basin) < NEARER_CLEAR_M:
                continue
            if any(outline.distance(o) < NEARER_CLEAR_M for o in others):
                continue
            spots.append(np.array([xy[0], xy[1], pose.translation[2]]))
    spots.sort(key=lambda s: float(norm(s[:2] - pose.translation[:2])))
    return spots


def spots_to_move_to(state: PlanningState, thing: Any) -> tuple[pin.SE3, list[np.ndarray]]:
    """Where ``thing`` is and the spots nearer an edge it could be put at (:func:`nearer_spots`);
    NodeFailure when it cannot be picked up or there is no such spot."""
    if "pick_up" not in thing.knowledge.affordances:
        raise NodeFailure(f"the {thing.name} cannot be picked up to be put nearer")
    at = state.senses.detect(thing.name)
    spots = nearer_spots(state, thing.name, stand_candidates(state, [at.translation])[1:])
    if not spots:
        raise NodeFailure(f"there is no free spot for the {thing.name} nearer an edge the robot can stand at")
    return at, spots
