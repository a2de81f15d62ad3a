"""Keeping Bullet's C-level chatter (its build time on import, URDF inertia warnings) off the
user's terminal: file descriptors 1 and 2 go to /dev/null for a moment, and C's own stdio
buffers are flushed there before they come back."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from functools import lru_cache

__all__ = ["quiet_c_output"]


@lru_cache(maxsize=1)
def _libc():  # noqa: ANN202 - a ctypes library, or None
    import ctypes
    import ctypes.util

    try:
        return ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
    except OSError:
        return None


@contextlib.contextmanager
def quiet_c_output() -> Iterator[None]:
    """Run the body with C's stdout and stderr silenced (Python's own output is flushed first)."""
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = os.dup(1), os.dup(2)
    except OSError:  # no descriptors to silence
        yield
        return
    with open(os.devnull, "w") as devnull:
        os.dup2(devnull.fileno(), 1)
        os.dup2(devnull.fileno(), 2)
        try:
            yield
        finally:
            libc = _libc()
            if libc is not None:  # a buffered C stdout would otherwise print it at exit
                libc.fflush(None)
            for fd, original in zip((1, 2), saved):
                os.dup2(original, fd)
                os.close(original)
