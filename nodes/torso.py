"""The torso's height: ``move_torso`` raises or lowers it (a resolver sees the robot with it at
another height through ``PlanningState.with_torso_at``, a what-if like ``standing_at``).

A PR2 pouring into a cup on a worktop tips the cup with its arm raised high and its wrist at
the end of its flex: the last 30 degrees that empty the cup are out of its reach at the
scenarios' torso of 0.2 m, and within it with the torso at its top, the shoulder 11 cm
higher. The torso is slow (the URDF's 13 mm/s; 11 cm take 10.6 s at SPEED's 0.8 of it): a
tree raises it only when a resolver says a task needs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from cutpour.kinematics import PR2_TORSO, joint_motion
from cutpour.planning.torso import TORSO_TOLERANCE_M, torso_height, torso_top
from cutpour.language.registry import Param

from .motion import SPEED, MotionLeaf, NodeFailure, Segment

if TYPE_CHECKING:
    from .base import Leaf

__all__ = ["MoveTorso", "torso_motion", "TORSO_LEAVES"]

class MoveTorso(MotionLeaf):
    """Raise or lower the torso to ``height``, the arms as they are (what they hold goes with
    them), at SPEED's fraction of the torso's speed limit (10 mm/s); the motion checked for
    collisions like any other."""

    NODE_TYPE = "move_torso"
    PARAMS = (Param("height", "any", doc="the torso's height (0 to the PR2's 0.31), usually \"{torso}\"",
                    unit="m"),)

    def segments(self) -> list[Segment]:
        value = self.value("height")
        try:
            height = float(value)
        except (TypeError, ValueError):
            raise NodeFailure(f"a torso height is a number of metres, not {value!r}") from None
        _within_limits(self, height)
        now = torso_height(self.state)
        if abs(height - now) <= TORSO_TOLERANCE_M:
            self.done = f"the torso at {now:.2f} m already"
            return []
        self.done = f"the torso at {height:.2f} m"
        return [Segment(f"{'raise' if height > now else 'lower'} the torso to {height:.2f} m",
                        torso_motion(self, lambda now: height))]


def torso_motion(leaf: Leaf, height: Callable[[float], float]) -> Callable[[np.ndarray], Any]:
    """A plan moving only the torso, from its height in the positions planned from to
    ``height(that height)`` (m), at SPEED's fraction of its speed limit; a NodeFailure when
    that is beyond its limits."""
    index = leaf.robot.joint_index(PR2_TORSO)

    def plan(positions: np.ndarray) -> Any:
        now = float(positions[index])
        goal = positions.copy()
        goal[index] = height(now)
        _within_limits(leaf, float(goal[index]), now)
        return joint_motion(leaf.robot, positions, goal, velocity_scale=SPEED["velocity_scale"])

    return plan


def _within_limits(leaf: Leaf, height: float, now: float | None = None) -> None:
    """A NodeFailure when the torso cannot go to ``height`` (m; from ``now``, when given)."""
    low, top = float(leaf.robot.lower[leaf.robot.joint_index(PR2_TORSO)]), torso_top(leaf.robot)
    if not low - TORSO_TOLERANCE_M <= height <= top + TORSO_TOLERANCE_M:
        start = "" if now is None else f"from {now:.3f} m "
        raise NodeFailure(f"the torso goes from {low:.2f} m to {top:.2f} m, not {start}to {height:.3f} m")


TORSO_LEAVES = (MoveTorso,)
