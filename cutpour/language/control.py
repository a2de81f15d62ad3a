"""Composites and decorators of the tree language, mapped onto py_trees.

``sequence``, ``fallback`` (alias ``selector``), ``parallel``, ``retry``, ``repeat``,
``inverter``, ``force_success`` and ``force_failure`` are py_trees' own classes, with their
memory semantics written explicitly. py_trees has no equivalent for three of ours, so they
are small classes here: ``timeout`` in *simulated* time (py_trees' Timeout reads the wall
clock), ``for_each`` over a blackboard list, and ``recover`` (try the child; on failure run
the recovery branch, then try the child again).
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Status

from cutpour.language.registry import BlackboardRef, NodeType, Param, Registry

__all__ = ["SimTimeout", "ForEach", "Recover", "CountingRetry", "register_control_nodes"]


class SimTimeout(py_trees.decorators.Decorator):
    """Fail the child once it has run longer than ``duration`` seconds of simulated time."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, duration: float):
        super().__init__(name=name, child=child)
        self.duration = duration
        self.clock: Any = None
        self.started = 0.0

    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if context is None or getattr(context, "clock", None) is None:
            raise RuntimeError(f"{self.name}: a timeout needs the run context's clock (setup(context=...))")
        self.clock = context.clock

    def initialise(self) -> None:
        self.started = self.clock()

    def update(self) -> Status:
        elapsed = self.clock() - self.started
        if self.decorated.status == Status.RUNNING and elapsed > self.duration:
            tip = self.decorated.tip()
            where = f" in {tip.name.rsplit('/', 1)[-1]} ({tip.feedback_message})" if tip is not None else ""
            self.feedback_message = f"timed out after {elapsed:.2f} s (limit {self.duration:g} s){where}"
            return Status.FAILURE
        self.feedback_message = f"{elapsed:.2f} of {self.duration:g} s"
        return self.decorated.status


class ForEach(py_trees.decorators.Decorator):
    """Run the child once per item of a list, the item written to blackboard key ``as_key``;
    fails as soon as the child fails, succeeds after the last item (at once for no items)."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, items: Any, as_key: str, namespace: str):
        super().__init__(name=name, child=child)
        self.items_source = items
        self.item_path = f"{namespace}/{as_key}"
        self.blackboard = self.attach_blackboard_client(name=name)
        self.blackboard.register_key(self.item_path, access=py_trees.common.Access.WRITE)
        if isinstance(items, BlackboardRef):
            self.blackboard.register_key(items.path, access=py_trees.common.Access.READ)
        self.items: list = []
        self.items_valid = True
        self.index = 0

    def blackboard_writes(self) -> list[str]:
        """Each item is written to ``as`` before the child runs."""
        return [self.item_path]

    def initialise(self) -> None:
        self.index = 0
        source = self.items_source
        if isinstance(source, BlackboardRef):
            source = self.blackboard.get(source.path) if self.blackboard.exists(source.path) else None
        self.items = list(source) if isinstance(source, (list, tuple)) else []
        self.items_valid = isinstance(source, (list, tuple))
        if self.items:
            self.blackboard.set(self.item_path, self.items[0])

    def tick(self):  # noqa: ANN201 - py_trees' generator protocol
        if self.status != Status.RUNNING:
            self.initialise()
        if not self.items_valid or not self.items:
            self.status = Status.FAILURE if not self.items_valid else Status.SUCCESS
            self.feedback_message = f"{self.items_source} is not a list" if not self.items_valid else "no items"
            yield self
            return
        yield from super().tick()

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.FAILURE:
            self.feedback_message = f"item {self.index + 1}/{len(self.items)} failed"
            return Status.FAILURE
        if status == Status.SUCCESS:
            self.index += 1
            if self.index >= len(self.items):
                self.feedback_message = f"all {len(self.items)} items done"
                return Status.SUCCESS
            self.blackboard.set(self.item_path, self.items[self.index])
        self.feedback_message = f"item {self.index + 1}/{len(self.items)}"
        return Status.RUNNING


class CountingRetry(py_trees.decorators.Retry):
    """py_trees' Retry that counts, over the whole run, how often it ran its child again
    (``reruns``: what the report's ``retries`` sums)."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, num_failures: int):
        super().__init__(name=name, child=child, num_failures=num_failures)
        self.reruns = 0

    def update(self) -> Status:
        status = super().update()
        if self.decorated.status == Status.FAILURE and status == Status.RUNNING:
            self.reruns += 1
        return status


class Recover(py_trees.composites.Composite):
    """Try ``children[0]``; when it fails, run ``children[1]`` (the recovery) and, if that
    succeeds, try the first again: at most ``attempts`` tries of the first child. Fails when
    the tries run out or the recovery itself fails."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, recovery: py_trees.behaviour.Behaviour,
                 attempts: int):
        super().__init__(name=name, children=[child, recovery])
        self.attempts = attempts
        self.tries = 0
        self.recovering = False
        self.reruns = 0  # over the whole run: how often the child was tried again after a recovery

    def initialise(self) -> None:
        self.tries = 1
        self.recovering = False

    def tick(self):  # noqa: ANN201 - py_trees' generator protocol
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.initialise()
        main, recovery = self.children
        while True:
            current = recovery if self.recovering else main
            self.current_child = current
            for node in current.tick():
                yield node
            if current.status == Status.RUNNING:
                self.status = Status.RUNNING
                self.feedback_message = f"{'recovering' if self.recovering else 'try'} {self.tries}/{self.attempts}"
                yield self
                return
            if current is main:
                if main.status == Status.SUCCESS or self.tries >= self.attempts:
                    self.feedback_message = (
                        f"succeeded on try {self.tries}" if main.status == Status.SUCCESS
                        else f"failed {self.tries} tries"
                    )
                    self.stop(main.status)
                    yield self
                    return
                self.recovering = True
                recovery.stop(Status.INVALID)
            else:
                if recovery.status != Status.SUCCESS:
                    self.feedback_message = f"recovery failed after try {self.tries}"
                    self.stop(Status.FAILURE)
                    yield self
                    return
                self.recovering = False
                self.tries += 1
                self.reruns += 1
                main.stop(Status.INVALID)

    def stop(self, new_status: Status = Status.INVALID) -> None:
        for child in self.children:
            if child.status == Status.RUNNING:
                child.stop(Status.INVALID)
        super().stop(new_status)


_MEMORY = Param("memory", "bool", True, "resume at the running child (true) or restart from the first (false)")


def _composite(cls: type) -> Any:
    def build(name: str, params: dict, children: list, ctx: Any) -> Any:
        return cls(name=name, memory=params.get("memory", True), children=children)

    return build


def _parallel(name: str, params: dict, children: list, ctx: Any) -> Any:
    policy = params.get("policy", "all")
    synchronise = params.get("synchronise", True)
    if policy == "all":
        chosen = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=synchronise)
    else:
        chosen = py_trees.common.ParallelPolicy.SuccessOnOne()
    return py_trees.composites.Parallel(name=name, policy=chosen, children=children)


def _decorator(cls: type, **mapping: str) -> Any:
    def build(name: str, params: dict, children: list, ctx: Any) -> Any:
        extra = {arg: params[key] for arg, key in mapping.items()}
        return cls(name=name, child=children[0], **extra)

    return build


def register_control_nodes(registry: Registry) -> None:
    """Register the composites and decorators."""
    add = registry.register
    add(NodeType("sequence", "composite", _composite(py_trees.composites.Sequence), (_MEMORY,),
                 "Run children in order until one fails (py_trees Sequence).", ("children",)))
    add(NodeType("fallback", "composite", _composite(py_trees.composites.Selector), (_MEMORY,),
                 "Run children in order until one succeeds (py_trees Selector).", ("children",),
                 aliases=("selector",)))
    add(NodeType("parallel", "composite", _parallel, (
        Param("policy", "str", "all", "succeed when all children succeed, or when one does", choices=("all", "one")),
        Param("synchronise", "bool", True, "with policy all: stop ticking children that already succeeded"),
    ), "Tick all children every tick (py_trees Parallel); any failure fails it.", ("children",)))
    add(NodeType("retry", "decorator", _decorator(CountingRetry, num_failures="attempts"), (
        Param("attempts", "int", 3, "tries before giving up", minimum=1, blackboard=False),
    ), "Run the child again after a failure, up to `attempts` tries (py_trees Retry).", ("child",)))
    add(NodeType("repeat", "decorator", _decorator(py_trees.decorators.Repeat, num_success="times"), (
        Param("times", "int", 1, "successes needed (-1: forever; 0 is refused: there would be nothing to do)",
              minimum=-1, blackboard=False, excluded=(0,)),
    ), "Run the child until it has succeeded `times` times; a failure fails (py_trees Repeat).", ("child",)))
    add(NodeType("timeout", "decorator", _decorator(SimTimeout, duration="seconds"), (
        Param("seconds", "float", 10.0, "simulated time the child may run", unit="s", minimum=0.0, blackboard=False),
    ), "Fail the child when it runs longer than `seconds` of simulated time, its thinking included.", ("child",)))
    add(NodeType("inverter", "decorator", _decorator(py_trees.decorators.Inverter), (),
                 "Success becomes failure and failure success (py_trees Inverter).", ("child",)))
    add(NodeType("force_success", "decorator", _decorator(py_trees.decorators.FailureIsSuccess), (),
                 "A failure counts as success; running stays running (py_trees FailureIsSuccess).", ("child",)))
    add(NodeType("force_failure", "decorator", _decorator(py_trees.decorators.SuccessIsFailure), (),
                 "A success counts as failure; running stays running (py_trees SuccessIsFailure).", ("child",)))

    def for_each(name: str, params: dict, children: list, ctx: Any) -> Any:
        return ForEach(name, children[0], params["items"], params["as"], ctx.namespace)

    add(NodeType("for_each", "decorator", for_each, (
        Param("items", "list", doc="the list, usually from the blackboard: \"{slices}\""),
        Param("as", "key", "item", "blackboard key each item is written to", blackboard=False),
    ), "Run the child once per item; the first failure fails it.", ("child",)))

    def recover(name: str, params: dict, children: list, ctx: Any) -> Any:
        return Recover(name, children[0], children[1], params["attempts"])

    add(NodeType("recover", "decorator", recover, (
        Param("attempts", "int", 2, "tries of the child, with the recovery run between them", minimum=1,
              blackboard=False),
    ), "Try the child; on failure run `recovery`, then try the child again.", ("child", "recovery")))
