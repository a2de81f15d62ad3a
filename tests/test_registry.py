"""The node registry: explicit registration, duplicates refused, plug-ins through entry points."""

from __future__ import annotations

import pytest

from cutpour.errors import CutpourError
from cutpour.nodes import Succeed, leaf_type
from cutpour.language.nodes_registry import default_registry
from cutpour.language.registry import Param, Registry, check_value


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
    class Dist:
        name, version = "demo-nodes", "1.0"

    class EntryPoint:
        name, dist = "demo", Dist

        @staticmethod
        def load():
            def register(registry: Registry) -> None:
                from dataclasses import replace

                registry.register(replace(leaf_type(Succeed), name="demo_succeed", origin="cutpour"))
            return register

    import importlib.metadata

    monkeypatch.setattr(importlib.metadata, "entry_points",
                        lambda group: [EntryPoint] if group == "cutpour.nodes" else [])
    registry = default_registry()
    # known by the distribution it comes from, whatever origin it says it has
    assert registry.get("demo_succeed").origin == "plug-in 'demo' of demo-nodes 1.0"
    assert registry.plugin_failures == []


def test_a_broken_plugin_says_so_and_breaks_nothing_else(monkeypatch: pytest.MonkeyPatch) -> None:
    class Broken:
        name, dist = "broken", None

        @staticmethod
        def load():
            raise ImportError("No module named 'nowhere'")

    class HalfDone:
        name, dist = "half", None

        @staticmethod
        def load():
            def register(registry: Registry) -> None:
                from dataclasses import replace

                registry.register(replace(leaf_type(Succeed), name="half_succeed"))
                raise RuntimeError("register() gave up")
            return register

    import importlib.metadata

    monkeypatch.setattr(importlib.metadata, "entry_points", lambda group: [Broken, HalfDone])
    registry = default_registry()
    assert registry.plugin_failures == [
        "plug-in 'broken' failed to load: ImportError: No module named 'nowhere'",
        "plug-in 'half' failed to load: RuntimeError: register() gave up"]
    assert registry.get("half_succeed") is None  # what it had registered is taken back
    assert registry.get("sequence") is not None and registry.get("slice_down") is not None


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


def test_a_slice_plan_is_what_resolve_cut_writes_or_the_mapping_a_tree_writes() -> None:
    """A parameter of type slice_plan takes a SlicePlan, or {index, of, at: [x, y, z]} (turned
    and over_joints optional) written in a tree, and nothing else; a SlicePlan shows as that
    mapping."""
    from cutpour.plans import SlicePlan
    from cutpour.registry import Param, check_value

    param = Param("slice", "slice_plan")
    written = {"index": 2, "of": 9, "at": [-0.9, 0.85, 0.95]}
    assert check_value(param, SlicePlan(2, 9, [-0.9, 0.85, 0.95], True)) is None
    assert check_value(param, written) is None and check_value(param, {**written, "turned": False}) is None
    assert SlicePlan.read(written) == SlicePlan(2, 9, [-0.9, 0.85, 0.95])
    assert repr(SlicePlan(2, 9, [-0.9, 0.85, 0.95])) == repr(written)
    for wrong in ({"index": 2, "at": [0.0, 0.0, 0.0]}, {**written, "at": [0.0, 0.0]}, {**written, "index": 0},
                  {**written, "speed": 1}, {**written, "turned": "yes"}, [1, 9, [0.0, 0.0, 0.0]], None):
        assert check_value(param, wrong) == "wrong type", wrong
    assert check_value(Param("slice", "slice_plan", None), None) is None  # optional, left out
