"""The simulated world (``cutpour.world``): the only module that talks to PyBullet.

Issue 2 brings the robot loader (the same URDF the kinematics uses); the kitchen, the
objects, cutting and liquids follow with the scenarios.
"""

import os as _os
import sys as _sys


def _import_pybullet_quietly() -> None:
    """pybullet prints its build time from C on import; keep it off the user's terminal."""
    if "pybullet" in _sys.modules:
        return
    _sys.stdout.flush()
    _sys.stderr.flush()
    try:
        saved, saved_err = _os.dup(1), _os.dup(2)
    except OSError:
        import pybullet  # noqa: F401
        return
    with open(_os.devnull, "w") as devnull:
        _os.dup2(devnull.fileno(), 1)
        _os.dup2(devnull.fileno(), 2)
        try:
            import pybullet  # noqa: F401
        finally:
            try:  # C's stdout buffer, when it is a file, would print the line at exit
                import ctypes
                import ctypes.util

                ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").fflush(None)
            except (OSError, AttributeError):
                pass
            _os.dup2(saved, 1)
            _os.dup2(saved_err, 2)
            _os.close(saved)
            _os.close(saved_err)


_import_pybullet_quietly()

from .pr2 import PR2Body, connect, load_pr2  # noqa: E402

__all__ = ["PR2Body", "connect", "load_pr2"]
