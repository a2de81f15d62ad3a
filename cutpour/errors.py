"""One error base for cutpour, so a caller can tell "this input is wrong" from a bug.

``CutpourError`` is the root. Input errors (a malformed file, an unknown frame name, a
target that makes no sense) exit with code 2 before anything runs; robot failures (a
pose that cannot be reached) are reported as a node's FAILURE with a readable reason.
"""

from __future__ import annotations

__all__ = ["CutpourError", "InputError"]


class CutpourError(Exception):
    """Base of every error cutpour raises on purpose."""


class InputError(CutpourError):
    """The user's input is wrong: the command line turns it into one message and exit code 2."""
