"""Errors of the kinematics layer, each carrying the data a caller needs to report it."""

from __future__ import annotations

from collections.abc import Iterable

from cutpour.errors import CutpourError, InputError

__all__ = [
    "KinematicsError",
    "UnknownNameError",
    "ShapeError",
    "QPSolverError",
    "MotionError",
]


def _nearest(name: str, choices: Iterable[str]) -> list[str]:
    import difflib

    return difflib.get_close_matches(name, list(choices), n=3, cutoff=0.5)


class KinematicsError(CutpourError):
    """Base of every error raised by :mod:`cutpour.kinematics`."""


class UnknownNameError(KinematicsError, InputError):
    """A frame or joint name the model does not have; suggests the nearest names."""

    def __init__(self, kind: str, name: str, choices: Iterable[str]):
        self.kind = kind
        self.name = name
        self.suggestions = _nearest(name, choices)
        hint = f"; did you mean {' or '.join(repr(s) for s in self.suggestions)}?" if self.suggestions else ""
        super().__init__(f"unknown {kind} {name!r}{hint}")


class ShapeError(KinematicsError, InputError):
    """An array of the wrong size or with non-finite values was handed to the kinematics."""

    def __init__(self, what: str, expected: str, got: object):
        self.what = what
        self.expected = expected
        self.got = got
        super().__init__(f"{what}: expected {expected}, got {got}")


class QPSolverError(KinematicsError):
    """The QP backend returned no solution (it should not for a box-constrained IK step)."""

    def __init__(self, solver: str, detail: str = ""):
        self.solver = solver
        super().__init__(f"QP solver {solver!r} found no solution{': ' + detail if detail else ''}")


class MotionError(KinematicsError):
    """A Cartesian motion cannot be executed as asked: the reason says where and why.

    ``waypoint`` is the index of the first waypoint that failed (of ``waypoints``),
    ``position_error_m`` / ``rotation_error_rad`` what remained there, and ``positions`` the
    joint positions the IK got to (what held it back is to be found there), when known;
    ``jump`` says a joint would have jumped between two waypoints (reached, but too far apart).
    """

    def __init__(
        self,
        reason: str,
        *,
        waypoint: int | None = None,
        waypoints: int | None = None,
        position_error_m: float | None = None,
        rotation_error_rad: float | None = None,
        positions: "object | None" = None,
        jump: bool = False,
    ):
        self.reason = reason
        self.jump = jump
        self.positions = positions
        self.waypoint = waypoint
        self.waypoints = waypoints
        self.position_error_m = position_error_m
        self.rotation_error_rad = rotation_error_rad
        super().__init__(reason)
