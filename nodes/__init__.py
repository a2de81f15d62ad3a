"""Atomic behaviours (``cutpour.nodes``): the py_trees leaves that trees are made of.

Each leaf declares its parameters, and the blackboard keys it writes, on its class (see
:mod:`cutpour.nodes.base`); :func:`register_nodes` puts them in a registry. The generic leaves
are in :mod:`.generic`, the robot's in :mod:`.manipulation`, :mod:`.cutting`, :mod:`.pouring`, :mod:`.navigation` and :mod:`.torso`, on the motion
lifecycle of :mod:`.motion`. They sense and act on the world only through
:class:`cutpour.robot_interface.RobotInterface`, and plan by asking :mod:`cutpour.planning` on
the robot's beliefs (``Leaf.state``).
"""

from cutpour.language.registry import Registry

from .base import BadStatus, Leaf, MissingInput, leaf_type
from .cutting import CUTTING_LEAVES
from .generic import Check, Fail, SetValue, Succeed, Wait
from .manipulation import MANIPULATION_LEAVES
from .navigation import NAVIGATION_LEAVES
from .pouring import POURING_LEAVES
from .torso import TORSO_LEAVES

__all__ = ["BadStatus", "Leaf", "MissingInput", "leaf_type", "register_nodes", "Wait", "SetValue", "Check", "Succeed", "Fail"]

BUILTIN_LEAVES = (Wait, SetValue, Check, Succeed, Fail, *MANIPULATION_LEAVES, *CUTTING_LEAVES, *POURING_LEAVES, *NAVIGATION_LEAVES, *TORSO_LEAVES)


def register_nodes(registry: Registry) -> None:
    """Register cutpour's own leaves."""
    for cls in BUILTIN_LEAVES:
        registry.register(leaf_type(cls))
