"""The node registry: explicit registration, duplicates refused, plug-ins through entry points."""

from __future__ import annotations

import pytest

from cutpour.errors import CutpourError
from cutpour.nodes import Succeed, leaf_type
from cutpour.nodes_registry import default_registry
from cutpour.registry import Param, Registry, check_value


def test_a_duplicate_name_is_an_error_naming_both_origins() -> None:
    registry = default_registry(plugins=False)
    clash = leaf_type(Succeed, origin="my_package")
    with pytest.raises(CutpourError, match="'succeed' of my_package is already registered by cutpour"):
        registry.register(clash)


def test_an_alias_clash_is_an_error_too() -> None:
    registry = default_registry(plugins=False)
    fallback = registry.get("fallback")
    from dataclasses import replace

    with pytest.raises(CutpourError, match="'selector'"):
        registry.register(replace(fallback, name="my_fallback", aliases=("selector",), origin="x"))


def test_plugins_register_through_the_entry_point_group(monkeypatch: pytest.MonkeyPatch) -> None:
    class EntryPoint:
        name = "demo"

        @staticmethod
        def load():
            def register(registry: Registry) -> None:
                from dataclasses import replace

                registry.register(replace(leaf_type(Succeed), name="demo_succeed", origin="demo"))
            return register

    import importlib.metadata

    monkeypatch.setattr(importlib.metadata, "entry_points",
                        lambda group: [EntryPoint] if group == "cutpour.nodes" else [])
    registry = default_registry()
    assert registry.get("demo_succeed").origin == "demo"


def test_a_broken_plugin_says_so(monkeypatch: pytest.MonkeyPatch) -> None:
    class Broken:
        name = "broken"

        @staticmethod
        def load():
            raise ImportError("No module named 'nowhere'")

    import importlib.metadata

    monkeypatch.setattr(importlib.metadata, "entry_points", lambda group: [Broken])
    with pytest.raises(CutpourError, match="plug-in failed to register: No module named 'nowhere'"):
        default_registry()


def test_unknown_names_get_a_suggestion() -> None:
    registry = default_registry(plugins=False)
    assert registry.suggest("sequense") == "sequence"
    assert registry.suggest("zzzz") is None


def test_value_checks() -> None:
    seconds = Param("seconds", "float", 1.0, minimum=0.0)
    assert check_value(seconds, 2) is None
    assert check_value(seconds, True) == "wrong type"
    assert check_value(seconds, float("nan")) == "not a finite number"
    assert check_value(seconds, -1.0) == "too small"
    side = Param("side", "str", "front", choices=("front", "back"))
    assert check_value(side, "left") == "not one of the choices"
    with pytest.raises(CutpourError):
        Param("x", "number")
