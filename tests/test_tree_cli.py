"""bt-run render / nodes / schema / validate, as a user calls them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from py_trees.common import Status

from cutpour.faces.cli import main
from cutpour.language.compiler import TreeLibrary, compile_tree
from cutpour.language.nodes_registry import default_registry
from cutpour.running.runner import tick_tree

TREES = Path(__file__).parent / "trees"


def test_render_shows_parameters_and_bindings(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(TREES / "blackboard_loop.yaml"), "--set", "pause=1.5"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("blackboard_loop  (expected=2, pause=1.5)\n[-] sequence  memory=true\n")
    assert "--> pause (wait)  seconds=1.5" in out
    assert "\u25b8 pause_then_succeed: recover  attempts=2" in out


def test_render_leaves_required_parameters_open(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(TREES / "pause_then_succeed.yaml"), "--format", "ascii"]) == 0
    out = capsys.readouterr().out
    assert "--> wait  seconds=$seconds" in out and "\u25b8" not in out


@pytest.mark.parametrize("fmt, start", [("dot", 'digraph "blackboard_loop" {\n  label="blackboard_loop'),
                                        ("mermaid", '---\ntitle: "blackboard_loop')])
def test_render_graph_formats(fmt: str, start: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(TREES / "blackboard_loop.yaml"), "--format", fmt]) == 0
    out = capsys.readouterr().out
    assert out.startswith(start)  # the header: the tree's name and its parameters
    assert out.count("->") + out.count("-->") >= 12  # every edge of the 13-node tree


def test_render_bad_binding_is_an_input_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(TREES / "blackboard_loop.yaml"), "--set", "expected=two"]) == 2
    assert "parameter 'expected' of tree 'blackboard_loop': wrong type" in capsys.readouterr().err
    assert main(["render", str(TREES / "blackboard_loop.yaml"), "--set", "nope"]) == 2
    assert "expected NAME=VALUE" in capsys.readouterr().err


def test_nodes_lists_every_type_with_its_parameters(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nodes"]) == 0
    out = capsys.readouterr().out
    for name in default_registry().names():
        assert f"\n{name}" in "\n" + out
    assert "fallback, selector  [composite, takes children]" in out
    assert "seconds: a number >= 0 (s), default 10.0" in out


def test_schema_covers_every_node_type(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    defs = schema["$defs"]
    assert set(default_registry().names()) | {"selector", "subtree", "node"} == set(defs)
    retry = defs["retry"]["properties"]["retry"]
    assert retry["required"] == ["child"] and retry["additionalProperties"] is False
    assert retry["properties"]["attempts"]["anyOf"][0] == {"type": "integer", "minimum": 1, "default": 3}


def test_schema_accepts_the_example_trees_and_rejects_a_typo(capsys: pytest.CaptureFixture[str]) -> None:
    import jsonschema

    from cutpour.language.schema import tree_schema
    from cutpour.files.yamlsource import load_yaml

    schema = tree_schema(default_registry())
    for path in TREES.glob("*.yaml"):
        jsonschema.validate(json.loads(json.dumps(load_yaml(path))), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"name": "t", "root": {"retry": {"atempts": 2, "child": {"succeed": {}}}}}, schema)


def test_validate_a_folder(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(TREES)]) == 0
    assert "2 file(s) valid" in capsys.readouterr().out


def test_the_example_tree_runs_in_simulated_time() -> None:
    tree = compile_tree(TREES / "blackboard_loop.yaml", library=TreeLibrary([TREES]))
    result = tick_tree(tree, tick_seconds=0.1)
    assert result.status == Status.SUCCESS
    # items 1 and 3 miss the check (two ticks of tries each), then pause 0.5 s; item 2 takes a tick;
    # the subtree pauses 0.5 s: 0.1 + 0.5 + 0.1 + 0.2 + 0.5 + 0.5 = 1.9 s at 0.1 s a tick
    assert result.sim_time_s == pytest.approx(1.9, abs=1e-9)
    failed_checks = [t for t in result.trace if t["node"].endswith("/check") and t["status"] == "FAILURE"]
    assert len(failed_checks) >= 2


def test_the_node_reference_in_docs_is_current(capsys: pytest.CaptureFixture[str]) -> None:
    """docs/nodes.md is generated: regenerate with `bt-run nodes --format markdown > docs/nodes.md`."""
    assert main(["nodes", "--format", "markdown"]) == 0
    generated = capsys.readouterr().out
    assert (Path(__file__).parents[1] / "docs" / "nodes.md").read_text() == generated
