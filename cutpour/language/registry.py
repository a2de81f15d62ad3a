"""The node registry: every YAML node type, its declared parameters, and how to build it.

As in BehaviorTree.CPP, each node type declares its ports (:class:`Param`: name, type,
default, required, unit, doc) beside its class; validation, ``bt-run nodes``, the JSON
Schema and the generated docs all come from that one declaration. Registration is
explicit and a duplicate name is an error. Third-party packages add node types through the
``cutpour.nodes`` entry point group: each entry point names a callable that takes the
registry and registers its types.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from cutpour.files.diagnostics import did_you_mean
from cutpour.errors import CutpourError

__all__ = [
    "Param", "NodeType", "Registry", "REQUIRED", "ENTRY_POINT_GROUP", "BlackboardRef", "Placeholder", "check_value",
    "KEY_PATTERN", "TYPE_WORDS", "is_key", "same_value", "amount_problem", "declaration_problems", "RESERVED_TYPES", "RESERVED_KEYS",
]

ENTRY_POINT_GROUP = "cutpour.nodes"


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: The default of a parameter that must be given.
REQUIRED: Any = _Required()

#: What a parameter's ``type`` may be, in words. ``object`` is a string naming an object of
#: the scenario (checked against the scenario's objects when the tree runs in one); ``key``
#: a blackboard key (see :data:`KEY_PATTERN`).
TYPE_WORDS = {"str": "a string", "int": "an integer", "float": "a number", "bool": "true or false",
              "list": "a list", "dict": "a mapping", "any": "a value", "xy": "a point [x, y] (m)",
              "object": "the name of an object of the scenario", "key": "a blackboard key",
              "amount": "a fraction above 0 and at most 1, or {particles: N}",
              "pour_plan": "a pour plan, as resolve_pour writes it (from the blackboard: \"{pour}\")",
              "stand": "a place to stand: {xy: [x, y], yaw_deg: a} (m, deg), or one a resolver wrote",
              "slice_plan": "one slice of a cut's plan: {index, of, at: [x, y, z]} (m), as resolve_cut writes "
                            "them (\"{slice}\" of its slices)"}
_TYPES = tuple(TYPE_WORDS)

#: A blackboard key: a word of letters, digits and _, not starting with a digit. Keys never
#: hold a path: each subtree instance has its own namespace, and a subtree reads its caller's
#: keys only through its ``with`` bindings (``with: {object: "{tool}"}``).
KEY_PATTERN = r"[A-Za-z_][A-Za-z0-9_]*"


_KEY = re.compile(KEY_PATTERN)


def is_key(text: object) -> bool:
    """Whether ``text`` is a blackboard key (:data:`KEY_PATTERN`): also what a node type's or a
    parameter's name must be."""
    return isinstance(text, str) and _KEY.fullmatch(text) is not None


@dataclass(frozen=True)
class BlackboardRef:
    """A ``"{key}"`` value: read from the blackboard at tick time, in ``namespace``."""

    key: str
    namespace: str = ""

    @property
    def path(self) -> str:
        return f"{self.namespace}/{self.key}" if self.namespace else f"/{self.key}"

    def __str__(self) -> str:
        return "{" + self.key + "}"


@dataclass(frozen=True)
class Placeholder:
    """A required tree parameter left unbound, as in ``bt-run render cut``: shown as
    ``$name``, accepted wherever a value goes, never run."""

    name: str

    def __str__(self) -> str:
        return "$" + self.name


@dataclass(frozen=True)
class Param:
    """One declared parameter of a node type."""

    name: str
    type: str = "any"  # one of TYPE_WORDS: str, int, float, bool, list, dict, any, object, key, xy, amount, pour_plan, stand, slice_plan
    default: Any = REQUIRED
    doc: str = ""
    unit: str = ""
    choices: tuple[Any, ...] | None = None
    minimum: float | None = None
    blackboard: bool = True  # may be a "{key}" read at tick time
    affordance: str | None = None  # type object: what the named object must afford ("cut")
    excluded: tuple[Any, ...] = ()  # values refused although in range (repeat's times: 0)

    def __post_init__(self) -> None:
        if self.type not in _TYPES:
            raise CutpourError(f"parameter {self.name!r}: unknown type {self.type!r} (one of {', '.join(_TYPES)})")

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def describe(self) -> str:
        """The expected value, in words ("a number >= 0 (s)")."""
        words = TYPE_WORDS[self.type]
        if self.affordance:
            words += f" that affords {self.affordance}"
        if self.choices:
            words = "one of " + ", ".join(str(c) for c in self.choices)
        if self.minimum is not None:
            words += f" >= {self.minimum:g}"
        if self.excluded:
            words += ", not " + " or ".join(str(v) for v in self.excluded)
        if self.unit:
            words += f" ({self.unit})"
        return words


def check_value(param: Param, value: Any) -> str | None:
    """Why ``value`` does not fit ``param`` (None when it does). Blackboard refs always fit
    where allowed: they are checked when read."""
    if isinstance(value, BlackboardRef):
        return None if param.blackboard else "cannot come from the blackboard"
    if isinstance(value, Placeholder):
        return None
    kind = param.type
    ok = {
        "str": isinstance(value, str),
        "object": isinstance(value, str) and bool(value),
        "key": is_key(value),
        "int": isinstance(value, int) and not isinstance(value, bool),
        "float": isinstance(value, (int, float)) and not isinstance(value, bool),
        "bool": isinstance(value, bool),
        "list": isinstance(value, list),
        "dict": isinstance(value, dict),
        "any": True,
        # a point; null where the parameter's default is null (nowhere given)
        "xy": (value is None and param.default is None) or _is_point(value),
        "amount": amount_problem(value) is None,
        # a resolver's plan: only ever read from the blackboard; null where the default is null
        "pour_plan": (value is None and param.default is None) or _is_pour_plan(value),
        "stand": _is_stand(value),
        "slice_plan": (value is None and param.default is None) or _is_slice_plan(value),
    }[kind]
    if not ok:
        if kind == "amount":
            return amount_problem(value)
        return "not a blackboard key (letters, digits and _, not starting with a digit)" if kind == "key" \
            else "wrong type"
    if kind in ("int", "float") and not math.isfinite(value):
        return "not a finite number"
    if param.minimum is not None and kind in ("int", "float") and value < param.minimum:
        return "too small"
    if param.choices is not None and value not in param.choices:
        return "not one of the choices"
    if any(same_value(value, v) for v in param.excluded):
        return f"{value!r} is not allowed"
    return None


def _finite_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_point(value: Any) -> bool:
    """``[x, y]``: two finite numbers."""
    return isinstance(value, list) and len(value) == 2 and all(map(_finite_number, value))


def _is_stand(value: Any) -> bool:
    """A Stand a resolver wrote, or ``{xy: [x, y], yaw_deg: a}`` (the yaw optional) in a tree."""
    from cutpour.plans import Stand

    if isinstance(value, Stand):
        return True
    return (isinstance(value, dict) and "xy" in value and set(value) <= {"xy", "yaw_deg"}
            and _is_point(value["xy"]) and _finite_number(value.get("yaw_deg", 0.0)))


def _is_slice_plan(value: Any) -> bool:
    """A SlicePlan resolve_cut wrote, or ``{index, of, at: [x, y, z]}`` (``turned``,
    ``over_joints`` optional) in a tree."""
    from cutpour.plans import SlicePlan

    if isinstance(value, SlicePlan):
        return True
    if not (isinstance(value, dict) and {"index", "of", "at"} <= set(value) <= set(SlicePlan.FIELDS)):
        return False
    whole = all(isinstance(value[k], int) and not isinstance(value[k], bool) and value[k] >= 1 for k in ("index", "of"))
    at = value["at"]
    point = isinstance(at, list) and len(at) == 3 and all(map(_finite_number, at))
    turned = value.get("turned") is None or isinstance(value["turned"], bool)
    joints = value.get("over_joints") is None or (isinstance(value["over_joints"], list)
                                                   and all(map(_finite_number, value["over_joints"])))
    return whole and point and turned and joints


def _is_pour_plan(value: Any) -> bool:
    from cutpour.plans import PourPlan

    return isinstance(value, PourPlan)


def amount_problem(value: Any) -> str | None:
    """Why ``value`` is not an amount to pour (None when it is): a fraction of what the source
    holds, above 0 and at most 1, or ``{particles: N}``, N at least 1."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return None if math.isfinite(value) and 0 < value <= 1 else "a fraction must be above 0 and at most 1"
    if isinstance(value, dict):
        count = value.get("particles")
        if set(value) != {"particles"}:
            return "a count of beads is {particles: N}"
        if isinstance(count, int) and not isinstance(count, bool) and count >= 1:
            return None
        return "particles must be a whole number, at least 1"
    return "wrong type"


def same_value(a: Any, b: Any) -> bool:
    """Equality with the type rules of validation: a bool is no number (``True`` is not ``1``),
    an int and a float are numbers alike; lists and mappings item by item."""
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same_value(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_value(a[k], b[k]) for k in a)
    return type(a) is type(b) and a == b


#: How a node type's behaviour is built: (name, parameter values, children, build context).
Builder = Callable[[str, dict, list, Any], Any]


@dataclass(frozen=True)
class NodeType:
    """A YAML node type: ``kind`` is ``composite`` (takes ``children``), ``decorator``
    (takes ``child``, and ``recovery`` for the recovery form) or ``leaf``."""

    name: str
    kind: str
    build: Builder
    params: tuple[Param, ...] = ()
    doc: str = ""
    child_keys: tuple[str, ...] = ()
    aliases: tuple[str, ...] = ()
    origin: str = "cutpour"
    outputs: tuple[str, ...] = ()  # blackboard keys it writes (documentation)
    output_types: dict[str, str] = field(default_factory=dict)  # the type of what each holds

    def param(self, name: str) -> Param | None:
        for p in self.params:
            if p.name == name:
                return p
        return None

    @property
    def keys(self) -> tuple[str, ...]:
        """Every key its YAML mapping may hold."""
        return tuple(p.name for p in self.params) + self.child_keys + ("name",)


#: Words a tree file gives a meaning of its own: no node type or parameter may take them.
RESERVED_TYPES = ("subtree",)
RESERVED_KEYS = ("name", "children", "child", "recovery")


def declaration_problems(node_type: NodeType) -> list[str]:
    """Why a node type's declaration cannot work in a tree file (empty when it can): its name
    and aliases are words and not reserved, its parameters are words, once each, not the
    reserved keys, and each default fits its own declaration."""
    problems = []
    for name in (node_type.name, *node_type.aliases):
        if not is_key(name):
            problems.append(f"the name {name!r} is not a word (letters, digits and _)")
        elif name in RESERVED_TYPES:
            problems.append(f"{name!r} is reserved for the tree language")
    seen = set()
    for param in node_type.params:
        if not is_key(param.name):
            problems.append(f"the parameter name {param.name!r} is not a word")
        elif param.name in RESERVED_KEYS or param.name in node_type.child_keys:
            problems.append(f"the parameter name {param.name!r} is reserved ({', '.join(RESERVED_KEYS)})")
        elif param.name in seen:
            problems.append(f"the parameter {param.name!r} is declared twice")
        seen.add(param.name)
        if not param.required and param.default is not None:
            wrong = check_value(param, param.default)
            if wrong:
                problems.append(f"the default of {param.name!r} ({param.default!r}) breaks its own declaration: "
                                f"{wrong} (expected {param.describe()})")
    for key in node_type.child_keys:
        if key not in ("children", "child", "recovery"):
            problems.append(f"child key {key!r} is none of children, child, recovery")
    return problems


@dataclass
class Registry:
    """Node types by name (aliases included)."""

    types: dict[str, NodeType] = field(default_factory=dict)
    _canonical: dict[str, str] = field(default_factory=dict)
    registering: str | None = None  # the plug-in whose register() runs now (its distribution)
    plugin_failures: list[str] = field(default_factory=list)  # why each plug-in that failed did

    def register(self, node_type: NodeType) -> NodeType:
        """Add a node type; refused (CutpourError naming where it comes from) when its name is
        taken or reserved, or its declaration cannot work (see :func:`declaration_problems`)."""
        if self.registering is not None:  # a plug-in's types are known by its distribution
            node_type = replace(node_type, origin=self.registering)
        problems = declaration_problems(node_type)
        if problems:
            raise CutpourError(f"node type {node_type.name!r} of {node_type.origin}: " + "; ".join(problems))
        for name in (node_type.name, *node_type.aliases):
            if name in self._canonical:
                existing = self.types[self._canonical[name]]
                raise CutpourError(
                    f"node type {name!r} of {node_type.origin} is already registered by {existing.origin}"
                )
        self.types[node_type.name] = node_type
        for name in (node_type.name, *node_type.aliases):
            self._canonical[name] = node_type.name
        return node_type

    def get(self, name: str) -> NodeType | None:
        canonical = self._canonical.get(name)
        return self.types[canonical] if canonical else None

    def suggest(self, name: str) -> str | None:
        return did_you_mean(name, self._canonical)

    def names(self) -> list[str]:
        return sorted(self.types)

    def __iter__(self) -> Iterable[NodeType]:  # type: ignore[override]
        return iter(self.types[n] for n in self.names())

    def load_entry_points(self, group: str = ENTRY_POINT_GROUP) -> list[str]:
        """Run every ``group`` entry point's register function; returns the names of those
        that loaded. One that fails to import, raises, or registers what cannot work adds
        nothing (what it had registered is taken back) and is noted in ``plugin_failures``:
        the others, and cutpour's own node types, go on working."""
        from importlib.metadata import entry_points

        loaded = []
        for entry in sorted(entry_points(group=group), key=lambda e: e.name):
            dist = getattr(entry, "dist", None)
            origin = f"plug-in {entry.name!r} of {dist.name} {dist.version}" if dist is not None \
                else f"plug-in {entry.name!r}"
            before = (dict(self.types), dict(self._canonical))
            self.registering = origin
            try:
                entry.load()(self)
            except Exception as error:  # noqa: BLE001 - a broken plug-in must not break the rest
                self.types, self._canonical = before
                self.plugin_failures.append(f"{origin} failed to load: {type(error).__name__}: {error}")
                continue
            finally:
                self.registering = None
            loaded.append(entry.name)
        return loaded


def params_of(values: Mapping[str, Any], node_type: NodeType) -> dict[str, Any]:
    """``values`` with the declared defaults filled in, in the declared order."""
    return {p.name: values.get(p.name, p.default) for p in node_type.params if p.name in values or not p.required}
