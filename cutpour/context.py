"""What a running tree's behaviours are handed at setup: the clock, and later the world.

Behaviours never reach for globals: ``BehaviourTree.setup(context=...)`` gives each one the
run context, so a tree can be compiled and rendered with no simulator at all, and tests run
trees against a scripted clock.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Callable

    from py_trees.behaviour import Behaviour

    from cutpour.files.knowledge import ObjectKnowledge
    from cutpour.files.scenario import Kitchen
    from cutpour.kinematics import RobotModel
    from cutpour.planning.scene import Guard
    from cutpour.planning.state import Memory, PlanningCache
    from cutpour.planning.thinking import StepBudget, ThoughtSoFar
    from cutpour.robot_interface import RobotInterface

__all__ = ["SimClock", "RunContext", "MotionUnderWay"]


@dataclass
class SimClock:
    """Simulated time in seconds; only the runner advances it (the wall clock never counts)."""

    now: float = 0.0

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds


@dataclass
class MotionUnderWay:
    """The motion the robot is executing, as the leaf that checked it before it ran left it:
    ``guard`` its collision rules (planning/scene.py's Guard), by which each tick's
    clearance is measured (cutpour/running/clearance.py), and ``node`` that leaf's path."""

    guard: "Guard"
    node: str


@dataclass
class RunContext:
    """Everything behaviours may use during a run, each field typed and named for what it is."""

    clock: SimClock = field(default_factory=SimClock)
    world: "RobotInterface | None" = None  # what the robot senses and does, when a scenario runs
    robot: "RobotModel | None" = None  # the planner's own kinematic model: no fault touches it
    knowledge: "dict[str, ObjectKnowledge] | None" = None  # object knowledge by type
    kitchen: "Kitchen | None" = None  # the robot's map of the kitchen it works in
    seed: int = 0  # the run's seed
    on_start: "list[Callable[[Behaviour], None]]" = field(default_factory=list)  # called with each leaf as it starts
    #: what the robot remembers during the run (its grasps, where it took what from), made by
    #: the first leaf that asks
    memory: "Memory | None" = None
    motion: MotionUnderWay | None = None
    #: what planning builds once a run and keeps (cutpour.planning.state.PlanningCache: the
    #: collision scene, the furniture boxes), made by the first leaf that plans
    planning: "PlanningCache | None" = None
    #: the steps of thinking left in the tick now, shared by the leaves that think in it
    #: (cutpour.planning.thinking), made by the first leaf that thinks
    steps: "StepBudget | None" = None
    #: what each leaf's thinking cost, by its path: steps, ticks, wall time (report.json)
    thought: "dict[str, ThoughtSoFar]" = field(default_factory=dict)
