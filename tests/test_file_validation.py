"""bt-run validate on objects, kitchens and scenarios: models, cross-file checks, schemas."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from cutpour.faces.cli import main
from cutpour.files.knowledge import builtin_objects_dir, load_object
from cutpour.files.scenario import builtin_scenarios_dir
from cutpour.files.yamlsource import load_yaml

HERE = Path(__file__).parent
SCENARIO = (HERE / "scenarios" / "bread_check.yaml").read_text()


def _validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(["validate", str(path)])
    captured = capsys.readouterr()
    return code, captured.out + captured.err


def test_shipped_objects_and_kitchen_are_valid(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(builtin_objects_dir()), str(builtin_scenarios_dir() / "kitchens")]) == 0
    out = capsys.readouterr().out
    assert "valid object" in out and "valid kitchen" in out
    bread = load_object(builtin_objects_dir() / "bread.yaml")
    assert bread.shape.box == (0.262, 0.097, 0.065) and bread.cut.tool == "big_knife"


def test_the_example_scenario_is_valid(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = _validate(HERE / "scenarios" / "bread_check.yaml", capsys)
    assert code == 0, out
    assert "valid scenario" in out


def test_on_is_a_word_not_a_boolean() -> None:
    data = load_yaml(HERE / "scenarios" / "bread_check.yaml")
    assert data["objects"]["bread"]["on"] == "island"


@pytest.mark.parametrize("text, where, words", [
    ("a: !!int ''", "t.yaml:1:4", "'' is not a valid int (expected an int after !!int)"),
    ("a: 1\nb: !!float abc", "t.yaml:2:4", "'abc' is not a valid float (expected a float after !!float)"),
])
def test_a_tagged_value_that_is_not_of_its_tag_is_a_clear_error(text: str, where: str, words: str, tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """An explicit tag on a value that is not one (found by the tree fuzzer: PyYAML's own
    constructor raised IndexError on `type: !!int` with nothing after it)."""
    path = tmp_path / "t.yaml"
    path.write_text(text)
    code, out = _validate(path, capsys)
    assert code == 2 and f"{where}: {words}" in out, out


OBJECT_CASES = {
    "unknown_key": ("colr: [1, 0, 0, 1]", "t.yaml:5:1", "unknown key 'colr'", "did you mean 'color'?"),
    "nan_mass": ("color: [1, 0, 0, 1]\nmass2: 1", "t.yaml:6:1", "unknown key 'mass2'", ""),
    "bad_affordance": ("affordances: [cut, slice]", "t.yaml:5:20", "Input should be 'cut'", "found 'slice'"),
    "cut_without_knowledge": ("affordances: [cut]", "t.yaml:1:1", "needs `cut: {tool, thickness}`", ""),
}


@pytest.mark.parametrize("case", sorted(OBJECT_CASES))
def test_object_errors(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    extra, where, message, detail = OBJECT_CASES[case]
    path = tmp_path / "t.yaml"
    path.write_text(f"type: t\nshape: {{box: [0.1, 0.1, 0.1]}}\nmass: 0.1\ndoc: x\n{extra}\n")
    code, out = _validate(path, capsys)
    assert code == 2
    line = next(ln for ln in out.splitlines() if message in ln)
    assert f"/{where}" in line and detail in line and "Traceback" not in out


def test_object_shape_and_numbers(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "carrot.yaml"
    path.write_text("type: carrot\nshape: {box: [0.2, 0.03, .nan]}\nmass: -1\n")
    code, out = _validate(path, capsys)
    assert code == 2
    assert "carrot.yaml:2:26: shape.box[2]: Input should be a finite number (found nan)" in out
    assert "carrot.yaml:3:7: mass: Input should be greater than 0 (found -1)" in out
    path.write_text("type: carrot\nshape: {box: [0.2, 0.03, 0.03], cylinder: {radius: 0.1, length: 0.2}}\nmass: 1\n")
    code, out = _validate(path, capsys)
    assert code == 2 and "a shape is exactly one of box, cylinder, container, mesh" in out
    path.write_text("type: parsnip\nshape: {box: [0.2, 0.03, 0.03]}\nmass: 1\n")
    code, out = _validate(path, capsys)
    assert code == 2 and "the object type 'parsnip' must match the file name" in out


def test_scenario_cross_file_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "trees").mkdir()
    (tmp_path / "trees" / "wait_a_bit.yaml").write_text(
        "name: wait_a_bit\nparams:\n  seconds: {required: true}\nroot: {wait: {seconds: $seconds}}\n")
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.replace("type: bread,", "type: bred,")
                    .replace("on: island, at: [-0.95", "on: islnd, at: [-0.95")
                    .replace("tree_dirs: [../trees]", "tree_dirs: [trees]")
                    .replace("pause_then_succeed, with: {seconds: 1.0}", "wait_a_bit, with: {secnds: 1.0}"))
    code, out = _validate(path, capsys)
    assert code == 2
    assert "s.yaml:6:17: unknown object type 'bred'" in out and "did you mean 'bread'?" in out
    assert "s.yaml:6:27: kitchen 'kitchen' has no surface 'islnd'" in out and "did you mean 'island'?" in out
    assert "tree 'wait_a_bit' has no parameter 'secnds'" in out and "did you mean 'seconds'?" in out
    assert "tree 'wait_a_bit' needs parameter 'seconds'" in out
    assert "4 problems in 1 file(s)" in out


def test_scenario_model_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.replace("torso: 0.2", "torso: 0.5").replace("status: success", "status: succeeded")
                    .replace("kitchen: kitchen", "kitchen: kitchn"))
    code, out = _validate(path, capsys)
    assert code == 2
    assert "robot.torso: Input should be less than or equal to 0.31 (found 0.5)" in out
    assert "expect.status: Input should be 'success', 'failure' or 'timeout' (found 'succeeded'); did you mean 'success'?" in out
    path.write_text(SCENARIO.replace("kitchen: kitchen", "kitchen: kitchn"))
    code, out = _validate(path, capsys)
    assert code == 2 and "no kitchen 'kitchn'" in out and "did you mean 'kitchen'?" in out


def test_kitchen_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "k.yaml"
    path.write_text("name: k\nsurfaces:\n  top: {center: [0, 0], size: [1, -1], height: 0.9}\n"
                    "sink: {surface: tap, center: [0, 0], size: [0.3, 0.3], depth: 0.2}\n")
    code, out = _validate(path, capsys)
    assert code == 2
    assert "k.yaml:3:35: surfaces.top.size[1]: Input should be greater than 0 (found -1)" in out


@pytest.mark.parametrize("kind, files", [
    ("object", sorted(builtin_objects_dir().glob("*.yaml"))),
    ("kitchen", sorted((builtin_scenarios_dir() / "kitchens").glob("*.yaml"))),
    ("scenario", sorted((HERE / "scenarios").glob("*.yaml"))),
])
def test_schemas_accept_the_shipped_files(kind: str, files: list[Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert files
    assert main(["schema", "--kind", kind]) == 0
    schema = json.loads(capsys.readouterr().out)
    for path in files:
        jsonschema.validate(json.loads(json.dumps(load_yaml(path))), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({**json.loads(json.dumps(load_yaml(files[0]))), "colour": 1}, schema)
