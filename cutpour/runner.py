"""The tick loop: a compiled tree ticked at a fixed rate in simulated time.

Nothing sleeps and the wall clock never enters: each tick advances the run context's
clock by ``tick_seconds`` (and, with a world, steps the physics by as much), so a run is
reproducible. The scenario runner (:mod:`cutpour.run`) builds on :func:`tick_tree`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import py_trees
from py_trees.common import Status

from .compiler import CompiledTree
from .context import RunContext

__all__ = ["TickResult", "tick_tree"]


@dataclass
class TickResult:
    """How a run ended, and every status change on the way (the trace)."""

    status: Status
    ticks: int
    sim_time_s: float
    trace: list[dict] = field(default_factory=list)


def tick_tree(
    tree: CompiledTree,
    context: RunContext | None = None,
    *,
    tick_seconds: float = 1.0 / 30.0,
    max_seconds: float = 600.0,
    on_tick: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
    trace: list[dict] | None = None,
    step: Callable[[float], None] | None = None,
) -> TickResult:
    """Tick ``tree`` until its root leaves RUNNING or ``max_seconds`` of simulated time pass.

    The blackboard is cleared first, so runs never leak into one another. ``trace``, when
    given, is the list the status changes are appended to (what a crashed run still reports);
    ``step`` advances the simulation by a tick's seconds (the world's physics).
    """
    context = context or RunContext()
    py_trees.blackboard.Blackboard.clear()
    runner = py_trees.trees.BehaviourTree(tree.root)
    runner.setup(context=context)
    last: dict[str, Status] = {}
    trace = [] if trace is None else trace
    ticks = 0
    status = Status.INVALID
    while True:
        runner.tick()
        ticks += 1
        for behaviour in tree.root.iterate():
            if last.get(behaviour.name) != behaviour.status:
                last[behaviour.name] = behaviour.status
                trace.append({
                    "tick": ticks, "sim_time_s": round(context.clock(), 6), "node": behaviour.name,
                    "status": behaviour.status.name, "message": behaviour.feedback_message,
                })
        if on_tick is not None:
            on_tick(runner)
        status = tree.root.status
        if status != Status.RUNNING:
            break
        if context.clock() + tick_seconds > max_seconds + 1e-9:
            break
        context.clock.advance(tick_seconds)
        if step is not None:
            step(tick_seconds)
    runner.shutdown()
    return TickResult(status, ticks, context.clock(), trace)
