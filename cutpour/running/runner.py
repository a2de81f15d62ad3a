"""The tick loop: a compiled tree ticked at a fixed rate in simulated time.

Nothing sleeps and the wall clock never enters: each tick advances the run context's
clock by ``tick_seconds`` (and, with a world, steps the physics by as much), so a run is
reproducible. The scenario runner (:mod:`cutpour.running.scenario_run`) builds on :func:`tick_tree`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import py_trees
from py_trees.common import Status

from cutpour.language.compiler import CompiledTree
from cutpour.context import RunContext

__all__ = ["TickResult", "TraceRecorder", "tick_tree"]


class TraceRecorder(py_trees.visitors.VisitorBase):
    """The trace of a run, in the order things happened: every time a node ends a tick in
    SUCCESS or FAILURE (a leaf that fails on seven ticks in a row is seven events), and every
    other change of status; each event numbered (``seq``).

    As a py_trees visitor it sees each behaviour when it has just been ticked (children before
    their parent, in the order they ran). What a parent stops without ticking it (a fallback's
    running child made INVALID when an earlier one succeeds) is recorded as it is stopped, so
    before the parent's own end, and says who stopped it; anything else that changed is found
    after the tick."""

    def __init__(self, root: py_trees.behaviour.Behaviour, trace: list[dict], clock: Callable[[], float]):
        super().__init__(full=False)
        self.root, self.trace, self.clock = root, trace, clock
        self.last: dict[str, Status] = {b.name: b.status for b in root.iterate()}
        self.tick = 0
        for behaviour in root.iterate():
            behaviour.stop = self._stopping(behaviour, behaviour.stop)

    def _stopping(self, behaviour: py_trees.behaviour.Behaviour, stop: Callable[[Status], None]):
        def recorded_stop(new_status: Status = Status.INVALID) -> None:
            was_running = behaviour.status == Status.RUNNING
            doing = behaviour.feedback_message
            stop(new_status)
            if new_status == Status.INVALID and was_running and self.last.get(behaviour.name) != Status.INVALID:
                parent = behaviour.parent.name.rsplit("/", 1)[-1] if behaviour.parent is not None else "the tree"
                self._record(behaviour, f"stopped by {parent}" + (f" during: {doing}" if doing else ""))

        return recorded_stop

    def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        status = behaviour.status
        if status in (Status.SUCCESS, Status.FAILURE) or self.last.get(behaviour.name) != status:
            self._record(behaviour)

    def after_tick(self) -> None:
        for behaviour in self.root.iterate():
            if self.last.get(behaviour.name) != behaviour.status:
                self._record(behaviour)

    def _record(self, behaviour: py_trees.behaviour.Behaviour, message: str | None = None) -> None:
        self.last[behaviour.name] = behaviour.status
        event = {
            "seq": len(self.trace) + 1, "tick": self.tick, "sim_time_s": round(self.clock(), 6),
            "node": behaviour.name, "status": behaviour.status.name,
            "message": behaviour.feedback_message if message is None else message,
        }
        data = getattr(behaviour, "trace_data", None)
        if data and behaviour.status in (Status.SUCCESS, Status.FAILURE):
            event["data"] = dict(data)  # what a leaf found or was asked, for the report (a pour's asked amount)
        thought = getattr(behaviour, "thought_spans", None)
        if thought and (message is not None or behaviour.status in (Status.SUCCESS, Status.FAILURE)):
            event["thought"] = [list(span) for span in thought]  # when it thought: [began s, ended s, steps]
        self.trace.append(event)


@dataclass
class TickResult:
    """How a run ended, and every status change on the way (the trace)."""

    status: Status
    ticks: int
    sim_time_s: float
    trace: list[dict] = field(default_factory=list)
    stopped: bool = False  # ``stop`` asked the loop to end (Ctrl-C), the root still running


def tick_tree(
    tree: CompiledTree,
    context: RunContext | None = None,
    *,
    tick_seconds: float = 1.0 / 30.0,
    max_seconds: float = 600.0,
    on_tick: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
    trace: list[dict] | None = None,
    step: Callable[[float], None] | None = None,
    stop: Callable[[], bool] | None = None,
) -> TickResult:
    """Tick ``tree`` until its root leaves RUNNING or ``max_seconds`` of simulated time pass.

    The blackboard is cleared first, so runs never leak into one another. ``trace``, when
    given, is the list the status changes are appended to (what a crashed run still reports);
    ``step`` advances the simulation by a tick's seconds (the world's physics); ``stop`` is
    asked after every tick whether to end the run there (a Ctrl-C, cutpour.running.interrupts).
    """
    context = context or RunContext()
    py_trees.blackboard.Blackboard.clear()
    runner = py_trees.trees.BehaviourTree(tree.root)
    runner.setup(context=context)
    trace = [] if trace is None else trace
    recorder = TraceRecorder(tree.root, trace, context.clock)
    runner.visitors.append(recorder)
    ticks = 0
    status = Status.INVALID
    stopped = False
    try:
        while True:
            recorder.tick = ticks + 1
            runner.tick()
            ticks += 1
            recorder.after_tick()
            if on_tick is not None:
                on_tick(runner)
            status = tree.root.status
            if status != Status.RUNNING:
                break
            if stop is not None and stop():
                stopped = True
                break
            if context.clock() + tick_seconds > max_seconds + 1e-9:
                break
            context.clock.advance(tick_seconds)
            if step is not None:
                step(tick_seconds)
    finally:
        runner.shutdown()  # a planner still thinking (the run stopped, or a leaf raised) is called off
    return TickResult(status, ticks, context.clock(), trace, stopped)
