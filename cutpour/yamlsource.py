"""Safe YAML loading that remembers where every key and value came from.

PyYAML composes the document into nodes carrying their marks; we build plain dicts, lists
and scalars from them ourselves, so that:

- no tag can construct a Python object (only the core schema: str, int, float, bool, null,
  mappings, sequences; a timestamp stays the text it was written as);
- aliases are followed but the total number of values is bounded (a "billion laughs"
  document is refused at once instead of being expanded), and a recursive alias is refused;
- duplicate keys are an error, not "the last one wins";
- booleans are YAML 1.2's ``true`` and ``false`` only: ``on``, ``off``, ``yes``, ``no`` stay
  words, so ``on: island`` means what it says;
- every mapping (:class:`YMap`) and sequence (:class:`YSeq`) knows the location of itself,
  of its keys and of its values, for messages that say file:line:column.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from .diagnostics import Diagnostic, InputErrors, Location

__all__ = ["YMap", "YSeq", "load_yaml", "load_yaml_text", "location_of", "MAX_VALUES", "MAX_BYTES"]

#: More values than this (counting every alias expansion) and the file is refused.
MAX_VALUES = 100_000
#: Larger files are refused before parsing.
MAX_BYTES = 2_000_000

_CORE = "tag:yaml.org,2002:"
_SCALAR_TAGS = {_CORE + t for t in ("str", "int", "float", "bool", "null")}


class YMap(dict):
    """A mapping with the location of itself, of each key and of each value."""

    location: Location
    key_locations: dict[Any, Location]
    value_locations: dict[Any, Location]


class YSeq(list):
    """A sequence with the location of itself and of each item."""

    location: Location
    item_locations: list[Location]


def location_of(container: object, key: object = None, *, of_key: bool = False) -> Location | None:
    """Where ``container[key]`` (or the key itself, or the container when key is None) was written."""
    if key is None:
        return getattr(container, "location", None)
    if isinstance(container, YMap):
        table = container.key_locations if of_key else container.value_locations
        return table.get(key, container.location)
    if isinstance(container, YSeq) and isinstance(key, int) and 0 <= key < len(container.item_locations):
        return container.item_locations[key]
    return getattr(container, "location", None)


class _Builder:
    def __init__(self, file: str):
        self.file = file
        self.count = 0
        self.active: set[int] = set()
        self.constructor = yaml.SafeLoader("")  # only for its scalar constructors

    def where(self, node: yaml.Node) -> Location:
        mark = node.start_mark
        return Location(self.file, mark.line + 1, mark.column + 1)

    def fail(self, node: yaml.Node, message: str, **details: Any) -> None:
        raise InputErrors([Diagnostic(self.where(node), message, **details)])

    def build(self, node: yaml.Node) -> Any:
        self.count += 1
        if self.count > MAX_VALUES:
            self.fail(node, f"the document expands to more than {MAX_VALUES} values (through aliases?)")
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node)
        if id(node) in self.active:
            self.fail(node, "a recursive alias: this value contains itself")
        self.active.add(id(node))
        try:
            if isinstance(node, yaml.MappingNode):
                return self.mapping(node)
            return self.sequence(node)
        finally:
            self.active.discard(id(node))

    def scalar(self, node: yaml.ScalarNode) -> Any:
        if node.tag == _CORE + "timestamp":
            return node.value
        if node.tag == _CORE + "bool" and node.value.lower() not in ("true", "false"):
            return node.value  # YAML 1.2: yes/no/on/off are words (`on: island` is a key "on")
        if node.tag not in _SCALAR_TAGS:
            self.fail(node, f"the tag {node.tag!r} is not allowed", expected="plain YAML values")
        return self.constructor.construct_object(node, deep=True)

    def mapping(self, node: yaml.MappingNode) -> YMap:
        if node.tag != _CORE + "map":
            self.fail(node, f"the tag {node.tag!r} is not allowed", expected="a plain mapping")
        result = YMap()
        result.location = self.where(node)
        result.key_locations, result.value_locations = {}, {}
        for key_node, value_node in node.value:
            if key_node.tag == _CORE + "merge":
                self.fail(key_node, "merge keys (<<) are not supported", expected="the keys written out")
            key = self.build(key_node)
            if isinstance(key, (dict, list)):
                self.fail(key_node, "a key must be a plain value", found=type(key).__name__)
            if key in result:
                self.fail(
                    key_node, f"duplicate key {key!r}",
                    found=f"it first at line {result.key_locations[key].line}",
                )
            result[key] = self.build(value_node)
            result.key_locations[key] = self.where(key_node)
            result.value_locations[key] = self.where(value_node)
        return result

    def sequence(self, node: yaml.SequenceNode) -> YSeq:
        if node.tag != _CORE + "seq":
            self.fail(node, f"the tag {node.tag!r} is not allowed", expected="a plain list")
        result = YSeq(self.build(item) for item in node.value)
        result.location = self.where(node)
        result.item_locations = [self.where(item) for item in node.value]
        return result


def load_yaml_text(text: str, file: str = "<string>") -> Any:
    """Parse one YAML document from ``text``; errors are :class:`InputErrors` with locations."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = Location(file, mark.line + 1, mark.column + 1) if mark else Location(file)
        problem = error.problem or error.context or "not valid YAML"
        raise InputErrors([Diagnostic(where, f"not valid YAML: {problem}")]) from None
    except yaml.YAMLError as error:  # e.g. a second document, or a reader error
        raise InputErrors([Diagnostic(Location(file), f"not valid YAML: {error}")]) from None
    if node is None:
        raise InputErrors([Diagnostic(Location(file, 1, 1), "the file is empty", expected="a YAML mapping")])
    return _Builder(file).build(node)


def load_yaml(path: str | Path, display: str | None = None) -> Any:
    """Read and parse a YAML file (UTF-8); ``display`` is the name used in messages."""
    path = Path(path)
    name = display or str(path)
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise InputErrors([Diagnostic(Location(name), f"the file is too large ({size} bytes)",
                                          expected=f"at most {MAX_BYTES} bytes")])
        data = path.read_bytes()
    except OSError as error:
        raise InputErrors([Diagnostic(Location(name), f"cannot read the file: {error.strerror}")]) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        raise InputErrors([Diagnostic(Location(name, line, column), "the file is not UTF-8 text",
                                      found=f"byte 0x{data[error.start]:02x}")]) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    return load_yaml_text(text, name)
