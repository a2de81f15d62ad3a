"""The leaf side of thinking over ticks (cutpour.planning.thinking): a leaf starts its
planner with :meth:`LeafThinking.think`, advances it each tick with :meth:`LeafThinking.thought`
(None while it thinks: the leaf is RUNNING), and gets its answer when it is done; a leaf
halted meanwhile has its planner called off. Every :class:`~.base.Leaf` is one."""

from __future__ import annotations

from typing import Any, ClassVar

import py_trees

from cutpour.planning.state import Sensed
from cutpour.planning.thinking import StepBudget, Thinking, ThoughtSoFar

__all__ = ["LeafThinking"]


class LeafThinking:
    """What a leaf's thinking needs of it: ``context`` (the run's clock, step budget and the
    record of what each leaf thought), ``name`` and ``feedback_message``."""

    #: Whether this leaf's thinking is done within the tick it begins in, however many steps
    #: it takes, instead of over ticks: a tilt's decisions, which the wrist's feel makes while
    #: a tipped source pours.
    THINKS_WITHIN_A_TICK: ClassVar[bool] = False
    _thinking: Thinking | None = None
    #: When this run of the leaf thought, and how much: [began s, ended s, steps] each time
    #: (its own list, made with the leaf and again as each run of it starts: Leaf)
    thought_spans: list[list]

    def planner_thinking(self) -> Thinking | None:
        """The thinking under way when the caller is its planner (its thread), else None."""
        thinking = self._thinking
        return thinking if thinking is not None and thinking.in_planner() else None

    def think(self, work: Any) -> None:
        """Begin thinking ``work()`` (a planner's question), from the world as it is sensed
        now; :meth:`thought` advances it each tick."""
        self.call_off_thinking()
        context = self.context
        world = context.world if context is not None else None
        now = context.clock() if context is not None else 0.0
        if self.THINKS_WITHIN_A_TICK:  # in this thread, on the world itself: nothing moves on before it is done
            self._thinking = Thinking(work, None, now, here=True)
        else:
            self._thinking = Thinking(work, Sensed.of(world) if world is not None else None, now)
        self._said_thinking = self.feedback_message

    def thought(self) -> Thinking | None:
        """Think on with the steps left in this tick: the thinking once it is done (its
        blackboard writes written, its cost counted; ``.outcome()`` is its answer), else None
        (the leaf is still thinking: RUNNING)."""
        thinking, context = self._thinking, self.context
        if context.steps is None:
            context.steps = StepBudget(context.clock)
        budget = context.steps
        left = budget.left()
        if left <= 0 and not self.THINKS_WITHIN_A_TICK:
            thinking.wait(context.clock())  # the tick's steps are spent by another leaf: on the next one
            return None
        before = thinking.cost.steps
        self.feedback_message = self._said_thinking  # what its planner says, while it runs
        done = thinking.advance(left, context.clock())  # one thought out at once takes what it takes
        self._said_thinking = self.feedback_message
        budget.spend(thinking.cost.steps - before)
        if not done:
            return None
        self._thinking = None
        for key, value in thinking.writes:
            self.write(key, value)
        for action in thinking.afterwards:
            action()
        self._count(thinking)
        return thinking

    def afterwards(self, action: Any) -> None:
        """Do ``action`` (on the world) once the thinking under way is done, whatever its
        answer: at once, when the leaf is not thinking. A planner cannot act while it thinks."""
        thinking = self.planner_thinking()
        if thinking is not None:
            thinking.afterwards.append(action)
        else:
            action()

    def _count(self, thinking: Thinking) -> None:
        """Keep what a thinking cost: for the report (by leaf) and for the trace (its span)."""
        if self.context is not None:
            self.context.thought.setdefault(self.name, ThoughtSoFar()).add(thinking.cost)
        self.thought_spans.append(thinking.span())

    def thinking(self) -> bool:
        """Whether the leaf has a thinking under way."""
        return self._thinking is not None

    def call_off_thinking(self) -> None:
        """Stop a thinking under way (its planner unwinds at its next step), its writes dropped."""
        thinking, self._thinking = self._thinking, None
        if thinking is not None:
            thinking.call_off()
            self._count(thinking)

    def stop(self, new_status: py_trees.common.Status = py_trees.common.Status.INVALID) -> None:
        # halted while it thinks (a monitor failed the task, a timeout ran out): the planner
        # is called off before the leaf's own terminate runs
        if self._thinking is not None and not self._thinking.in_planner():
            self.call_off_thinking()
        super().stop(new_status)

    def shutdown(self) -> None:
        self.call_off_thinking()
        super().shutdown()
