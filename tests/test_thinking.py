"""Thinking over ticks (cutpour.planning.thinking): a planner takes at most STEPS_PER_TICK
steps a tick, the tree ticks on around it, a halted planner stops cleanly, and what it
decides over ticks is what it decides at once. The planners are asked on recorded states
(tests/states), with no simulator."""

from __future__ import annotations

import threading
from types import SimpleNamespace

import py_trees
import pytest
from py_trees.common import Status

from cutpour.context import RunContext
from cutpour.kinematics.steps import step
from cutpour.nodes import Fail, Wait
from cutpour.nodes.motion import ResolverLeaf
from cutpour.planning.failure import NodeFailure
from cutpour.planning.thinking import STEPS_PER_TICK, StepBudget, Thinking
from cutpour.running.runner import tick_tree
from planning_states import _leaf, resolved


def _thinking_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name == "cutpour-thinking"]


def _tree(root: py_trees.behaviour.Behaviour) -> SimpleNamespace:
    return SimpleNamespace(root=root)  # what tick_tree asks of a compiled tree


class Counting(ResolverLeaf):
    """A resolver of ``steps`` steps that writes its answer halfway and says so at the end."""

    NODE_TYPE = "counting"
    OUTPUTS = ("half", "answer")

    def __init__(self, name: str, steps: int):
        super().__init__(name, {})
        self.steps = steps
        self.terminated: list[Status] = []

    def resolve(self) -> None:
        for k in range(self.steps):
            step()
            if k == self.steps // 2:
                self.write("half", k)
        if self.steps < 0:
            raise NodeFailure("no answer")
        self.write("answer", self.steps)
        self.feedback_message = f"{self.steps} steps"

    def terminate(self, new_status: Status) -> None:
        self.terminated.append(new_status)


def test_a_planner_takes_at_most_a_tick_s_steps_each_tick_and_writes_when_it_is_done() -> None:
    steps = 5 * STEPS_PER_TICK + 3
    leaf = Counting("think", steps)
    context = RunContext()
    result = tick_tree(_tree(leaf), context)
    assert result.status == Status.SUCCESS and result.ticks == 6  # five full ticks and three steps
    cost = context.thought[leaf.name]
    assert (cost.steps, cost.most_in_a_tick, cost.ticks_waited) == (steps, STEPS_PER_TICK, 5)
    assert leaf.thought_spans == [[0.0, round(5 / 30, 6), steps]]
    assert leaf.blackboard.get("/answer") == steps and leaf.feedback_message == f"{steps} steps"
    running = [e for e in result.trace if e["node"] == "think" and e["status"] == "RUNNING"]
    assert running[0]["message"] == "thinking"
    assert not _thinking_threads()


def test_leaves_that_think_in_one_tick_share_its_steps() -> None:
    first, second = Counting("first", 40), Counting("second", 40)
    both = py_trees.composites.Parallel("both", py_trees.common.ParallelPolicy.SuccessOnAll(), children=[first, second])
    context = RunContext()
    result = tick_tree(_tree(both), context)
    assert result.status == Status.SUCCESS and result.ticks == 2
    assert context.thought["first"].most_in_a_tick == 40  # the first takes 40 of the tick's 64
    assert context.thought["second"].most_in_a_tick == STEPS_PER_TICK - 40  # the second the rest, then 16 more


def test_a_monitor_that_fails_the_task_halts_the_planner_and_nothing_it_wrote_stays() -> None:
    leaf = Counting("think", 100 * STEPS_PER_TICK)
    monitor = py_trees.composites.Sequence("monitor", memory=True, children=[Wait("wait", {"seconds": 0.1}), Fail("fail", {"reason": "the monitor saw enough"})])
    task = py_trees.composites.Parallel("task", py_trees.common.ParallelPolicy.SuccessOnAll(), children=[leaf, monitor])
    context = RunContext()
    result = tick_tree(_tree(task), context)
    assert result.status == Status.FAILURE and result.ticks == 4  # 0.1 s of waiting, then the monitor fails
    assert leaf.status == Status.INVALID and leaf.terminated == [Status.INVALID]
    assert not leaf.thinking() and not _thinking_threads()  # the planner unwound: no thread waits on
    assert not leaf.blackboard.exists("/half") and not leaf.blackboard.exists("/answer")  # halfway: nothing
    assert context.thought["think"].steps == 4 * STEPS_PER_TICK  # a tick's worth in each, the last before the monitor failed
    stopped = next(e for e in result.trace if e["node"] == "think" and e["status"] == "INVALID")
    assert stopped["message"] == "stopped by task during: thinking" and stopped["thought"][0][2] == 4 * STEPS_PER_TICK


def test_a_failure_found_while_thinking_is_the_leaf_s_and_a_bug_is_raised_in_the_tick() -> None:
    failing = Counting("think", -1)
    result = tick_tree(_tree(failing), RunContext())
    assert result.status == Status.FAILURE and failing.feedback_message == "no answer"

    def broken() -> None:
        step()
        raise ZeroDivisionError("a bug in a planner")

    thinking = Thinking(broken)
    assert thinking.advance(STEPS_PER_TICK, 0.0)
    with pytest.raises(ZeroDivisionError, match="a bug in a planner"):
        thinking.outcome()


def test_a_budget_is_per_tick_of_the_clock() -> None:
    now = [0.0]
    budget = StepBudget(lambda: now[0])
    assert budget.left() == STEPS_PER_TICK
    budget.spend(50)
    assert budget.left() == STEPS_PER_TICK - 50
    now[0] = 1 / 30
    assert budget.left() == STEPS_PER_TICK


def test_a_search_thought_over_ticks_decides_what_it_decides_at_once() -> None:
    """The replan of pour_torso_raised (the source in hand, raising the torso): thought over
    ticks it writes what it writes when asked at once, and never takes more than a tick's
    steps in a tick."""
    at_once = resolved("replanned_with_the_torso_raised")
    leaf, state = _leaf("replanned_with_the_torso_raised")
    context = leaf.context
    result = tick_tree(_tree(leaf), context, max_seconds=120.0)
    assert result.status == Status.SUCCESS
    over_ticks = {key: leaf.blackboard.get(leaf.output_path(key)) for key in leaf.OUTPUTS
                  if leaf.blackboard.exists(leaf.output_path(key))}
    assert over_ticks == at_once
    cost = context.thought[leaf.name]
    assert cost.most_in_a_tick == STEPS_PER_TICK and cost.ticks_waited == result.ticks - 1 > 10
    assert cost.steps > cost.ticks_waited * STEPS_PER_TICK


def test_a_planner_sees_the_world_as_it_was_when_it_began_to_think() -> None:
    """While it thinks, the world moves on (an object pushed); the planner plans from what was
    sensed as it began, and cannot act."""
    leaf, state = _leaf("replanned_with_the_torso_raised")
    seen: list = []

    def look() -> None:
        step()
        seen.append(leaf.world.detect("cup2").translation.copy())
        step()
        seen.append(leaf.world.detect("cup2").translation.copy())
        assert not hasattr(leaf.world, "execute")

    leaf.context.steps = StepBudget(leaf.context.clock, per_tick=1)  # one step a tick
    leaf.think(look)
    assert leaf.thought() is None  # one step, one look, and the tick's steps are spent
    senses = state.senses
    before = senses.objects["cup2"]
    moved = before.pose.copy()
    moved.translation[0] += 0.1
    senses.objects = {**senses.objects, "cup2": type(before)(before.seen, moved)}
    assert leaf.world.detect("cup2").translation[0] == pytest.approx(moved.translation[0])  # the world moved on
    leaf.context.clock.advance(1 / 30)
    assert leaf.thought() is not None
    assert len(seen) == 2 and (seen[0] == seen[1]).all() and seen[0][0] == pytest.approx(before.pose.translation[0])
