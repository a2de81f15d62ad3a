"""The plans the resolvers write on the blackboard for the leaves that carry them out, as
typed data: a reader names a field, and a field is declared once, with its unit.

A plan is made by one leaf (``resolve_pour`` writes ``pour``) and read by the others of its
tree (``pick_up``, ``approach``, ``tilt``, ``tilt_back``, ``check_pour``); a parameter of type
``pour_plan`` takes nothing else, and only from the blackboard. Where to stand (``Stand``) is
written by every resolver that drives (``stand``, ``knife_stand``, ``source_stand``, ...) and
read by ``move_base``, whose ``pose`` also takes one written in a tree as ``{xy, yaw_deg}``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Amount", "BeadCounts", "PourPlan", "SlicePlan", "Stand"]


@dataclass(frozen=True)
class BeadCounts:
    """How many beads a camera saw in the source and in the target when the pour was planned:
    what check_pour measures the pour against."""

    source: int
    target: int


@dataclass(frozen=True)
class PourPlan:
    """How resolve_pour found a pour can be done: from which side of the target, tipped how
    far, and the configurations it rehearsed on the way (the leaves start their searches there).
    Directions are unit vectors in the world; angles are in degrees; joints in the planner's
    model's order, radians (the torso in metres)."""

    source: str
    target: str
    side: str  # the side of the target poured from: front, back, left or right
    direction: list[float]  # from the source's lip towards the target, level
    take_direction: list[float]  # where the grasp points as the source is taken (before the base turns)
    angle_deg: float  # the tilt at which the contents begin to flow
    max_angle_deg: float  # as far as the source may be tipped to empty it
    above_joints: list[float]  # the arm over the tilt-approach, as rehearsed: from there the pour exists
    turn_deg: float  # the source turned about the vertical in the hand to point its grasp (0: as it is)
    take_joints: list[float] | None  # the arm over the source's way in (None: the source was held)
    beads: BeadCounts


@dataclass(frozen=True)
class Stand:
    """Where the robot's base is to stand: its centre on the floor (m, world; a list, as a tree
    writes it) and which way it faces (degrees about the vertical, 0 along the world's x)."""

    xy: list[float]
    yaw_deg: float

    def __repr__(self) -> str:
        # shown as the mapping it stands for, as a tree writes one (a check's message, say)
        return repr({"xy": self.xy, "yaw_deg": self.yaw_deg})

    @classmethod
    def of(cls, x: float, y: float, yaw_rad: float) -> "Stand":
        """A base pose in the resolution a plan keeps: 0.1 mm and a thousandth of a degree."""
        return cls([round(float(x), 4), round(float(y), 4)], round(math.degrees(yaw_rad), 3))


@dataclass(frozen=True)
class Amount:
    """What a pour asks for, as a tree writes it (a parameter of type ``amount``): a
    ``fraction`` of what the source holds (1: all that will come out), or a number of beads
    (``particles``). Decoded here once, for the tilt that pours it, the check that measures it
    and the report."""

    fraction: float | None = None
    particles: int | None = None

    @classmethod
    def of(cls, value: float | dict) -> "Amount":
        """The amount a tree wrote (checked already: ``cutpour.registry.amount_problem``)."""
        if isinstance(value, Amount):
            return value
        if isinstance(value, dict):
            return cls(particles=int(value["particles"]))
        return cls(fraction=float(value))

    @property
    def all(self) -> bool:
        """Whether it asks for all that will come out."""
        return self.particles is None and self.fraction >= 1.0

    def beads_of(self, held: float) -> float:
        """How many beads it asks for of a source that holds ``held`` (no more than that)."""
        return min(held, self.particles) if self.particles is not None else self.fraction * held

    def fraction_of(self, held: int) -> float:
        """What it asks for as a fraction of ``held`` beads (at most 1)."""
        return min(1.0, self.particles / held) if self.particles is not None else self.fraction


@dataclass(frozen=True)
class SlicePlan:
    """One slice of a cut's plan, as resolve_cut writes them (``slices``, one per slice) and
    approach, slice_down and slice_up read one (``slice``): the ``index``-th of ``of`` slices,
    the cut point ``at`` (world x, y, z; m), whether the knife is ``turned`` half a turn from
    the food's axes for its handle to point at the robot (None: not said, the natural way
    round), and the knife arm's joints (rad) the straight cut down over it was found from (the
    first and the last slice; None for the others). A tree may write one as a mapping."""

    index: int
    of: int
    at: list[float]
    turned: bool | None = None
    over_joints: list[float] | None = None

    FIELDS = ("index", "of", "at", "turned", "over_joints")

    def __repr__(self) -> str:
        # shown as the mapping a tree writes for one (a check's message, say)
        return repr({k: getattr(self, k) for k in self.FIELDS if getattr(self, k) is not None})

    @classmethod
    def read(cls, value: "SlicePlan | dict") -> "SlicePlan":
        """A slice plan from what a parameter of type ``slice_plan`` holds (checked already)."""
        return value if isinstance(value, SlicePlan) else cls(**value)
