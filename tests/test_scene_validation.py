"""A scenario that cannot run is refused before anything runs, by ``bt-run validate`` and by
``bt-run`` alike: exit 2, one line per problem with file:line:column, a did-you-mean where a
name is close, and never a traceback. Once ``validate`` calls a file valid, the same run
loads it and builds its world."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from cutpour.faces.cli import main
from cutpour.files.knowledge import builtin_objects_dir
from cutpour.files.scenario import builtin_scenarios_dir, load_scenario
from cutpour.world.scene import World

BREAD = (builtin_scenarios_dir() / "bread_island.yaml").read_text()
SINK = (builtin_scenarios_dir() / "bread_sink.yaml").read_text()
HERE = Path(__file__).parent


def _replace(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new)


def _object_dir(folder: Path, name: str, content: str) -> Path:
    objects = folder / "objects"
    objects.mkdir(exist_ok=True)
    (objects / f"{name}.yaml").write_text(content)
    return objects


def _far(folder: Path) -> str:
    return _replace(BREAD, "at: [-0.95, 0.85]", "at: [4.0, -3.0]")


def _same_spot(folder: Path) -> str:
    return _replace(BREAD, "at: [-0.85, 1.25]", "at: [-0.95, 0.85]")


def _base_in_island(folder: Path) -> str:
    return _replace(BREAD, "xy: [-0.3, 0.9]", "xy: [-0.9, 0.9]")


def _base_in_bread(folder: Path) -> str:
    """A loaf floating low, where the robot's base stands."""
    return _replace(BREAD, "bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}",
                    "bread: {type: bread, pose: {xyz: [-0.3, 0.9, 0.3]}}")


def _baguette(folder: Path) -> str:
    return _replace(BREAD, "with: {object: bread", "with: {object: baguette")


def _knife_is_no_food(folder: Path) -> str:
    return _replace(BREAD, "with: {object: bread", "with: {object: knife")


def _chainsaw(folder: Path) -> str:
    bread = (builtin_objects_dir() / "bread.yaml").read_text()
    objects = _object_dir(folder, "bread", _replace(bread, "tool: big_knife", "tool: chainsaw"))
    return BREAD + f"object_dirs: [{objects}]\n"


def _broken_object_file(folder: Path) -> str:
    objects = _object_dir(folder, "bread", "type: bread\nshape: {box: [0.2, 0.1]}\nmass: 0.3\n")
    return BREAD + f"object_dirs: [{objects}]\n"


def _mesh(folder: Path) -> str:
    objects = _object_dir(folder, "bread", "type: bread\nshape: {mesh: {file: loaf.obj}}\nmass: 0.3\n"
                          "affordances: [cut, hold]\ncut: {tool: big_knife, thickness: 0.02}\n")
    return BREAD + f"object_dirs: [{objects}]\n"


def _unwritten_key(folder: Path) -> str:
    trees = folder / "trees"
    trees.mkdir()
    (trees / "slice_it.yaml").write_text(
        "name: slice_it\nparams:\n  object: {required: true, type: object}\nroot:\n  sequence:\n    children:\n"
        "      - resolve_cut: {object: $object}\n"
        "      - for_each: {items: \"{slice_plan}\", as: slice, child: {succeed: {}}}\n")
    return _replace(BREAD, "task: {tree: cut,", "tree_dirs: [trees]\ntask: {tree: slice_it,").replace(", arm: right", "")


def _not_a_key(folder: Path) -> str:
    trees = folder / "trees"
    trees.mkdir()
    (trees / "up.yaml").write_text("name: up\nroot: {check: {value: \"{../tool}\", equals: 1}}\n")
    return _replace(BREAD, "task: {tree: cut, with: {object: bread, arm: right}}", "tree_dirs: [trees]\ntask: {tree: up}")


def _over_the_sink(folder: Path) -> str:
    return _replace(SINK, "at: [1.38, 0.65]", "at: [1.42, 1.55]")


def _knife_in_the_wall(folder: Path) -> str:
    return _replace(SINK, "knife: {type: big_knife, on: sink_area, at: [1.28, 0.25], yaw_deg: 90}",
                    "knife: {type: big_knife, on: sink_area, at: [1.72, 0.3], yaw_deg: 90}")


def _bread_in_the_island(folder: Path) -> str:
    return _replace(BREAD, "bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}",
                    "bread: {type: bread, pose: {xyz: [-1.1, 1.2, 0.85]}}")


def _bread_under_the_floor(folder: Path) -> str:
    return _replace(BREAD, "bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}",
                    "bread: {type: bread, pose: {xyz: [0.5, -0.5, -0.4]}}")


def _moved_into_the_island(folder: Path) -> str:
    return BREAD + "faults:\n  - {kind: moved, object: bread, offset: [0.0, 0.0, -0.1], at: {node: hold, start: 1}}\n"


POUR = (builtin_scenarios_dir() / "pour_quarter.yaml").read_text()


def _too_many_beads(folder: Path) -> str:
    return _replace(POUR, "amount: 0.25", "amount: {particles: 1000}")


def _less_than_a_bead(folder: Path) -> str:
    return _replace(POUR, "amount: 0.25", "amount: 0.0001")


def _into_itself(folder: Path) -> str:
    return _replace(POUR, "target: cup2", "target: cup1")


CASES: dict[str, tuple[Callable[[Path], str], list[str]]] = {
    "knife_in_the_wall": (_knife_in_the_wall, ["s.yaml:7:", "the knife reaches", "mm into the wall at [1.85, 0.7]"]),
    "bread_in_the_island": (_bread_in_the_island, ["s.yaml:6:", "the bread reaches 65 mm into the island"]),
    "bread_under_the_floor": (_bread_under_the_floor, ["the bread reaches 432 mm into the floor"]),
    "moved_into_the_island": (_moved_into_the_island, [
        "s.yaml:15:", "the moved fault would put the bread 65 mm into the island (from where it starts)"]),
    "too_many_beads": (_too_many_beads, ["s.yaml:10:", "asks for 1000 beads of the cup1, which holds 60"]),
    "less_than_a_bead": (_less_than_a_bead, ["asks for 0.0001 of the cup1's 60 beads: less than one bead"]),
    "into_itself": (_into_itself, ["s.yaml:10:", "a pour from the cup1 into itself"]),
    "outside_the_surface": (_far, [
        "s.yaml:6:40: the bread at [4.0, -3.0] is not on the island",
        "expected a place inside the island, which spans x -1.58 to -0.68 m, y -0.20 to 2.00 m"]),
    "two_on_one_spot": (_same_spot, ["s.yaml:7:44: the knife and the bread take the same space"]),
    "base_in_the_island": (_base_in_island, [
        "s.yaml:4:20: the robot's base at [-0.9, 0.9] stands in the island",
        "expected a place clear of the island, which spans x -1.58 to -0.68 m"]),
    "base_in_an_object": (_base_in_bread, ["the robot's base at [-0.3, 0.9] stands in the bread"]),
    "unknown_task_object": (_baguette, [
        "s.yaml:8:34: the task's 'object' names 'baguette', which is not among the scenario's objects",
        "did you mean 'bread'?"]),
    "object_that_cannot_be_cut": (_knife_is_no_food, [
        "the task's 'object' names the knife, a big_knife, which does not afford cut", "did you mean 'bread'?"]),
    "unknown_cut_tool": (_chainsaw, [
        "objects/bread.yaml:7:13: the bread is cut with 'chainsaw', which is no known object type",
        "expected one of big_knife, bottle, bowl, bread, cup, knife, weisswurst"]),
    "broken_object_file": (_broken_object_file, ["objects/bread.yaml:2:14: shape.box[2]: Field required"]),
    "mesh_shape": (_mesh, ["objects/bread.yaml:2:8: shape: mesh shapes are not supported yet"]),
    "read_of_an_unwritten_key": (_unwritten_key, [
        "slice_it.yaml:8:9: slice_it/for_each: for_each reads {slice_plan} for 'items', but no node before it "
        "writes 'slice_plan' in /slice_it", "did you mean '{slices}'?"]),
    "not_a_key": (_not_a_key, ["up.yaml:2:23: root/check: '{../tool}' is not a blackboard read: '../tool' is not a key"]),
    "over_the_sink": (_over_the_sink, ["the bread at [1.42, 1.55] stands over the sink basin of the sink_area"]),
}


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("command", ["validate", "run"])
def test_an_impossible_scenario_is_refused_with_its_reason(case: str, command: str, tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    make, messages = CASES[case]
    path = tmp_path / "s.yaml"
    path.write_text(make(tmp_path))
    argv = ["validate", str(path)] if command == "validate" else [str(path), "--out", str(tmp_path / "out")]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err + captured.out
    problems = [line for line in captured.err.splitlines() if ".yaml:" in line]
    assert len(problems) == 1, captured.err  # the problem, and no follow-on of it
    for message in messages:
        assert any(message in line for line in problems), (message, captured.err)
    assert not (tmp_path / "out" / "report.json").exists()  # nothing ran


def test_validate_takes_what_a_run_takes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Built-in names, folders and --objects, as ``bt-run`` takes them."""
    assert main(["validate", "bread_island", "cut_slip"]) == 0
    out = capsys.readouterr().out
    assert "bread_island.yaml: valid scenario" in out and "cut_slip.yaml: valid scenario" in out
    carrot = tmp_path / "carrot.yaml"
    carrot.write_text(_replace(BREAD, "bread: {type: bread", "bread: {type: carrot")
                      .replace("with: {object: bread, arm: right}", "with: {object: bread}"))
    assert main(["validate", str(carrot)]) == 2
    assert "unknown object type 'carrot'" in capsys.readouterr().err
    assert main(["validate", str(carrot), "--objects", str(HERE / "objects")]) == 0
    assert main(["validate", "bread_islnd"]) == 2
    assert "did you mean 'bread_island'?" in capsys.readouterr().err


def test_an_object_file_alone_is_checked_for_its_tool(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bread = (builtin_objects_dir() / "bread.yaml").read_text()
    (tmp_path / "bread.yaml").write_text(_replace(bread, "tool: big_knife", "tool: big_knif"))
    assert main(["validate", str(tmp_path / "bread.yaml")]) == 2
    err = capsys.readouterr().err
    assert "the bread is cut with 'big_knif', which is no known object type" in err and "did you mean 'big_knife'?" in err
    (tmp_path / "bread.yaml").write_text(_replace(bread, "tool: big_knife", "tool: cup"))
    assert main(["validate", str(tmp_path / "bread.yaml")]) == 2
    assert "the bread is cut with the cup, which is no tool (no cut_with affordance)" in capsys.readouterr().err


def test_a_kitchen_sink_must_lie_in_its_surface(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    kitchen = (builtin_scenarios_dir() / "kitchens" / "kitchen.yaml").read_text()
    (tmp_path / "k.yaml").write_text(_replace(kitchen, "center: [1.425, 1.55]", "center: [1.425, 2.0]"))
    assert main(["validate", str(tmp_path / "k.yaml")]) == 2
    assert "the sink's basin reaches out of the sink_area along y" in capsys.readouterr().err


VALID = sorted(builtin_scenarios_dir().glob("*.yaml")) + sorted((builtin_scenarios_dir() / "faults").glob("*.yaml"))


@pytest.mark.parametrize("path", VALID, ids=[p.stem for p in VALID])
def test_what_validates_loads_and_builds(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err
    loaded = load_scenario(str(path))
    world = World.build(loaded.scenario, loaded.kitchen, loaded.knowledge)
    try:
        for name in loaded.scenario.objects:
            assert name in world.objects or any(f.kind == "missing" for f in loaded.scenario.faults)
    finally:
        world.close()
