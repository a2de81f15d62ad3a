"""What a running tree's behaviours are handed at setup: the clock, and later the world.

Behaviours never reach for globals: ``BehaviourTree.setup(context=...)`` gives each one the
run context, so a tree can be compiled and rendered with no simulator at all, and tests run
trees against a scripted clock.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .robot_interface import RobotInterface

__all__ = ["SimClock", "RunContext"]


@dataclass
class SimClock:
    """Simulated time in seconds; only the runner advances it (the wall clock never counts)."""

    now: float = 0.0

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds


@dataclass
class RunContext:
    """Everything behaviours may use during a run."""

    clock: SimClock = field(default_factory=SimClock)
    world: "RobotInterface | None" = None  # what the robot senses and does, when a scenario runs
    robot: Any = None  # cutpour.kinematics.RobotModel: the planner's own, no fault touches it
    knowledge: Any = None  # object knowledge by type
    kitchen: Any = None  # cutpour.scenario.Kitchen: the robot's map of the kitchen it works in
    on_start: list[Any] = field(default_factory=list)  # called with each leaf as it starts
    extras: dict[str, Any] = field(default_factory=dict)
