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

from cutpour.planning.state import HeldThing, Memory, PlanningCache, PlanningState

from .thinking import LeafThinking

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


class Leaf(LeafThinking, py_trees.behaviour.Behaviour):
    """Base class of the registered leaves (their thinking over ticks: :class:`LeafThinking`)."""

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
    #: Whether the leaf moves the robot (commands motions named by its path): a fault timed
    #: from such a leaf's start counts from its first motion, not from its thinking.
    MOVES: ClassVar[bool] = False

    def __init__(self, name: str, params: dict[str, Any], namespace: str = ""):
        super().__init__(name=name)
        self.params = params
        self._declared = {p.name: p for p in self.PARAMS}  # what value() checks a read against
        self.namespace = namespace
        self.context: RunContext | None = None  # handed over at setup, never in __init__
        self.thought_spans = []  # a leaf may think before it is ever ticked (a recorded state's)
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
        thinking = self.planner_thinking()
        return thinking.senses if thinking is not None else self.context.world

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
        thinking = self.planner_thinking()
        if thinking is not None:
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
