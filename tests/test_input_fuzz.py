"""Property: whatever becomes of a valid tree, object or scenario (a key dropped, a type
swapped, a number made NaN, infinite, negative or huge, a name misspelt, the file cut short),
``bt-run validate`` answers with "valid" or with problems (exit 0 or 2), never with an
exception (exit 3); and what it calls valid loads and builds its world, as a run would."""

from __future__ import annotations

import copy
import os
import math
import tempfile
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from cutpour.files.knowledge import builtin_objects_dir
from cutpour.files.scenario import builtin_scenarios_dir, load_scenario
from cutpour.files.validate import validate_paths
from cutpour.world.scene import World
from cutpour.files.yamlsource import load_yaml

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = sorted(builtin_scenarios_dir().glob("*.yaml")) + sorted((builtin_scenarios_dir() / "faults").glob("*.yaml"))
OBJECTS = sorted(builtin_objects_dir().glob("*.yaml"))
TREES = sorted((ROOT / "trees").glob("*.yaml"))
NAMES = ["bread", "knife", "cup1", "cup2", "island", "sink_area", "big_knife", "cut", "pour", "left", "right",
         "{slices}", "{tool}", "$object", "auto", "front"]
#: Examples per kind of file in the suite; CUTPOUR_FUZZ_EXAMPLES=N for a longer hunt.
_EXAMPLES = os.environ.get("CUTPOUR_FUZZ_EXAMPLES")
EXAMPLES = {kind: int(_EXAMPLES) if _EXAMPLES else n
            for kind, n in (("scenario", 60), ("object", 80), ("tree", 80), ("sweep", 20))}
NUMBERS = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e300, -1e300, 7]


def _plain(node: Any) -> Any:
    if isinstance(node, dict):
        return {k: _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path into a document (mappings and lists), the root excluded."""
    found = []
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else []
    for key, value in items:
        found.append((*prefix, key))
        found += _paths(value, (*prefix, key))
    return found


def _parent(doc: Any, path: tuple) -> Any:
    for key in path[:-1]:
        doc = doc[key]
    return doc


@st.composite
def mutants(draw: st.DrawFn, files: list[Path]) -> tuple[str, str]:
    """(the file's name, a mutated text of it)."""
    path = draw(st.sampled_from(files))
    doc = _plain(load_yaml(path))  # as cutpour reads it (`on:` is a key, not true)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        if not paths:
            break
        where = draw(st.sampled_from(paths))
        parent, key = _parent(doc, where), where[-1]
        value = parent[key]
        kind = draw(st.sampled_from(["drop", "swap_type", "number", "rename", "nest", "nudge", "nudge"]))
        if kind == "nudge" and isinstance(value, (int, float)) and not isinstance(value, bool):
            parent[key] = value + draw(st.sampled_from([-0.3, -0.05, -0.01, 0.01, 0.05, 0.3]))
        elif kind == "nudge":
            continue
        elif kind == "drop":
            del parent[key]
        elif kind == "swap_type":
            parent[key] = draw(st.sampled_from([None, True, "x", [], {}, [1, 2], {"a": 1}, 3]))
        elif kind == "number":
            parent[key] = draw(st.sampled_from(NUMBERS))
        elif kind == "rename" and isinstance(value, str):
            parent[key] = draw(st.sampled_from([value + "x", value[:-1], *NAMES]))
        elif kind == "rename" and isinstance(parent, dict) and isinstance(key, str):
            parent[key + draw(st.sampled_from(["x", "_", "s"]))] = parent.pop(key)
        else:
            parent[key] = copy.deepcopy(doc) if draw(st.booleans()) else [value]
    text = yaml.safe_dump(doc, sort_keys=False)
    if draw(st.booleans()) and draw(st.booleans()):  # a quarter of them cut short
        text = text[: draw(st.integers(0, len(text)))]
    return path.name, text


def _check(name: str, text: str, folder: Path, extra: list[str] = ()) -> None:
    path = folder / name
    path.write_text(text)
    report = validate_paths([str(path), *extra])  # an exception here is what would be exit 3
    assert report.problems == 0 or all(".yaml" in line or "no file" in line for line in report.lines
                                       if "valid" not in line), report.lines
    event("valid" if report.problems == 0 else "refused")
    if report.problems == 0 and "valid scenario" in "\n".join(report.lines):
        loaded = load_scenario(str(path))  # valid: the run loads it ...
        world = World.build(loaded.scenario, loaded.kitchen, loaded.knowledge)  # ... and builds its world
        world.close()


@settings(max_examples=EXAMPLES["scenario"], deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutants(SCENARIOS))
def test_mutated_scenarios_are_valid_or_refused(mutant: tuple[str, str]) -> None:
    with tempfile.TemporaryDirectory() as folder:
        _check(*mutant, Path(folder))


@settings(max_examples=EXAMPLES["object"], deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutants(OBJECTS))
def test_mutated_objects_are_valid_or_refused(mutant: tuple[str, str]) -> None:
    """Each mutant stands in for the shipped type of the same name: alone, and in a scenario."""
    name, text = mutant
    with tempfile.TemporaryDirectory() as folder:
        objects = Path(folder) / "objects"
        objects.mkdir()
        _check(name, text, objects)
        kind = Path(name).stem
        uses = {"bread": "bread_island", "big_knife": "bread_island", "weisswurst": "weisswurst_island",
                "knife": "weisswurst_island", "cup": "pour_front", "bottle": "pour_island", "bowl": "pour_bowl"}[kind]
        scenario = (builtin_scenarios_dir() / f"{uses}.yaml").read_text() + f"object_dirs: [{objects}]\n"
        _check("scenario.yaml", scenario, Path(folder))


@settings(max_examples=EXAMPLES["tree"], deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutants(TREES))
def test_mutated_trees_are_valid_or_refused(mutant: tuple[str, str]) -> None:
    name, text = mutant
    with tempfile.TemporaryDirectory() as folder:
        _check(name, text, Path(folder))


SWEEPS = sorted((ROOT / "sweeps").glob("*.yaml"))


@settings(max_examples=EXAMPLES["sweep"], deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutants(SWEEPS))
def test_mutated_sweeps_are_valid_or_refused(mutant: tuple[str, str]) -> None:
    """A valid mutant draws its first cases (each possible, or said to be impossible)."""
    from cutpour.files.sampling import draw_cases
    from cutpour.files.sweep_file import load_sweep

    name, text = mutant
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / name
        path.write_text(text)
        report = validate_paths([str(path)])
        event("valid" if report.problems == 0 else "refused")
        if report.problems == 0 and "valid sweep" in "\n".join(report.lines):
            sweep, _, scenario_path, base, loaded = load_sweep(str(path))
            for case in draw_cases(sweep, base, scenario_path, loaded.kitchen, 2):
                assert case.problem or case.scenario["name"].startswith(sweep.name)
