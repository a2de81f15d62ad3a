"""Pydantic models checked against located YAML: every error with file:line:column.

Object, scenario and kitchen files are described by pydantic models (strict: unknown keys
are refused, numbers must be finite). :func:`check_model` validates a loaded YAML document
against one and turns pydantic's errors into :class:`~cutpour.files.diagnostics.Diagnostic`
lines pointing into the file, with a "did you mean" for a mistyped key.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from cutpour.files.diagnostics import Diagnostic, Location, did_you_mean
from cutpour.files.yamlsource import YMap, YSeq, location_of

__all__ = ["Strict", "Name", "check_model", "check_file"]

M = TypeVar("M", bound=BaseModel)

#: The longest name (characters): names become folder and file names (runs/<scenario>/, a
#: slice's body), which a file system cuts at 255 bytes.
NAME_MAX_CHARS = 100
#: A name in a file (a node type, an object, a surface): letters, digits and _, not starting
#: with a digit, the same word the blackboard's keys are.
Name = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", max_length=NAME_MAX_CHARS)]


class Strict(BaseModel):
    """Base of the file models: unknown keys refused, NaN and infinity refused, frozen."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True, populate_by_name=True)


def _locate(document: Any, path: tuple, file: str) -> tuple[Location, Any, Any]:
    """The location of the value at ``path`` (pydantic's ``loc``), its container and last key."""
    node, container, key = document, None, None
    for part in path:
        if isinstance(node, YMap) and part in node:
            container, key, node = node, part, node[part]
        elif isinstance(node, YSeq) and isinstance(part, int) and 0 <= part < len(node):
            container, key, node = node, part, node[part]
        else:
            break  # a union branch name or a missing key: stop at the deepest real node
    where = location_of(container, key) if container is not None else location_of(document)
    return where or Location(file, 1, 1), container, key


def _fields_at(model: type[BaseModel], path: tuple) -> list[str]:
    """Field names (aliases) of the model reached by ``path``, for suggestions."""
    current: Any = model
    annotation: Any = None
    for part in path:
        if isinstance(part, int):
            continue
        fields = getattr(current, "model_fields", None)
        field = next((f for name, f in (fields or {}).items() if (f.alias or name) == part), None)
        if field is None:  # a tagged union's branch (a fault's kind): the member with that tag
            current = _tagged_member(annotation, part)
            if current is None:
                return []
            continue
        annotation = field.annotation
        current = _inner_model(annotation)
    fields = getattr(current, "model_fields", {})
    return [f.alias or name for name, f in fields.items()]


def _tagged_member(annotation: Any, tag: Any) -> Any:
    """The model in ``annotation`` (a union, maybe in a list) whose ``kind`` is ``tag``."""
    from typing import Literal, get_args, get_origin

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        kind = annotation.model_fields.get("kind")
        if kind is not None and get_origin(kind.annotation) is Literal and tag in get_args(kind.annotation):
            return annotation
        return None
    for arg in get_args(annotation):
        found = _tagged_member(arg, tag)
        if found is not None:
            return found
    return None


def _inner_model(annotation: Any) -> Any:
    from typing import get_args

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _inner_model(arg)
        if found is not None:
            return found
    return None


def _describe(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return repr(value)


#: pydantic's errors that say only "this is not of that type": a union's branch that failed
#: with one of these did not fit the value's shape at all.
_SHAPE_ERRORS = {"list_type", "dict_type", "model_type", "model_attributes_type", "float_type", "int_type",
                 "tuple_type", "string_type", "float_parsing", "int_parsing", "bool_type", "bool_parsing",
                 "int_from_float", "none_required", "literal_error", "union_tag_invalid"}
_TYPE_WORDS = {"int", "float", "str", "bool", "list", "dict", "tuple", "none", "any", "set"}


def _is_branch(part: Any) -> bool:
    """Whether a segment of pydantic's ``loc`` names a union's branch (``list[any]``,
    ``function-after[_weights_match(), Weighted]``, ``constrained-float``, ``Weighted``), not a
    key of the file: cutpour's keys are lower-case words."""
    if not isinstance(part, str) or part == "[key]":
        return False
    return bool(re.search(r"[\[\](), -]", part)) or part[:1].isupper() or part in _TYPE_WORDS


def _one_branch(items: list[dict]) -> list[dict]:
    """pydantic's errors with a union's failed branches reduced to the one the value meant: at
    each union, the branch whose errors are not mere type mismatches and reach deepest into
    the value; and branch names dropped from every ``loc``. A mistake in a weighted choice is
    then one line about its weights, not one per form a choice may take."""
    def split(item: dict) -> tuple[tuple, Any, tuple]:
        loc = tuple(item["loc"])
        for i, part in enumerate(loc):
            if _is_branch(part):
                return loc[:i], part, loc[i + 1:]
        return loc, None, ()

    groups: dict[tuple, dict[Any, list[dict]]] = {}
    for item in items:
        prefix, branch, _ = split(item)
        groups.setdefault(prefix, {}).setdefault(branch, []).append(item)
    kept = []
    for prefix, branches in groups.items():
        if None in branches or len(branches) == 1:
            chosen = [i for b in branches.values() for i in b]
        else:
            def fit(branch_items: list[dict]) -> tuple:
                shape_only = all(i["type"] in _SHAPE_ERRORS for i in branch_items)
                depth = max(len(split(i)[2]) for i in branch_items)
                return (not shape_only, depth)

            chosen = max(branches.values(), key=fit)
        for item in chosen:
            kept.append({**item, "loc": tuple(part for part in item["loc"] if not _is_branch(part))})
    return kept


def check_model(model: type[M], document: Any, file: str) -> tuple[M | None, list[Diagnostic]]:
    """Validate ``document`` (from :func:`~cutpour.files.yamlsource.load_yaml`) against ``model``."""
    try:
        return model.model_validate(document), []
    except ValidationError as error:
        diagnostics = []
        seen = set()
        for item in _one_branch(error.errors()):
            path = tuple(item["loc"])
            if item["type"] == "extra_forbidden":
                where, container, key = _locate(document, path, file)
                if isinstance(container, YMap):
                    where = location_of(container, key, of_key=True) or where
                choices = _fields_at(model, path[:-1])
                diagnostics.append(Diagnostic(where, f"unknown key {path[-1]!r}", path=_dotted(path[:-1]),
                                              expected=", ".join(choices) if choices else "",
                                              suggestion=did_you_mean(path[-1], choices)))
                continue
            where, container, last = _locate(document, path, file)
            if path and path[-1] == "[key]":  # a mapping's key that is not one of the keys it may have
                path = path[:-1]
                if isinstance(container, YMap) and last == path[-1]:
                    where = location_of(container, last, of_key=True) or where
            message = item["msg"].replace("Value error, ", "")
            if item["type"] == "union_tag_invalid":  # a fault's kind, say
                context = item.get("ctx", {})
                tags = [t.strip(" '") for t in str(context.get("expected_tags", "")).split(",")]
                diagnostics.append(Diagnostic(where, f"unknown {context.get('discriminator', 'kind').strip(chr(39))} "
                                              f"{context.get('tag')!r}", path=_dotted(path),
                                              expected="one of " + ", ".join(tags),
                                              suggestion=did_you_mean(str(context.get("tag")), tags)))
                continue
            value = item.get("input")
            quiet = item["type"] == "missing" or isinstance(value, (dict, list))  # the message says it
            found = "" if quiet else _describe(value)
            key = (str(where), message)
            if key in seen:  # one line per problem, not one per union branch
                continue
            seen.add(key)
            near = None
            if item["type"] == "literal_error":  # a word that is not one of the words: the nearest one
                near = did_you_mean(value, re.findall(r"'([^']*)'", str(item.get("ctx", {}).get("expected", ""))))
            diagnostics.append(Diagnostic(where, message, path=_dotted(path), found=found, suggestion=near))
        return None, diagnostics


def check_file(model: type[M], path: Any, display: str, data: Any = None) -> tuple[M | None, Any, list[Diagnostic]]:
    """A file read (unless its ``data`` was read already) and checked against ``model``: (the
    model or None, the document, the problems)."""
    from cutpour.files.diagnostics import InputErrors
    from cutpour.files.yamlsource import load_yaml

    if data is None:
        try:
            data = load_yaml(path, display)
        except InputErrors as errors:
            return None, None, errors.diagnostics
    checked, problems = check_model(model, data, display)
    return checked, data, problems


def _dotted(path: tuple) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (("." if text else "") + str(part))
    return text
