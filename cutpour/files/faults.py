"""Injected failures (a scenario's ``faults:``): what goes wrong, to what, and when.

A fault only changes the world (or what detection answers); the nodes have to find out from
the world, the way a robot would. These are the models and their checks; the injector that
carries them out lives with the world (``cutpour.world.injector``).

Timing: ``at: {node: slice_down, start: 3, after_s: 0.4}`` strikes 0.4 s after the third
start of a ``slice_down`` leaf; ``at: {time_s: 12.0}`` at that simulated time; no ``at``
means from the start of the run.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from cutpour.files.modelcheck import Name, Strict

__all__ = ["Strike", "Slip", "Tough", "Unreachable", "Moved", "Noise", "Missing", "Fault", "FAULT_KINDS"]

NonNegative = Annotated[float, Field(ge=0)]


class Strike(Strict):
    """When a fault strikes: ``after_s`` after the ``start``-th start of a ``node`` type, or at
    the simulated time ``time_s``."""

    node: Name | None = None
    start: Annotated[int, Field(ge=1)] = 1
    after_s: NonNegative = 0.0
    time_s: NonNegative | None = None

    @model_validator(mode="after")
    def _one_clock(self) -> "Strike":
        if (self.node is None) == (self.time_s is None):
            raise ValueError("give either `node` (with `start` and `after_s`) or `time_s`")
        return self


class Slip(Strict):
    """A held tool or object drops out of the gripper (at ``at``, or the first moment after it
    that it is held)."""

    kind: Literal["slip"]
    object: Name
    at: Strike


class Tough(Strict):
    """A food resists: a plain slice-down stops ``short_mm`` above the board, ``resists``
    times; a sawing one gets through. Armed at ``at`` (default: from the start)."""

    kind: Literal["tough"]
    object: Name
    resists: Annotated[int, Field(ge=1)] = 1
    short_mm: Annotated[float, Field(gt=4, le=100)] = 15.0
    at: Strike | None = None


class Unreachable(Strict):
    """An arm does not follow its commands (its joints stay where they are, whatever is
    commanded; the planner is not told, it finds out from the joint states): for the
    whole run, or from ``at`` while the node that started then runs (``lasts: node``)."""

    kind: Literal["unreachable"]
    arm: Literal["left", "right"]
    at: Strike | None = None
    lasts: Literal["node", "run"] = "run"

    @model_validator(mode="after")
    def _node_needs_at(self) -> "Unreachable":
        if self.lasts == "node" and (self.at is None or self.at.node is None):
            raise ValueError("`lasts: node` needs `at: {node: ..., start: ...}`")
        return self


class Moved(Strict):
    """An object is displaced by ``offset`` (m, world x, y, z) at ``at`` (while the robot
    approaches it, say)."""

    kind: Literal["moved"]
    object: Name
    offset: tuple[float, float, float]
    at: Strike


class Noise(Strict):
    """Detection answers with Gaussian noise on the position (``sigma_m``) and the yaw
    (``sigma_deg``), for ``objects`` (default: all), and the wrist force sensors with noise
    on what they read (``force_n``, about a bead's weight by default), from ``at`` (default:
    the start)."""

    kind: Literal["noise"]
    sigma_m: NonNegative = 0.005
    sigma_deg: NonNegative = 1.0
    force_n: NonNegative = 0.02
    objects: list[Name] = []
    at: Strike | None = None


class Missing(Strict):
    """An object the scenario lists is not in the scene at all."""

    kind: Literal["missing"]
    object: Name


Fault = Annotated[Union[Slip, Tough, Unreachable, Moved, Noise, Missing], Field(discriminator="kind")]
FAULT_KINDS = ("slip", "tough", "unreachable", "moved", "noise", "missing")
