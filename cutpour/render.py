"""Renderings of a compiled tree: unicode or ascii text, Graphviz dot, Mermaid.

All four are text we write ourselves from the compiled behaviours and their
:class:`~cutpour.compiler.NodeInfo`, so they need nothing beyond pip and are byte-for-byte
stable (the snapshot tests compare them with golden files).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import py_trees

from .compiler import CompiledTree
from .registry import BlackboardRef, Placeholder

__all__ = ["render", "FORMATS", "format_value"]

FORMATS = ("unicode", "ascii", "dot", "mermaid")

_SYMBOLS = {
    "unicode": {"sequence": "[-]", "fallback": "[o]", "parallel": "/_/", "decorator": "-^-", "leaf": "-->",
                "indent": "    ", "subtree": "\u25b8 "},
    "ascii": {"sequence": "[-]", "fallback": "[o]", "parallel": "/_/", "decorator": "-^-", "leaf": "-->",
              "indent": "    ", "subtree": "> "},
}


def format_value(value: Any) -> str:
    """A parameter value as written in YAML (blackboard reads as ``{key}``)."""
    if isinstance(value, (BlackboardRef, Placeholder)):
        return str(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, str):
        return value if value and all(c.isalnum() or c in "_-./" for c in value) else json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {format_value(v)}" for k, v in value.items()) + "}"
    return repr(value)


def _children(behaviour: py_trees.behaviour.Behaviour) -> list:
    return list(getattr(behaviour, "children", []))


def _kind(behaviour: py_trees.behaviour.Behaviour) -> str:
    info = behaviour.cutpour
    if info.type in ("sequence", "fallback", "parallel"):
        return info.type
    if isinstance(behaviour, (py_trees.decorators.Decorator, py_trees.composites.Composite)):
        return "decorator"
    return "leaf"


def _label(behaviour: py_trees.behaviour.Behaviour, with_params: bool) -> str:
    info = behaviour.cutpour
    text = info.label if info.label == info.type else f"{info.label} ({info.type})"
    if with_params and info.params:
        text += "  " + " ".join(f"{k}={format_value(v)}" for k, v in info.params)
    return text


def _text(tree: CompiledTree, style: str, with_params: bool) -> Iterator[str]:
    symbols = _SYMBOLS[style]

    def walk(behaviour: py_trees.behaviour.Behaviour, depth: int) -> Iterator[str]:
        info = behaviour.cutpour
        prefix = symbols["indent"] * depth
        marker = symbols["subtree"] + info.subtree + ": " if info.subtree and depth else ""
        yield f"{prefix}{symbols[_kind(behaviour)]} {marker}{_label(behaviour, with_params)}"
        for child in _children(behaviour):
            yield from walk(child, depth + 1)

    yield f"{tree.name}" + (
        "  (" + ", ".join(f"{k}={format_value(v)}" for k, v in tree.bindings.items()) + ")" if tree.bindings else ""
    )
    yield from walk(tree.root, 0)


def _numbered(tree: CompiledTree) -> list[tuple[str, py_trees.behaviour.Behaviour, str | None]]:
    rows: list = []

    def walk(behaviour: py_trees.behaviour.Behaviour, parent: str | None) -> None:
        ident = f"n{len(rows)}"
        rows.append((ident, behaviour, parent))
        for child in _children(behaviour):
            walk(child, ident)

    walk(tree.root, None)
    return rows


def _dot(tree: CompiledTree, with_params: bool) -> Iterator[str]:
    shapes = {"sequence": "box", "fallback": "octagon", "parallel": "parallelogram", "decorator": "ellipse",
              "leaf": "box"}
    yield f"digraph {json.dumps(tree.name)} {{"
    yield "  node [fontname=\"Helvetica\"];"
    for ident, behaviour, parent in _numbered(tree):
        kind = _kind(behaviour)
        style = ', style="rounded,filled", fillcolor="#eeeeee"' if kind == "leaf" else ""
        yield f"  {ident} [label={json.dumps(_label(behaviour, with_params))}, shape={shapes[kind]}{style}];"
        if parent is not None:
            yield f"  {parent} -> {ident};"
    yield "}"


def _mermaid(tree: CompiledTree, with_params: bool) -> Iterator[str]:
    brackets = {"sequence": ("[", "]"), "fallback": ("{{", "}}"), "parallel": ("[/", "/]"),
                "decorator": ("([", "])"), "leaf": ("[", "]")}
    yield "flowchart TD"
    for ident, behaviour, parent in _numbered(tree):
        left, right = brackets[_kind(behaviour)]
        text = _label(behaviour, with_params).replace('"', "#quot;")
        yield f"  {ident}{left}\"{text}\"{right}"
        if parent is not None:
            yield f"  {parent} --> {ident}"


def render(tree: CompiledTree, fmt: str = "unicode", with_params: bool = True) -> str:
    """The tree as text in ``fmt`` (one of :data:`FORMATS`), ending with a newline."""
    if fmt in ("unicode", "ascii"):
        lines = _text(tree, fmt, with_params)
    elif fmt == "dot":
        lines = _dot(tree, with_params)
    elif fmt == "mermaid":
        lines = _mermaid(tree, with_params)
    else:
        raise ValueError(f"unknown format {fmt!r}; one of {', '.join(FORMATS)}")
    return "\n".join(lines) + "\n"
