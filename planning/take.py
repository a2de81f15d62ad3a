"""Where to stand to take a thing: here when the arm reaches its grasp, its way in and its
lift; else the nearest place along its worktop from which it does (facing the worktop first,
then with that arm's side to it, to reach further in)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .failure import NodeFailure
from .grasps import pickup_poses
from .reach import reach_each
from .standing import first_place, from_the_nearest, stand_candidates

if TYPE_CHECKING:
    from cutpour.robot_interface import Seen

    from .state import PlanningState

__all__ = ["TakePlace", "where_to_take", "cannot_take"]


@dataclass(frozen=True)
class TakePlace:
    """Where the base stands (x, y, yaw) to take a thing, and whether that is where it stands now."""

    stand: np.ndarray
    here: bool


def cannot_take(state: PlanningState, arm: str, thing: Seen) -> str | None:
    """Why ``arm`` cannot take ``thing`` from where the robot (in ``state``) stands; None: it can."""
    poses = pickup_poses(state, arm, thing, state.senses.detect(thing.name))
    _, problem = reach_each(state, arm, list(zip((f"the way to the {thing.name}", f"the {thing.name}",
                                                  f"the {thing.name} lifted"), poses)))
    return None if problem is None else f"the {arm} arm {problem}"


def where_to_take(state: PlanningState, arm: str, thing: Seen) -> TakePlace:
    """The first place to stand from which ``arm`` takes ``thing`` (here first); NodeFailure
    saying what is out of reach here and from the nearest other place (or how far the thing is
    from a shoulder where it comes closest) when there is none."""
    if state.senses.holding(arm) is not None:
        raise NodeFailure(f"the {arm} gripper already holds the {state.senses.holding(arm)}")
    at = state.senses.detect(thing.name).translation
    candidates = stand_candidates(state, [at], side_to=(arm,))
    def check(there: PlanningState) -> tuple[bool, list[str]]:
        problem = cannot_take(there, arm, thing)
        return problem is None, [] if problem is None else [problem]

    place = first_place(state, candidates, [at], check, arm)
    if place.stand is not None:
        return TakePlace(place.stand, place.index == 0)
    raise NodeFailure(f"{'; '.join(place.here_reasons)}; and from no place to stand along the worktop"
                      + from_the_nearest(state, place.nearest, candidates, {thing.name: at}))
