"""Writing where a resolver puts an object nearer an edge (the spots themselves are found by
:mod:`cutpour.planning.spots`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from cutpour.planning.standing import stand_value

if TYPE_CHECKING:
    from .base import Leaf

__all__ = ["write_move"]


def write_move(leaf: Leaf, role: str, name: str, arm: str, stand: np.ndarray, spot: np.ndarray) -> None:
    """Write where a resolver puts object ``name`` nearer an edge, and how: ``<role>_arm``,
    ``<role>_stand`` and ``<role>_at`` (``target`` for a pour's target, ``food`` for a cut's
    food), and say so before what the resolver found with it there."""
    xy = [round(float(spot[0]), 4), round(float(spot[1]), 4)]
    leaf.write(f"{role}_arm", arm)
    leaf.write(f"{role}_stand", stand_value(stand))
    leaf.write(f"{role}_at", xy)
    leaf.feedback_message = (f"put the {name} at {xy} with the {arm} arm, standing at {stand_value(stand).xy}; "
                             "then " + leaf.feedback_message)
