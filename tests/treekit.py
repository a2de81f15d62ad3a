"""Test-only leaves and helpers: trees from inline YAML, run against a scripted clock."""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from py_trees.common import Status

from cutpour.language.compiler import CompiledTree, TreeLibrary, compile_tree
from cutpour.context import RunContext
from cutpour.nodes import Leaf, leaf_type
from cutpour.language.nodes_registry import default_registry
from cutpour.language.registry import Param, Registry
from cutpour.running.runner import TickResult, tick_tree

_OUTCOMES = {"success": Status.SUCCESS, "failure": Status.FAILURE}


class Scripted(Leaf):
    """Each start takes the next outcome (the last one repeats), after `ticks` ticks; logs
    "<label>:<outcome>" (and the value of `record`, if given) to the context's log."""

    NODE_TYPE = "scripted"
    PARAMS = (
        Param("outcomes", "list", ["success"], "success or failure, one per start"),
        Param("ticks", "int", 1, "ticks per start", minimum=1),
        Param("label", "str", "s", "what to log"),
        Param("record", "any", None, "a value to log, e.g. \"{item}\""),
    )

    def initialise(self) -> None:
        starts = self.context.starts
        count = starts.get(self.name, 0)
        starts[self.name] = count + 1
        outcomes = self.params["outcomes"]
        self.outcome = outcomes[min(count, len(outcomes) - 1)]
        self.ticks_left = self.params["ticks"]

    def update(self) -> Status:
        self.ticks_left -= 1
        if self.ticks_left > 0:
            return Status.RUNNING
        entry = f"{self.params['label']}:{self.outcome}"
        if self.params["record"] is not None:
            entry += f":{self.value('record')}"
        self.context.log.append(entry)
        return _OUTCOMES[self.outcome]


def test_registry() -> Registry:
    registry = default_registry(plugins=False)
    registry.register(leaf_type(Scripted, origin="tests"))
    return registry


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text).lstrip())
    return path


def compile_inline(folder: Path, text: str, bindings: dict | None = None, name: str = "t.yaml") -> CompiledTree:
    path = write(folder, name, text)
    return compile_tree(path, bindings or {}, registry=test_registry(), library=TreeLibrary([folder]))


@dataclass
class ScriptedContext(RunContext):
    """A run context with what the scripted leaves write: each one's starts, and the log."""

    starts: dict[str, int] = field(default_factory=dict)
    log: list[str] = field(default_factory=list)


def run(tree: CompiledTree, **kwargs: Any) -> tuple[TickResult, ScriptedContext]:
    context = ScriptedContext()
    result = tick_tree(tree, context, **kwargs)
    return result, context
