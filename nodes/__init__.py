"""Atomic behaviours (``cutpour.nodes``): py_trees leaves for cutting and pouring.

They arrive with the tree language and the world (issues 3 and 4); motion nodes call
:mod:`cutpour.kinematics` for every Cartesian motion.
"""

__all__: list[str] = []
