"""Blackboard contracts, checked before the first tick: every ``"{key}"`` a node reads is
written by a node before it.

As BehaviorTree.CPP's ports do, each node says what it reads and writes. Reads are its
parameters that are ``"{key}"`` values (found in the compiled node's parameters, whatever its
type, plug-ins included); writes are what a behaviour lists in ``blackboard_writes()`` (a
leaf's declared ``OUTPUTS`` in its subtree's namespace, ``for_each``'s ``as``, ``set``'s
``key``). "Before" is the order in which the tree is written (depth first): a node can only
read what a node above it, or an ancestor, may have written. Keys are paths: a subtree's own
keys live in its namespace (``/cut/pick_up``), and what it reads of its caller's comes in
through ``with`` as a read in the caller's namespace.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from cutpour.files.diagnostics import Diagnostics, did_you_mean
from cutpour.language.registry import BlackboardRef

__all__ = ["reads_of", "writes_of", "check_blackboard"]


def _refs(value: Any) -> Iterator[BlackboardRef]:
    if isinstance(value, BlackboardRef):
        yield value
    elif isinstance(value, (list, tuple)):
        for item in value:
            yield from _refs(item)
    elif isinstance(value, dict):
        for item in value.values():
            yield from _refs(item)


def reads_of(behaviour: Any) -> list[tuple[str, BlackboardRef]]:
    """(parameter, blackboard read) for every ``"{key}"`` among a compiled node's parameters."""
    info = getattr(behaviour, "cutpour", None)
    if info is None:
        return []
    return [(name, ref) for name, value in info.params for ref in _refs(value)]


def writes_of(behaviour: Any) -> list[str]:
    """The blackboard paths a behaviour writes (its ``blackboard_writes()``, if it has one)."""
    writes = getattr(behaviour, "blackboard_writes", None)
    return list(writes()) if callable(writes) else []


def check_blackboard(root: Any, diagnostics: Diagnostics) -> None:
    """Add a diagnostic for every read of a key that no node before the reader writes."""
    written: list[str] = []

    def visit(behaviour: Any) -> None:
        for param, ref in reads_of(behaviour):
            if ref.path in written:
                continue
            info = behaviour.cutpour
            same_scope = [p.rsplit("/", 1)[-1] for p in written if p.rsplit("/", 1)[0] == ref.namespace]
            near = did_you_mean(ref.key, same_scope) or did_you_mean(ref.key, [p.rsplit("/", 1)[-1] for p in written])
            where = f" (written before it: {', '.join(sorted(set(same_scope)))})" if same_scope else ""
            diagnostics.add(info.location, f"{info.type} reads {ref} for {param!r}, but no node before it writes "
                            f"{ref.key!r} in {ref.namespace or '/'}{where}", path=behaviour.name,
                            expected="a node before it that writes the key (see `bt-run nodes`), or a value",
                            suggestion=("{" + near + "}") if near else None)
        written.extend(writes_of(behaviour))
        for child in getattr(behaviour, "children", []):
            visit(child)

    visit(root)
