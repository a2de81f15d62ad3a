"""The tree runtime under adversarial use (tree-only: no simulator): every failure counted and
accounted for, events in the order they happened, values typed as validation types them,
declarations and plug-ins that cannot work refused, nesting bounded."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from py_trees.common import Status

from cutpour.language.compiler import TreeLibrary, compile_tree
from cutpour.files.diagnostics import InputErrors
from cutpour.errors import CutpourError
from cutpour.nodes import Succeed, leaf_type
from cutpour.language.nodes_registry import default_registry
from cutpour.language.registry import KEY_PATTERN, Param
from cutpour.language.render import render
from cutpour.running.report import Report, TreeShape, count_retries, failures_from_trace, summary_table
from treekit import compile_inline, run


def _root(body: str) -> str:
    return "name: t\nroot:\n" + "\n".join("  " + line for line in body.strip("\n").splitlines()) + "\n"


def _failures(tmp_path: Path, body: str, **kwargs: object) -> tuple[list[dict], int, Status]:
    tree = compile_inline(tmp_path, _root(body))
    result, _ = run(tree, tick_seconds=0.1, **kwargs)
    return failures_from_trace(result.trace, TreeShape.of(tree.root)), count_retries(tree.root), result.status


def _fates(failures: list[dict]) -> list[tuple[str, str | None, str | None]]:
    return [(f["node"], f["recovered_by"], f["absorbed_by"]) for f in failures]


# 1. repeat times 0 -------------------------------------------------------------------------

def test_repeat_zero_times_is_refused(tmp_path: Path) -> None:
    with pytest.raises(InputErrors, match=r"repeat.times: 0 is not allowed \(expected an integer >= -1, not 0, found 0"):
        compile_inline(tmp_path, _root("repeat: {times: 0, child: {succeed: {}}}"))
    tree = compile_inline(tmp_path, _root("repeat: {times: 2, child: {scripted: {}}}"), name="ok.yaml")
    assert run(tree)[0].status == Status.SUCCESS


# 2. every failure and every retry counted ----------------------------------------------------

def test_a_retry_that_fails_three_times_reports_three_failures_and_two_retries(tmp_path: Path) -> None:
    failures, retries, status = _failures(tmp_path, "retry: {attempts: 3, child: {fail: {reason: nope}}}")
    assert status == Status.FAILURE and retries == 2
    assert _fates(failures) == [("fail", "retry", None), ("fail", "retry", None), ("fail", None, None)]
    assert all(f["reason"] == "nope" for f in failures)


def test_a_child_that_fails_on_seven_ticks_in_a_row_is_seven_failures(tmp_path: Path) -> None:
    failures, retries, status = _failures(tmp_path, """
retry:
  attempts: 8
  child: {scripted: {outcomes: [failure, failure, failure, failure, failure, failure, failure, success]}}
""")
    assert status == Status.SUCCESS and retries == 7 and len(failures) == 7
    assert all(f["recovered_by"] == "retry" for f in failures)


def test_a_recover_counts_each_try_again(tmp_path: Path) -> None:
    failures, retries, status = _failures(tmp_path, """
recover:
  attempts: 3
  child: {scripted: {outcomes: [failure, failure, success]}}
  recovery: {succeed: {}}
""")
    assert status == Status.SUCCESS and retries == 2
    assert _fates(failures) == [("scripted", "recover", None), ("scripted", "recover", None)]


def test_a_fallback_takes_a_failure_up_without_a_retry(tmp_path: Path) -> None:
    failures, retries, _ = _failures(tmp_path, "fallback: {children: [{fail: {}}, {succeed: {}}]}")
    assert _fates(failures) == [("fail", "fallback", None)] and retries == 0


# 3. what became of each failure; a decorator's own failures ------------------------------------

@pytest.mark.parametrize("decorator", ["inverter", "force_success"])
def test_a_failure_turned_into_success_is_absorbed_not_unrecovered(decorator: str, tmp_path: Path) -> None:
    failures, _, status = _failures(tmp_path, f"{decorator}: {{child: {{fail: {{reason: on purpose}}}}}}")
    assert status == Status.SUCCESS and _fates(failures) == [("fail", None, decorator)]
    report = Report("t", "success", 0, 0.1, 0.0, 1, 0, {"passed": True, "checks": []}, {}, failures)
    assert f"fail: on purpose (absorbed by {decorator})" in summary_table(report)


@pytest.mark.parametrize("body, node, reason", [
    ('sequence: {children: [{set: {key: items, value: 3}}, {for_each: {items: "{items}", child: {succeed: {}}}}]}',
     "for_each", "{items} is not a list"),
    ("force_failure: {child: {succeed: {}}}", "force_failure", "success is failure"),
    ("inverter: {child: {succeed: {}}}", "inverter", "success -> failure"),
    ("timeout: {seconds: 0.5, child: {wait: {seconds: 10}}}", "timeout", "timed out after 0.60 s"),
])
def test_a_decorator_that_fails_by_itself_is_listed_with_its_reason(body: str, node: str, reason: str,
                                                                     tmp_path: Path) -> None:
    failures, _, status = _failures(tmp_path, body)
    assert status == Status.FAILURE
    assert [f["node"] for f in failures] == [node] and failures[0]["reason"].startswith(reason), failures
    assert failures[0]["recovered_by"] is None and failures[0]["absorbed_by"] is None


def test_a_condition_whose_no_chose_a_branch_is_not_a_failure(tmp_path: Path) -> None:
    failures, _, status = _failures(tmp_path, "fallback: {children: [{check: {value: 1, equals: 2}}, {succeed: {}}]}")
    assert status == Status.SUCCESS and failures == []


# 4. events in the order they happened --------------------------------------------------------

def test_the_trace_is_in_the_order_things_happened(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("""
sequence:
  children:
    - set: {key: done, value: true}
    - check: {value: "{done}", equals: true}
"""))
    result, _ = run(tree)
    seqs = [e["seq"] for e in result.trace]
    assert seqs == list(range(1, len(seqs) + 1))
    order = [e["node"].rsplit("/", 1)[-1] for e in result.trace if e["status"] == "SUCCESS"]
    assert order == ["set", "check", "t"]  # the write, then the read it made succeed, then the root


def test_a_child_stopped_by_its_fallback_is_recorded_before_the_fallback_ends(tmp_path: Path) -> None:
    """A reactive fallback whose first child succeeds on its second tick stops its running
    second child inside that tick: the stop comes before the fallback's and the root's SUCCESS,
    and says who stopped it, not what the child last said it was doing."""
    tree = compile_inline(tmp_path, _root("""
sequence:
  children:
    - fallback:
        memory: false
        children:
          - scripted: {outcomes: [failure, success], label: first}
          - scripted: {outcomes: [success], ticks: 5, label: slow}
"""))
    result, _ = run(tree)
    assert result.status == Status.SUCCESS
    events = [(e["node"].rsplit("/", 1)[-1], e["status"]) for e in result.trace if e["tick"] == 2]
    stopped = next(i for i, (node, status) in enumerate(events) if node == "scripted#2" and status == "INVALID")
    ended = events.index(("fallback", "SUCCESS"))
    assert stopped < ended < events.index(("t", "SUCCESS")), events
    message = next(e["message"] for e in result.trace if e["tick"] == 2 and e["status"] == "INVALID"
                   and e["node"].endswith("scripted#2"))
    assert message.startswith("stopped by fallback"), message


# 5. equality with validation's type rules -----------------------------------------------------

@pytest.mark.parametrize("value, equals, status", [
    ("true", "1", Status.FAILURE), ("1", "true", Status.FAILURE), ("1", "1.0", Status.SUCCESS),
    ("[1, true]", "[1, true]", Status.SUCCESS), ("[1, true]", "[1, 1]", Status.FAILURE),
    ("{a: 0}", "{a: false}", Status.FAILURE), ("x", "x", Status.SUCCESS),
])
def test_check_compares_as_validation_types_values(value: str, equals: str, status: Status, tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root(f"""
sequence:
  children:
    - set: {{key: v, value: {value}}}
    - check: {{value: "{{v}}", equals: {equals}}}
"""))
    assert run(tree)[0].status == status


# 6. declarations that cannot work are refused at registration ---------------------------------

@pytest.mark.parametrize("change, message", [
    ({"params": (Param("x", "float", -1.0, minimum=0.0),)}, "the default of 'x' (-1.0) breaks its own declaration"),
    ({"params": (Param("side", "str", "up", choices=("left", "right")),)}, "the default of 'side' ('up')"),
    ({"params": (Param("n", "int", "three"),)}, "the default of 'n' ('three') breaks its own declaration"),
    ({"name": "subtree"}, "'subtree' is reserved for the tree language"),
    ({"name": ""}, "the name '' is not a word"),
    ({"name": "my node"}, "the name 'my node' is not a word"),
    ({"params": (Param("name", "str", "x"),)}, "the parameter name 'name' is reserved"),
    ({"params": (Param("children", "list", []),)}, "the parameter name 'children' is reserved"),
    ({"params": (Param("a b", "str", "x"),)}, "the parameter name 'a b' is not a word"),
])
def test_a_declaration_that_cannot_work_is_refused_naming_its_origin(change: dict, message: str) -> None:
    registry = default_registry(plugins=False)
    broken = replace(leaf_type(Succeed, origin="my_plugin"), **{"name": "mine", **change})
    with pytest.raises(CutpourError, match="of my_plugin: ") as refused:
        registry.register(broken)
    assert message in str(refused.value)


def test_every_shipped_node_type_passes_its_own_checks() -> None:
    assert len(list(default_registry(plugins=False))) > 20  # registered through the same checks


# 7. values read at run time are checked as written ones are ---------------------------------

@pytest.mark.parametrize("value, message", [
    ("soon", "seconds reads {s}: wrong type (expected a number >= 0 (s), found 'soon')"),
    (".nan", "seconds reads {s}: not a finite number"),
    ("-2.0", "seconds reads {s}: too small (expected a number >= 0 (s), found -2.0)"),
])
def test_a_leaf_reading_a_value_that_does_not_fit_fails_with_the_reason(value: str, message: str,
                                                                         tmp_path: Path) -> None:
    failures, _, status = _failures(tmp_path, f"""
sequence:
  children:
    - set: {{key: s, value: {value}}}
    - wait: {{seconds: "{{s}}"}}
""")
    assert status == Status.FAILURE and failures[0]["node"] == "wait" and failures[0]["reason"].startswith(message)


def test_a_key_written_on_another_branch_fails_the_reader_with_the_reason(tmp_path: Path) -> None:
    failures, _, status = _failures(tmp_path, """
sequence:
  children:
    - fallback:
        children:
          - sequence: {children: [{fail: {}}, {set: {key: x, value: 1}}]}
          - succeed: {}
    - check: {value: "{x}", equals: 1}
""")
    assert status == Status.FAILURE
    assert failures[-1]["node"] == "check" and "nothing has written 'x' yet" in failures[-1]["reason"]


# 8. keys ------------------------------------------------------------------------------------

@pytest.mark.parametrize("key", ["../escape", "a/b", "", "1st", "a b", "{x}"])
def test_a_key_that_is_no_key_is_refused(key: str, tmp_path: Path) -> None:
    with pytest.raises(InputErrors, match="not a blackboard key|cannot come from the blackboard"):
        compile_inline(tmp_path, _root(f'set: {{key: "{key}", value: 1}}'))


@settings(max_examples=50, deadline=None)
@given(st.from_regex(f"^{KEY_PATTERN}$", fullmatch=True).filter(lambda k: len(k) < 30))
def test_every_key_round_trips(key: str) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        tree = compile_inline(Path(folder), _root(f"""
sequence:
  children:
    - set: {{key: "{key}", value: 7}}
    - check: {{value: "{{{key}}}", equals: 7}}
"""))
        assert run(tree)[0].status == Status.SUCCESS


# 9. nesting ----------------------------------------------------------------------------------

def _flow(levels: int, inner: str = "{succeed: {}}") -> str:
    for _ in range(levels):
        inner = "{sequence: {children: [" + inner + "]}}"
    return inner


def _block(levels: int) -> str:
    lines, indent = ["name: t", "root:"], 2
    for _ in range(levels):
        lines += [" " * indent + "sequence:", " " * indent + "  children:", " " * indent + "    -"]
        indent += 6
    return "\n".join([*lines, " " * indent + "succeed: {}"]) + "\n"


@pytest.mark.parametrize("text", [f"name: t\nroot: {_flow(140)}\n", _block(200)], ids=["flow_140", "block_200"])
def test_nesting_past_the_limit_is_refused_with_a_line(text: str, tmp_path: Path) -> None:
    (tmp_path / "t.yaml").write_text(text)
    with pytest.raises(InputErrors, match="the document nests deeper than 120 levels"):
        compile_tree(tmp_path / "t.yaml")


def test_a_tree_at_the_depth_limit_validates_renders_and_runs(tmp_path: Path) -> None:
    """200 nodes from the root to the leaf, through four subtrees of 39 sequences each."""
    for i in range(5):
        inner = "{succeed: {}}" if i == 4 else "{subtree: {tree: d%d}}" % (i + 1)
        (tmp_path / f"d{i}.yaml").write_text(f"name: d{i}\nroot: {_flow(39, inner)}\n")
    tree = compile_tree(tmp_path / "d0.yaml", library=TreeLibrary([tmp_path]))
    assert max(b.name.count("/") for b in tree.root.iterate()) >= 150
    for fmt in ("unicode", "ascii", "dot", "mermaid"):
        assert render(tree, fmt)
    assert run(tree)[0].status == Status.SUCCESS
    (tmp_path / "d4.yaml").write_text(f"name: d4\nroot: {_flow(39, '{subtree: {tree: d5}}')}\n")
    (tmp_path / "d5.yaml").write_text("name: d5\nroot: {succeed: {}}\n")  # one node more
    with pytest.raises(InputErrors, match="the tree nests deeper than 200 nodes"):
        compile_tree(tmp_path / "d0.yaml", library=TreeLibrary([tmp_path]))


# 12. one rule for finding a subtree, and what the docs promised ----------------------------

def test_a_tree_named_otherwise_than_its_file_is_a_warning(tmp_path: Path) -> None:
    from cutpour.files.validate import validate_paths

    (tmp_path / "pause.yaml").write_text("name: pausing\nroot: {succeed: {}}\n")
    report = validate_paths([str(tmp_path / "pause.yaml")])
    assert report.problems == 0
    assert any("warning: the tree is named 'pausing' in a file named pause.yaml" in line for line in report.lines)


def test_renderings_show_the_header_and_each_subtree(tmp_path: Path) -> None:
    (tmp_path / "inner.yaml").write_text("name: inner\nparams:\n  s: {default: 1}\nroot: {wait: {seconds: $s}}\n")
    tree = compile_inline(tmp_path, "name: t\nparams:\n  p: {default: 2}\nroot:\n  sequence:\n    children:\n"
                          "      - subtree: {tree: inner}\n      - succeed: {}\n")
    dot, mermaid = render(tree, "dot"), render(tree, "mermaid")
    assert 'label="t  (p=2)"' in dot and 'label="subtree inner"' in dot and "subgraph cluster_" in dot
    assert 'title: "t  (p=2)"' in mermaid and '["subtree inner"]' in mermaid and "\n  end\n" in mermaid
