"""The simulated world (``cutpour.world``): the only package that talks to PyBullet.

``scene`` builds and steps a scenario's world (the PR2 from the same URDF the kinematics uses,
the kitchen of ``kitchen``, the objects of ``bodies`` and ``containers``) and keeps its own
record of what happened; ``interface`` is all the nodes see of it; ``injector`` carries out a
scenario's faults; ``camera`` records videos.
"""

from .quiet import quiet_c_output

with quiet_c_output():  # pybullet prints its build time from C when imported
    import pybullet  # noqa: F401

from .pr2 import PR2Body, connect, load_pr2  # noqa: E402

__all__ = ["PR2Body", "connect", "load_pr2"]
