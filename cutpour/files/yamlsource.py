"""Safe YAML loading that remembers where every key and value came from.

PyYAML (with libyaml when it is there) parses the text into events carrying their marks; we
build plain dicts, lists and scalars from the events ourselves, without recursion, so that:

- no tag can construct a Python object (only the core schema: str, int, float, bool, null,
  mappings, sequences; a timestamp stays the text it was written as);
- aliases are followed but the total number of values is bounded (a "billion laughs"
  document is refused at once instead of being expanded), and a recursive alias is refused;
- nesting is bounded (:data:`MAX_DEPTH`): a deeper document is refused with a line saying so,
  never a RecursionError in whatever reads it next;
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

from cutpour.files.diagnostics import Diagnostic, InputErrors, Location

__all__ = ["YMap", "YSeq", "load_yaml", "load_yaml_text", "location_of", "location_at", "MAX_VALUES", "MAX_BYTES", "MAX_DEPTH"]

#: More values than this (counting every alias expansion) and the file is refused.
MAX_VALUES = 100_000
#: Larger files are refused before parsing.
MAX_BYTES = 2_000_000
#: Mappings and lists nested deeper than this are refused (a tree node takes two or three).
MAX_DEPTH = 120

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


_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser: ten times faster


def location_at(document: object, keys: tuple) -> Location | None:
    """Where the value at a path of keys (and list indices) was written: the deepest of them
    that the document has."""
    node, found = document, None
    for key in keys:
        if (isinstance(node, YMap) and key in node) or (isinstance(node, YSeq) and isinstance(key, int)
                                                        and 0 <= key < len(node)):
            found = location_of(node, key)
            node = node[key]
        else:
            break
    return found


class _Open:
    """A mapping or sequence being built: its value, its size so far (values, aliases
    expanded), its anchor, and for a mapping the key waiting for its value."""

    __slots__ = ("value", "size", "anchor", "key", "key_at", "has_key")

    def __init__(self, value: YMap | YSeq, anchor: str | None):
        self.value, self.size, self.anchor = value, 1, anchor
        self.key: Any = None
        self.key_at: Location | None = None
        self.has_key = False


class _Builder:
    """Plain values from a stream of parser events (one document), iteratively."""

    def __init__(self, file: str):
        self.file = file
        self.count = 0
        self.anchors: dict[str, tuple[Any, int]] = {}  # anchor -> (value, its size)
        self.open: list[_Open] = []
        self.constructor = yaml.SafeLoader("")  # only for its scalar resolver and constructors

    def where(self, event: yaml.Event) -> Location:
        mark = event.start_mark
        return Location(self.file, mark.line + 1, mark.column + 1)

    def fail(self, event: yaml.Event, message: str, **details: Any) -> None:
        raise InputErrors([Diagnostic(self.where(event), message, **details)])

    def build(self, events: Any) -> Any:
        result, documents = _NOTHING, 0
        for event in events:
            if isinstance(event, yaml.DocumentStartEvent):
                documents += 1
                if documents > 1:
                    self.fail(event, "a second document in the file", expected="one YAML document")
            elif isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                self.start(event)
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                done = self.open.pop()
                if done.anchor is not None:
                    self.anchors[done.anchor] = (done.value, done.size)
                result = self.add(done.value, done.size, event, done.value.location) if self.open else done.value
            elif isinstance(event, yaml.ScalarEvent):
                value = self.scalar(event)
                self.count += 1
                self.check_count(event)
                if event.anchor is not None:
                    self.anchors[event.anchor] = (value, 1)
                result = self.add(value, 1, event, self.where(event)) if self.open else value
            elif isinstance(event, yaml.AliasEvent):
                if any(o.anchor == event.anchor for o in self.open):
                    self.fail(event, "a recursive alias: this value contains itself")
                if event.anchor not in self.anchors:
                    self.fail(event, f"the alias *{event.anchor} names no anchor before it",
                              expected=f"&{event.anchor} on a value above it")
                value, size = self.anchors[event.anchor]
                self.count += size
                self.check_count(event)
                result = self.add(value, size, event, self.where(event)) if self.open else value
        if result is _NOTHING:
            raise InputErrors([Diagnostic(Location(self.file, 1, 1), "the file is empty", expected="a YAML mapping")])
        return result

    def check_count(self, event: yaml.Event) -> None:
        if self.count > MAX_VALUES:
            self.fail(event, f"the document expands to more than {MAX_VALUES} values (through aliases?)")

    def start(self, event: yaml.CollectionStartEvent) -> None:
        mapping = isinstance(event, yaml.MappingStartEvent)
        expected = _CORE + ("map" if mapping else "seq")
        if event.tag not in (None, "!", expected):
            self.fail(event, f"the tag {event.tag!r} is not allowed", expected="a plain " + ("mapping" if mapping
                                                                                               else "list"))
        if len(self.open) >= MAX_DEPTH:
            self.fail(event, f"the document nests deeper than {MAX_DEPTH} levels",
                      expected=f"at most {MAX_DEPTH} levels of mappings and lists (a tree this deep: split it "
                      "into subtrees)")
        value: YMap | YSeq
        if mapping:
            value = YMap()
            value.key_locations, value.value_locations = {}, {}
        else:
            value = YSeq()
            value.item_locations = []
        value.location = self.where(event)
        self.count += 1
        self.check_count(event)
        self.open.append(_Open(value, event.anchor))

    def add(self, value: Any, size: int, event: yaml.Event, at: Location) -> Any:
        """Put a finished value into the innermost open mapping (as a key or a value) or list."""
        parent = self.open[-1]
        parent.size += size
        container = parent.value
        if isinstance(container, YSeq):
            container.append(value)
            container.item_locations.append(at)
            return container
        if not parent.has_key:
            if isinstance(value, (dict, list)):
                self.fail(event, "a key must be a plain value", found=type(value).__name__)
            if value is _MERGE:
                self.fail(event, "merge keys (<<) are not supported", expected="the keys written out")
            if value in container:
                self.fail(event, f"duplicate key {value!r}",
                          found=f"it first at line {container.key_locations[value].line}")
            parent.key, parent.key_at, parent.has_key = value, at, True
            return container
        container[parent.key] = value
        container.key_locations[parent.key] = parent.key_at
        container.value_locations[parent.key] = at
        parent.has_key = False
        return container

    def scalar(self, event: yaml.ScalarEvent) -> Any:
        tag = event.tag
        if tag in (None, "!"):
            tag = self.constructor.resolve(yaml.ScalarNode, event.value, event.implicit)
        if tag == _CORE + "merge":
            return _MERGE
        if tag == _CORE + "timestamp":
            return event.value
        if tag == _CORE + "bool" and event.value.lower() not in ("true", "false"):
            return event.value  # YAML 1.2: yes/no/on/off are words (`on: island` is a key "on")
        if tag not in _SCALAR_TAGS:
            self.fail(event, f"the tag {tag!r} is not allowed", expected="plain YAML values")
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark, event.style)
        try:
            return self.constructor.construct_object(node, deep=True)
        except (ValueError, IndexError, TypeError, OverflowError):
            # an explicit tag on a value that is not one (`!!int ''`, `!!float abc`)
            kind = tag.rsplit(":", 1)[-1]
            article = "an" if kind[:1] in "aeiou" else "a"
            self.fail(event, f"{event.value!r} is not a valid {kind}", expected=f"{article} {kind} after !!{kind}")


class _Nothing:
    pass


_NOTHING: Any = _Nothing()
_MERGE: Any = _Nothing()


def load_yaml_text(text: str, file: str = "<string>") -> Any:
    """Parse one YAML document from ``text``; errors are :class:`InputErrors` with locations."""
    try:
        return _Builder(file).build(yaml.parse(text, Loader=_LOADER))
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = Location(file, mark.line + 1, mark.column + 1) if mark else Location(file)
        problem = error.problem or error.context or "not valid YAML"
        raise InputErrors([Diagnostic(where, f"not valid YAML: {problem}")]) from None
    except yaml.reader.ReaderError as error:  # a character YAML does not allow (a NUL, a control character)
        before = text[:error.position]
        where = Location(file, before.count("\n") + 1, error.position - (before.rfind("\n") + 1) + 1)
        code = error.character if isinstance(error.character, int) else ord(error.character)
        raise InputErrors([Diagnostic(where, f"not valid YAML: character U+{code:04X} is not allowed "
                                             "(a control character)")]) from None
    except yaml.YAMLError as error:
        raise InputErrors([Diagnostic(Location(file), f"not valid YAML: {error}")]) from None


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
