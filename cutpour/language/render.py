"""Renderings of a compiled tree: unicode or ascii text, Graphviz dot, Mermaid.

All four are text we write ourselves from the compiled behaviours and their
:class:`~cutpour.language.compiler.NodeInfo`, so they need nothing beyond pip and are byte-for-byte
stable (the snapshot tests compare them with golden files).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from typing import Any

import py_trees

from cutpour.language.compiler import CompiledTree
from cutpour.language.registry import BlackboardRef, Placeholder

__all__ = ["render", "outline", "FORMATS", "format_value"]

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

    yield _header(tree)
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


def _header(tree: CompiledTree) -> str:
    """The tree's name and its bound parameters, as the text renderings' first line says them."""
    bound = ", ".join(f"{k}={format_value(v)}" for k, v in tree.bindings.items())
    return tree.name + (f"  ({bound})" if bound else "")


def _grouped(tree: CompiledTree) -> Iterator[tuple[str, Any]]:
    """The numbered nodes in tree order, with ("open", subtree) and ("close", None) around each
    expanded subtree's nodes: where a dot cluster or a Mermaid subgraph begins and ends."""
    rows = _numbered(tree)
    ident_of = {id(b): ident for ident, b, _ in rows}

    def walk(behaviour: py_trees.behaviour.Behaviour, depth: int) -> Iterator[tuple[str, Any]]:
        info = behaviour.cutpour
        boxed = bool(info.subtree) and depth > 0
        if boxed:
            yield "open", (ident_of[id(behaviour)], info.subtree)
        yield "node", (ident_of[id(behaviour)], behaviour)
        for child in _children(behaviour):
            yield from walk(child, depth + 1)
        if boxed:
            yield "close", None

    yield from walk(tree.root, 0)


def _nested(tree: CompiledTree, opening: Callable[[str, str], list[str]], closing: str,
            node: Callable[[str, Any], str]) -> Iterator[str]:
    """The nodes' lines, each subtree's inside the lines ``opening`` gives it and ``closing``,
    indented by how deep they are."""
    depth = 1
    for what, item in _grouped(tree):
        pad = "  " * depth
        if what == "open":
            yield from (pad + line for line in opening(*item))
            depth += 1
        elif what == "close":
            depth -= 1
            yield "  " * depth + closing
        else:
            yield pad + node(*item)


def _dot(tree: CompiledTree, with_params: bool) -> Iterator[str]:
    shapes = {"sequence": "box", "fallback": "octagon", "parallel": "parallelogram", "decorator": "ellipse",
              "leaf": "box"}

    def node(ident: str, behaviour: Any) -> str:
        kind = _kind(behaviour)
        style = ', style="rounded,filled", fillcolor="#eeeeee"' if kind == "leaf" else ""
        return f"{ident} [label={json.dumps(_label(behaviour, with_params))}, shape={shapes[kind]}{style}];"

    yield f"digraph {json.dumps(tree.name)} {{"
    yield f"  label={json.dumps(_header(tree))}; labelloc=t;"
    yield "  node [fontname=\"Helvetica\"];"
    yield from _nested(tree, lambda ident, name: [f"subgraph cluster_{ident} {{",
                                                  f"  label={json.dumps('subtree ' + name)}; style=dashed;"],
                       "}", node)
    for ident, _, parent in _numbered(tree):
        if parent is not None:
            yield f"  {parent} -> {ident};"
    yield "}"


def _mermaid(tree: CompiledTree, with_params: bool) -> Iterator[str]:
    brackets = {"sequence": ("[", "]"), "fallback": ("{{", "}}"), "parallel": ("[/", "/]"),
                "decorator": ("([", "])"), "leaf": ("[", "]")}

    def node(ident: str, behaviour: Any) -> str:
        left, right = brackets[_kind(behaviour)]
        return f"{ident}{left}\"{_label(behaviour, with_params).replace(chr(34), '#quot;')}\"{right}"

    yield "---"
    yield f"title: {json.dumps(_header(tree))}"
    yield "---"
    yield "flowchart TD"
    yield from _nested(tree, lambda ident, name: [f"subgraph s{ident}[\"subtree {name}\"]"], "end", node)
    for ident, _, parent in _numbered(tree):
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


def outline(tree: CompiledTree) -> dict:
    """The tree as nested data (what a run writes to tree.json and its page draws): each node's
    name in the trace, label, type, kind, parameters as written, source location, and children."""

    def walk(behaviour: py_trees.behaviour.Behaviour, depth: int) -> dict:
        info = behaviour.cutpour
        return {
            "node": behaviour.name, "label": info.label, "type": info.type, "kind": _kind(behaviour),
            "condition": bool(getattr(behaviour, "CONDITION", False)),
            "subtree": info.subtree if depth else "",
            "params": {k: format_value(v) for k, v in info.params},
            "location": f"{info.location.file}:{info.location.line}" if info.location else "",
            "children": [walk(child, depth + 1) for child in _children(behaviour)],
        }

    return {"name": tree.name, "header": _header(tree), "root": walk(tree.root, 0)}
