"""One malformed file per error class: exit code 2, file:line:column, a clear message, no traceback."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from cutpour.faces.cli import main

OK_ROOT = "root: {succeed: {}}\n"

CASES = {
    "unknown_node_type": ("name: t\nroot:\n  sequense: {children: [{succeed: {}}]}\n",
                          "t.yaml:3:3", "unknown node type 'sequense'", "did you mean 'sequence'?"),
    "unknown_parameter": ("name: t\nroot:\n  retry: {atempts: 2, child: {succeed: {}}}\n",
                          "t.yaml:3:11", "retry has no parameter 'atempts'", "did you mean 'attempts'?"),
    "missing_parameter": ("name: t\nroot:\n  wait: {}\n", "t.yaml:3:9", "wait needs parameter 'seconds'", ""),
    "wrong_type": ("name: t\nroot:\n  retry: {attempts: three, child: {succeed: {}}}\n",
                   "t.yaml:3:21", "retry.attempts: wrong type", "found 'three'"),
    "nan": ("name: t\nroot:\n  wait: {seconds: .nan}\n", "t.yaml:3:19", "wait.seconds: not a finite number", ""),
    "infinity": ("name: t\nroot:\n  timeout: {seconds: .inf, child: {succeed: {}}}\n", "t.yaml:3:22",
                 "timeout.seconds: not a finite number", ""),
    "too_small": ("name: t\nroot:\n  retry: {attempts: 0, child: {succeed: {}}}\n", "t.yaml:3:21",
                  "retry.attempts: too small", "expected an integer >= 1"),
    "unknown_tree_parameter": ("name: t\nparams:\n  object: {required: true}\nroot:\n  fail: {reason: $objcet}\n",
                               "t.yaml:5:18", "tree 't' has no parameter 'objcet'", "did you mean '$object'?"),
    "blackboard_not_allowed": ("name: t\nroot:\n  retry: {attempts: \"{n}\", child: {succeed: {}}}\n",
                               "t.yaml:3:21", "retry.attempts: cannot come from the blackboard", ""),
    "subtree_not_found": ("name: t\nroot:\n  subtree: {tree: helpr}\n", "t.yaml:3:19", "no tree 'helpr'",
                          "did you mean 'helper'?"),
    "subtree_unknown_with": ("name: t\nroot:\n  subtree: {tree: helper, with: {secs: 1}}\n", "t.yaml:3:34",
                             "tree 'helper' has no parameter 'secs'", "did you mean 'seconds'?"),
    "subtree_missing_with": ("name: t\nroot:\n  subtree: {tree: helper}\n", "t.yaml:3:19",
                             "tree 'helper' needs parameter 'seconds'", ""),
    "include_cycle": ("name: t\nroot:\n  subtree: {tree: loop_b}\n", "loop_b.yaml:3:19",
                      "subtree cycle: t -> loop_b -> t", ""),
    "not_one_key": ("name: t\nroot:\n  sequence: {children: [{succeed: {}, fail: {}}]}\n", "t.yaml:3:25",
                    "a node is a mapping with one key", "found a mapping with 2 keys"),
    "children_not_a_list": ("name: t\nroot:\n  sequence: {children: {succeed: {}}}\n", "t.yaml:3:24",
                            "sequence.children must be a list of nodes", ""),
    "missing_child": ("name: t\nroot:\n  retry: {attempts: 2}\n", "t.yaml:3:10", "retry needs 'child'", ""),
    "unknown_top_key": ("name: t\nrot: {succeed: {}}\n", "t.yaml:2:1", "cannot tell what kind of file",
                        "did you mean 'root'?"),
    "unknown_key_in_tree": ("name: t\nparms: {}\n" + OK_ROOT, "t.yaml:2:1", "unknown key 'parms' in a tree file",
                            "did you mean 'params'?"),
    "duplicate_key": ("name: t\nroot: {succeed: {}}\nroot: {fail: {}}\n", "t.yaml:3:1", "duplicate key 'root'", ""),
    "yaml_syntax": ("name: t\nroot: {succeed: {}\n", "t.yaml:3:1", "not valid YAML", ""),
    "python_tag": ("name: t\nroot: !!python/object/apply:os.system [echo hacked]\n", "t.yaml:2:7",
                   "the tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed", ""),
    "empty_file": ("", "t.yaml:1:1", "the file is empty", ""),
    "not_a_mapping": ("- name: t\n", "t.yaml:1:1", "not a cutpour file", ""),
    "tree_without_name": (OK_ROOT, "t.yaml:1:1", "a tree needs a name", ""),
    "param_without_default": ("name: t\nparams:\n  x: {}\n" + OK_ROOT, "t.yaml:3:3",
                              "parameter 'x' needs `required: true` or a default", ""),
}


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "helper.yaml").write_text("name: helper\nparams:\n  seconds: {required: true}\nroot:\n"
                                          "  wait: {seconds: $seconds}\n")
    (tmp_path / "loop_b.yaml").write_text("name: loop_b\nroot:\n  subtree: {tree: t}\n")
    return tmp_path


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_malformed_file_gets_exit_2_with_its_place(case: str, folder: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    text, where, message, detail = CASES[case]
    path = folder / "t.yaml"
    path.write_text(text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    line = next((ln for ln in err.splitlines() if message in ln), None)
    assert line is not None, err
    assert f"{folder / where}" in line or line.startswith(where) or f"/{where}" in line, line
    assert detail in line
    assert "Traceback" not in err


def test_every_problem_is_reported_not_only_the_first(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = folder / "t.yaml"
    path.write_text("name: t\nroot:\n  sequence:\n    children:\n      - wiat: {seconds: 1}\n"
                    "      - retry: {attempts: 0, child: {succeed: {}}}\n      - fail: {reasn: x}\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "t.yaml:5:9" in err and "t.yaml:6:27" in err and "t.yaml:7:16" in err
    assert "3 problems in 1 file(s)" in err


def test_non_utf8_bytes(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = folder / "t.yaml"
    path.write_bytes(b"name: t\nroot: {fail: {reason: caf\xe9}}\n")
    assert main(["validate", str(path)]) == 2
    assert "t.yaml:2:26: the file is not UTF-8 text (found byte 0xe9)" in capsys.readouterr().err


def test_billion_laughs_is_refused_quickly(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 10):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    path = folder / "t.yaml"
    path.write_text("\n".join(lines) + "\nname: t\nroot: {succeed: {}}\n")
    started = time.perf_counter()
    assert main(["validate", str(path)]) == 2
    assert time.perf_counter() - started < 5.0  # 10^10 values are never built
    assert "expands to more than 100000 values" in capsys.readouterr().err


def test_render_of_a_bad_tree_exits_2_without_traceback(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = folder / "t.yaml"
    path.write_text(CASES["unknown_node_type"][0])
    assert main(["render", str(path)]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'sequence'?" in err and "Traceback" not in err
