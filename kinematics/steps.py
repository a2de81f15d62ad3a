"""The unit in which planning is counted: a step.

A step is one piece of a planner's work of about the same cost wherever it is asked: one
iteration of an IK solve kept off obstacles (its distance query and its QP), one plain IK
solve, or one configuration checked for collisions (a point of a path, a sample of the
sampling planner). Each costs about 0.1 to 0.5 ms on the machines cutpour is tested on.

The kinematics only announce their steps (:func:`step`); whoever runs a planner decides what
a step costs it. ``cutpour.planning.thinking`` counts them in the thread a planner runs in
and hands the tick back when a tick's steps are spent, so :func:`step` is called where no
shared scratch data is half-written: before a solve or an iteration computes its forward
kinematics and Jacobians, before a check computes its configuration's. Outside a counted
thread a step costs nothing and does nothing (the run's own measuring, tests, benchmarks).
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

__all__ = ["step", "steps_for", "counting"]

_here = threading.local()


def step() -> None:
    """One step of planning is about to be taken (see the module)."""
    meter = getattr(_here, "meter", None)
    if meter is not None:
        meter()


def steps_for(pieces: int, per_step: int) -> None:
    """The steps of a piece of work made of ``pieces`` equal parts of which ``per_step`` cost
    a step (one at least), each announced as :func:`step` announces one."""
    for _ in range(max(1, pieces // per_step)):
        step()


@contextmanager
def counting(meter: Callable[[], None]) -> Iterator[None]:
    """Call ``meter`` before each step this thread takes, until the block ends; ``meter`` may
    block (the thread waits for its next tick) or raise (the thinking was called off)."""
    before = getattr(_here, "meter", None)
    _here.meter = meter
    try:
        yield
    finally:
        _here.meter = before
