"""The registry every command uses: control nodes, cutpour's leaves, and plug-ins."""

from __future__ import annotations

from cutpour.language.control import register_control_nodes
from cutpour.language.registry import Registry

__all__ = ["default_registry"]


def default_registry(plugins: bool = True) -> Registry:
    """Composites and decorators, the leaves of :mod:`cutpour.nodes`, and (when ``plugins``)
    every node type registered through the ``cutpour.nodes`` entry point group."""
    from cutpour.nodes import register_nodes

    registry = Registry()
    register_control_nodes(registry)
    register_nodes(registry)
    if plugins:
        registry.load_entry_points()
    return registry
