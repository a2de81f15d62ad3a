"""The base of every cutpour leaf: declared parameters, blackboard access, the run context.

A leaf is a small py_trees behaviour. It declares its parameters on the class (``PARAMS``),
gets them checked when the tree is compiled, reads ``"{key}"`` values from the blackboard
when it ticks (:meth:`Leaf.value`), writes its outputs into its own subtree's namespace
(:meth:`Leaf.write`), and receives the run context in ``setup``, never in ``__init__``, so
trees render and validate without a simulator.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, ClassVar

import py_trees

from cutpour.language.registry import BlackboardRef, NodeType, Param, check_value

if TYPE_CHECKING:
    from cutpour.context import RunContext
    from cutpour.kinematics import RobotModel
    from cutpour.robot_interface import RobotInterface

from cutpour.planning.state import HeldThing, Memory, PlanningCache, PlanningState, Snapshot
from cutpour.planning.thinking import StepBudget, Thinking, ThoughtSoFar

__all__ = ["BadStatus", "Leaf", "MissingInput", "leaf_type", "Memory", "HeldThing"]


class MissingInput(Exception):
    """A ``"{key}"`` parameter read a blackboard key nobody wrote on the branch the run took,
    or a value that does not fit the parameter (``"soon"`` for a number): the leaf fails."""


class BadStatus(TypeError):
    """A leaf's ``update()`` returned something that is not a py_trees Status (py_trees would
    take it as INVALID, and the run would tick on until its time ran out, saying nothing)."""


def _guarded(method: Callable[..., Any], name: str) -> Callable[..., Any]:
    """``method`` of a leaf, with what goes wrong in it pinned on the leaf: an exception names
    the leaf (the run's error names it, and the plug-in that registered it); a ``sys.exit()``
    in it is a bug of the leaf, not the end of the program; ``update()`` must answer a Status."""

    @functools.wraps(method)
    def call(self, *args: Any, **kwargs: Any) -> Any:
        try:
            result = method(self, *args, **kwargs)
        except SystemExit as leaving:
            error = RuntimeError(f"{name}() called sys.exit({leaving.code!r})")
            error.cutpour_node = self.name  # type: ignore[attr-defined]
            raise error from None
        except Exception as error:
            if not hasattr(error, "cutpour_node"):
                error.cutpour_node = self.name  # type: ignore[attr-defined]
            raise
        if name == "update" and not isinstance(result, py_trees.common.Status):
            error = BadStatus(f"update() returned {result!r} ({type(result).__name__}), not a "
                              "py_trees.common.Status (Status.SUCCESS, FAILURE or RUNNING)")
            error.cutpour_node = self.name  # type: ignore[attr-defined]
            raise error
        return result

    call.cutpour_guarded = True  # type: ignore[attr-defined]
    return call


class Leaf(py_trees.behaviour.Behaviour):
    """Base class of the registered leaves."""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        for name in ("setup", "initialise", "update", "terminate"):
            method = cls.__dict__.get(name)
            if method is not None and not getattr(method, "cutpour_guarded", False):
                setattr(cls, name, _guarded(method, name))
        unknown = sorted(set(cls.OUTPUT_TYPES) - set(cls.OUTPUTS))
        if unknown:
            raise TypeError(f"{cls.__name__}.OUTPUT_TYPES names keys it does not write: {', '.join(unknown)}")
        cls._written = {key: Param(key, kind) for key, kind in cls.OUTPUT_TYPES.items()}  # checks each on write

    NODE_TYPE: ClassVar[str] = ""
    PARAMS: ClassVar[tuple[Param, ...]] = ()
    OUTPUTS: ClassVar[tuple[str, ...]] = ()  # blackboard keys written, in the subtree's namespace
    #: The parameter type (cutpour.registry.TYPE_WORDS) of what each output key holds: a value
    #: written that is not of it is a bug of the leaf, found where it is written; a reader of the
    #: key is matched against it (a node's parameter of that type).
    OUTPUT_TYPES: ClassVar[dict[str, str]] = {}
    _written: ClassVar[dict[str, Param]] = {}
    #: A condition answers a question (is it held? equal?): its "no" that a fallback or a
    #: recovery takes is a choice of branch, not a failure in the report.
    CONDITION: ClassVar[bool] = False
    #: Whether this leaf's thinking is done within the tick it begins in, however many steps
    #: it takes, instead of over ticks: a tilt's decisions, which the wrist's feel makes while
    #: a tipped source pours.
    THINKS_WITHIN_A_TICK: ClassVar[bool] = False
    #: Whether the leaf moves the robot (commands motions named by its path): a fault timed
    #: from such a leaf's start counts from its first motion, not from its thinking.
    MOVES: ClassVar[bool] = False
    _thinking: Thinking | None = None
    #: When this run of the leaf thought, and how much: [began s, ended s, steps] each time
    thought_spans: list[list] = []

    def __init__(self, name: str, params: dict[str, Any], namespace: str = ""):
        super().__init__(name=name)
        self.params = params
        self._declared = {p.name: p for p in self.PARAMS}  # what value() checks a read against
        self.namespace = namespace
        self.context: RunContext | None = None  # handed over at setup, never in __init__
        self.blackboard = self.attach_blackboard_client(name=name)
        for value in params.values():
            if isinstance(value, BlackboardRef):
                self.blackboard.register_key(value.path, access=py_trees.common.Access.READ)
        for key in self.OUTPUTS:
            self.blackboard.register_key(self.output_path(key), access=py_trees.common.Access.WRITE)

    def setup(self, **kwargs: Any) -> None:
        self.context = kwargs.get("context")

    def tick(self):  # noqa: ANN201 - py_trees' generator protocol
        # a leaf that starts is seen by the run's observers (the fault injector watches which
        # actions the robot starts, as a simulator would); the leaf itself learns nothing
        if self.status != py_trees.common.Status.RUNNING:
            self.thought_spans = []  # this run of it's thinking, for the trace
            if self.context is not None:
                for observer in getattr(self.context, "on_start", ()):
                    observer(self)
        try:
            yield from super().tick()
        except MissingInput as missing:  # a key its writer did not write this time (a branch not taken)
            self.feedback_message = str(missing)
            self.stop(py_trees.common.Status.FAILURE)
            yield self
        except Exception as error:  # a bug: the run ends with status error, naming this leaf
            if not hasattr(error, "cutpour_node"):
                error.cutpour_node = self.name  # type: ignore[attr-defined]
            raise

    # -- what a leaf works with (the run context's) ------------------------------------------

    @property
    def world(self) -> RobotInterface:
        """The world as the robot senses and acts on it; to the leaf's planner while it thinks,
        the world as it was sensed when the thinking began (no actuators)."""
        thinking = self._thinking
        if thinking is not None and thinking.in_planner():
            return thinking.senses
        return self.context.world

    @property
    def robot(self) -> RobotModel:
        """The planner's own kinematic model."""
        return self.context.robot

    @property
    def memory(self) -> "Memory":
        """What the robot remembers during the run: where it grasped what, where it took it from."""
        if self.context.memory is None:
            self.context.memory = Memory()
        return self.context.memory

    @property
    def state(self) -> PlanningState:
        """What the robot believes now, as its planners take it: its senses, its memory, its map."""
        context = self.context
        if context.planning is None:
            context.planning = PlanningCache()
        return PlanningState(context.robot, self.world, self.memory, context.kitchen, context.planning)

    # -- thinking over ticks (cutpour.planning.thinking) --------------------------------------

    def think(self, work: Any) -> None:
        """Begin thinking ``work()`` (a planner's question), from the world as it is sensed
        now; :meth:`thought` advances it each tick."""
        self.call_off_thinking()
        context = self.context
        world = context.world if context is not None else None
        now = context.clock() if context is not None else 0.0
        if self.THINKS_WITHIN_A_TICK:  # from the world itself: nothing moves on before it is done
            self._thinking = Thinking(work, world, now, here=True)
        else:
            self._thinking = Thinking(work, Snapshot.sensed(world) if world is not None else None, now)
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
        if self.THINKS_WITHIN_A_TICK:
            left = None
        elif left is not None and left <= 0:
            thinking.wait(context.clock())  # the tick's steps are spent by another leaf: on the next one
            return None
        before = thinking.cost.steps
        self.feedback_message = self._said_thinking  # what its planner says, while it runs
        done = thinking.advance(left, context.clock())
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
        thinking = self._thinking
        if thinking is not None and thinking.in_planner():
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

    def output_path(self, key: str) -> str:
        return f"{self.namespace}/{key}"

    def blackboard_writes(self) -> list[str]:
        """The blackboard paths this leaf writes (its declared ``OUTPUTS``): its contract."""
        return [self.output_path(key) for key in self.OUTPUTS]

    def value(self, name: str) -> Any:
        """Parameter ``name``, read from the blackboard now if it is a ``"{key}"``, and checked
        against its declaration as the compiler checks a written value (type, finite, minimum,
        choices): a value that does not fit is a MissingInput, the leaf's failure."""
        value = self.params[name]
        if isinstance(value, BlackboardRef):
            if not self.blackboard.exists(value.path):
                raise MissingInput(f"{name} reads {value} but nothing has written {value.key!r} yet")
            value = self.blackboard.get(value.path)
            param = self._declared.get(name)
            problem = check_value(param, value) if param is not None else None
            if problem:
                raise MissingInput(f"{name} reads {self.params[name]}: {problem} (expected {param.describe()}, "
                                   f"found {value!r})")
        return value

    def write(self, key: str, value: Any) -> None:
        declared = self._written.get(key)
        problem = check_value(declared, value) if declared is not None else None
        if problem:
            raise TypeError(f"{self.NODE_TYPE} writes {key!r} as {declared.type}, not {value!r} ({problem})")
        thinking = self._thinking
        if thinking is not None and thinking.in_planner():
            thinking.writes.append((key, value))  # written once it has thought
            return
        self.blackboard.set(self.output_path(key), value)


def leaf_type(cls: type[Leaf], doc: str | None = None, origin: str = "cutpour") -> NodeType:
    """The registry entry of a :class:`Leaf` subclass."""

    def build(name: str, params: dict, children: list, build_context: Any) -> Leaf:
        return cls(name, params, build_context.namespace)

    return NodeType(
        name=cls.NODE_TYPE,
        kind="leaf",
        build=build,
        params=cls.PARAMS,
        doc=doc if doc is not None else (cls.__doc__ or "").strip().split("\n\n")[0],
        origin=origin,
        outputs=cls.OUTPUTS,
        output_types=dict(cls.OUTPUT_TYPES),
    )
