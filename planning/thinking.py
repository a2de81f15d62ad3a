"""Thinking over ticks: a planner's work done a fixed number of steps per tick.

A leaf that plans starts a :class:`Thinking` of its planner and advances it each tick it is
ticked; while it thinks it is RUNNING, the tree around it ticks on (a monitor, a timeout, a
fault) and the simulated clock runs, as on a robot that stands still while it plans. A tick
holds :data:`STEPS_PER_TICK` steps (``cutpour.kinematics.steps``: an IK iteration kept off
obstacles, a plain IK solve, a configuration checked), shared by every leaf that thinks in it.

The planner runs in a thread of its own, but never beside the tree: the tick waits while the
planner runs, and the planner waits at its next step once the tick's steps are spent, so
exactly one of them runs at any moment and a run is the same on every machine. The planner
needs no rewriting into generators: it takes its steps where the kinematics take them.

What a planner sees is what the robot sensed when it began to think (a
:class:`~cutpour.planning.state.Snapshot`, taken by the leaf): the world goes on while it
thinks, and a plan made from a scene that changed under it halfway would be made from no
scene at all. It cannot act (the snapshot has no actuators), and what a leaf writes on the
blackboard while it thinks is kept until it has thought (:attr:`Thinking.writes`), then
written, so a thinking called off leaves nothing half-done.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from cutpour.kinematics.steps import counting

__all__ = ["STEPS_PER_TICK", "Thinking", "StepBudget", "CalledOff", "ThoughtSoFar"]

#: The steps a tick (1/30 s) holds. A step takes 0.3 to 0.5 ms on the 2-core machines cutpour
#: is tested on (benchmarks/ticks.py measures it over every shipped scenario), so a tick of
#: thinking is about a tick of that machine's time: the robot plans as fast as a computer
#: like it would. One count for every scenario and node, never tuned per case.
STEPS_PER_TICK = 64


class CalledOff(BaseException):
    """Raised in a planner's thread at its next step when its thinking is called off (the
    leaf was halted). A BaseException, so that a planner's ``except Exception`` lets it through
    and the planner unwinds (its ``with`` blocks put back what they changed)."""


@dataclass
class StepBudget:
    """The steps left in the tick now, shared by every leaf that thinks in it: ``clock`` tells
    the tick (the run's simulated time), ``per_tick`` how many a tick holds."""

    clock: Callable[[], float]
    per_tick: int = STEPS_PER_TICK
    _tick: float | None = None
    _left: int = 0

    def left(self) -> int:
        now = self.clock()
        if self._tick != now:
            self._tick, self._left = now, self.per_tick
        return self._left

    def spend(self, steps: int) -> None:
        self.left()
        self._left -= steps


@dataclass
class ThoughtSoFar:
    """What thinking has cost so far: steps, the ticks it kept a leaf waiting (RUNNING, not
    yet done), and wall time (seconds, for report.json only: it differs from machine to
    machine, so it never reaches a decision or the trace)."""

    steps: int = 0
    ticks_waited: int = 0
    wall_s: float = 0.0
    most_in_a_tick: int = 0  # the most steps it took in one tick

    def add(self, other: "ThoughtSoFar") -> None:
        self.steps += other.steps
        self.ticks_waited += other.ticks_waited
        self.wall_s += other.wall_s
        self.most_in_a_tick = max(self.most_in_a_tick, other.most_in_a_tick)


class Thinking:
    """``work()`` run over ticks (see the module). :meth:`advance` runs it until the tick's
    steps are spent or it is done; :meth:`outcome` is its return value (its exception raised
    again, in the tick's thread); :meth:`call_off` stops it at its next step."""

    def __init__(self, work: Callable[[], Any], senses: Any = None, began_s: float = 0.0, here: bool = False):
        self._work = work
        self._here = here  # thought out in the caller's thread, at once (its steps counted)
        self.senses = senses  # what the planner sees: the world as it was when this began
        self.writes: list[tuple[str, Any]] = []  # blackboard writes kept until it has thought
        self.afterwards: list[Callable[[], None]] = []  # what the leaf does once it has thought
        self.cost = ThoughtSoFar()
        self.began_s = self.ended_s = began_s  # the simulated time it began, and last thought in
        self._go = threading.Semaphore(0)
        self._back = threading.Semaphore(0)
        self._thread: threading.Thread | None = None
        self._allowed: int | None = None
        self._done = False
        self._called_off = False
        self._result: Any = None
        self._error: BaseException | None = None

    def in_planner(self) -> bool:
        """Whether the caller is this thinking's planner (its thread)."""
        return self._thread is not None and threading.current_thread() is self._thread

    def advance(self, steps: int | None, now_s: float) -> bool:
        """Think on, in the tick at ``now_s``, for at most ``steps`` steps (None: until done);
        whether it is done."""
        if self._done:
            return True
        self._allowed = steps
        self.ended_s = now_s
        before = self.cost.steps
        started = time.perf_counter()
        if self._here:
            self._allowed = None
            self._run()
        elif self._thread is None:
            self._thread = threading.Thread(target=self._planner, name="cutpour-thinking", daemon=True)
            self._thread.start()
        else:
            self._go.release()
        self._back.acquire()
        if self._done and self._thread is not None:
            self._thread.join()  # it has nothing left to do but end
        self.cost.wall_s += time.perf_counter() - started
        self.cost.ticks_waited += not self._done
        self.cost.most_in_a_tick = max(self.cost.most_in_a_tick, self.cost.steps - before)
        return self._done

    def wait(self, now_s: float) -> None:
        """A tick in which it could not think (the tick's steps were spent by another leaf)."""
        self.ended_s = now_s
        self.cost.ticks_waited += 1

    def span(self) -> list:
        """When it thought, in simulated time, and how many steps: [began s, ended s, steps]."""
        return [round(self.began_s, 6), round(self.ended_s, 6), self.cost.steps]

    def outcome(self) -> Any:
        """What the work returned; what it raised is raised again here."""
        if not self._done:
            raise RuntimeError("the thinking is not done")
        if self._error is not None:
            raise self._error
        return self._result

    def call_off(self) -> None:
        """Stop the planner at its next step and wait until it has unwound; its writes are
        dropped, and what it was to do after. Nothing to do when it is done or never began."""
        self.writes, self.afterwards = [], []
        if self._done or self._thread is None:
            self._done = True
            return
        self._called_off = True
        self._go.release()
        self._back.acquire()
        self._thread.join()

    # -- the planner's thread -----------------------------------------------------------------

    def _step(self) -> None:
        if self._called_off:
            raise CalledOff()
        if self._allowed is not None and self._allowed <= 0:
            self._back.release()  # this tick's steps are spent: the tick goes on
            self._go.acquire()
            if self._called_off:
                raise CalledOff()
        self.cost.steps += 1
        if self._allowed is not None:
            self._allowed -= 1

    def _planner(self) -> None:
        # Ctrl-C and SIGTERM go to the tick's thread, which waits on the planner interruptibly
        # and handles them (cutpour.running.interrupts); taken here, Python would leave them
        # pending until the tick's thread next took the interpreter from another
        signal.pthread_sigmask(signal.SIG_BLOCK, (signal.SIGINT, signal.SIGTERM))
        self._run()

    def _run(self) -> None:
        try:
            with counting(self._step):
                self._result = self._work()
        except CalledOff:
            pass
        except BaseException as error:  # noqa: BLE001 - raised again in the tick's thread
            self._error = error
        finally:
            self._done = True
            self._back.release()
