"""The simulated world (``cutpour.world``): the only module that talks to PyBullet.

Issue 2 brings the robot loader (the same URDF the kinematics uses); the kitchen, the
objects, cutting and liquids follow with the scenarios.
"""

from .pr2 import PR2Body, connect, load_pr2

__all__ = ["PR2Body", "connect", "load_pr2"]
