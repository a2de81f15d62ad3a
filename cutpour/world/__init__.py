"""The simulated world (``cutpour.world``): the only module that talks to PyBullet.

Issue 2 brings the robot loader (the same URDF the kinematics uses); the kitchen, the
objects, cutting and liquids follow with the scenarios.
"""

from .quiet import quiet_c_output

with quiet_c_output():  # pybullet prints its build time from C when imported
    import pybullet  # noqa: F401

from .pr2 import PR2Body, connect, load_pr2  # noqa: E402

__all__ = ["PR2Body", "connect", "load_pr2"]
