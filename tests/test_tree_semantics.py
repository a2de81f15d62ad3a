"""Composite and decorator semantics, with scripted leaves and a simulated clock."""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

from cutpour.files.diagnostics import InputErrors
from treekit import compile_inline, run, write


def _root(body: str) -> str:
    return "name: t\nroot:\n" + "\n".join("  " + line for line in body.strip("\n").splitlines()) + "\n"


def test_retry_runs_the_child_until_it_succeeds(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("""
retry:
  attempts: 3
  child: {scripted: {outcomes: [failure, failure, success]}}
"""))
    result, context = run(tree)
    assert result.status == Status.SUCCESS
    assert context.log == ["s:failure", "s:failure", "s:success"]


def test_retry_gives_up_after_its_attempts(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("retry: {attempts: 2, child: {scripted: {outcomes: [failure]}}}"))
    result, context = run(tree)
    assert result.status == Status.FAILURE
    assert context.log == ["s:failure", "s:failure"]


def test_fallback_tries_in_order_and_stops_at_the_first_success(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("""
fallback:
  children:
    - scripted: {label: a, outcomes: [failure]}
    - scripted: {label: b, outcomes: [success]}
    - scripted: {label: c, outcomes: [success]}
"""))
    result, context = run(tree)
    assert result.status == Status.SUCCESS
    assert context.log == ["a:failure", "b:success"]


def test_selector_is_fallback(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("selector: {children: [{scripted: {outcomes: [failure]}}]}"))
    assert tree.root.cutpour.type == "fallback"
    assert isinstance(tree.root, py_trees.composites.Selector)


def test_sequence_stops_at_the_first_failure(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("""
sequence:
  children:
    - scripted: {label: a}
    - scripted: {label: b, outcomes: [failure]}
    - scripted: {label: c}
"""))
    result, context = run(tree)
    assert result.status == Status.FAILURE
    assert context.log == ["a:success", "b:failure"]


def test_memory_is_explicit_and_honoured(tmp_path: Path) -> None:
    """With memory, a running sequence resumes at its running child; without, it restarts."""
    body = """
sequence:
  memory: {memory}
  children:
    - scripted: {{label: a}}
    - scripted: {{label: b, ticks: 3}}
"""
    with_memory = compile_inline(tmp_path, _root(body.format(memory="true")))
    _, context = run(with_memory)
    assert context.starts == {"t/scripted": 1, "t/scripted#2": 1}
    without = compile_inline(tmp_path, _root(body.format(memory="false")), name="u.yaml")
    _, context = run(without)
    assert context.starts["t/scripted"] == 3  # ticked again on every tick


@pytest.mark.parametrize("attempts, tries, fixes, status, log", [
    # the child fails once, the recovery works, the second try succeeds
    (3, "[failure, success]", "[success]", Status.SUCCESS, ["try:failure", "fix:success", "try:success"]),
    # out of tries: no useless recovery after the last one
    (2, "[failure]", "[success]", Status.FAILURE, ["try:failure", "fix:success", "try:failure"]),
    # the recovery itself fails: stop there
    (5, "[failure]", "[failure]", Status.FAILURE, ["try:failure", "fix:failure"]),
], ids=["recovers", "out_of_tries", "recovery_fails"])
def test_recover(tmp_path: Path, attempts: int, tries: str, fixes: str, status: Status, log: list) -> None:
    tree = compile_inline(tmp_path, _root(f"""
recover:
  attempts: {attempts}
  child: {{scripted: {{label: try, outcomes: {tries}}}}}
  recovery: {{scripted: {{label: fix, outcomes: {fixes}}}}}
"""))
    result, context = run(tree)
    assert result.status == status
    assert context.log == log


def test_for_each_visits_every_item_in_order(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("""
sequence:
  children:
    - set: {key: slices, value: [1, 2, 3]}
    - for_each:
        items: "{slices}"
        as: slice
        child: {scripted: {record: "{slice}", ticks: 2}}
"""))
    result, context = run(tree)
    assert result.status == Status.SUCCESS
    assert context.log == ["s:success:1", "s:success:2", "s:success:3"]


def test_for_each_stops_at_a_failing_item(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root("""
for_each:
  items: [a, b, c]
  as: item
  child: {scripted: {record: "{item}", outcomes: [success, failure]}}
"""))
    result, context = run(tree)
    assert result.status == Status.FAILURE
    assert context.log == ["s:success:a", "s:failure:b"]
    assert "item 2/3 failed" in tree.root.feedback_message


def test_for_each_over_a_key_nobody_writes_is_refused_before_the_first_tick(tmp_path: Path) -> None:
    with pytest.raises(InputErrors) as refused:
        compile_inline(tmp_path, _root('for_each: {items: "{nothing}", child: {scripted: {}}}'))
    assert "for_each reads {nothing} for 'items', but no node before it writes 'nothing' in /t" in str(refused.value)


def test_for_each_over_a_value_that_is_no_list_fails_with_a_reason(tmp_path: Path) -> None:
    tree = compile_inline(tmp_path, _root('sequence: {children: [{set: {key: items, value: 3}}, '
                                          '{for_each: {items: "{items}", child: {scripted: {}}}}]}'))
    result, _ = run(tree)
    assert result.status == Status.FAILURE
    assert "is not a list" in tree.root.children[1].feedback_message


def test_timeout_counts_simulated_time(tmp_path: Path) -> None:
    slow = compile_inline(tmp_path, _root("timeout: {seconds: 1.0, child: {wait: {seconds: 5}}}"))
    result, _ = run(slow, tick_seconds=0.1)
    assert result.status == Status.FAILURE
    assert result.sim_time_s == pytest.approx(1.1)  # the first tick past 1 s
    assert "timed out after 1.10 s" in slow.root.feedback_message
    quick = compile_inline(tmp_path, _root("timeout: {seconds: 1.0, child: {wait: {seconds: 0.5}}}"), name="q.yaml")
    result, _ = run(quick, tick_seconds=0.1)
    assert result.status == Status.SUCCESS and result.sim_time_s == pytest.approx(0.5)


def test_parallel_policies(tmp_path: Path) -> None:
    every = compile_inline(tmp_path, _root("""
parallel:
  policy: all
  children:
    - scripted: {label: a, ticks: 1}
    - scripted: {label: b, ticks: 3}
"""))
    result, _ = run(every)
    assert result.status == Status.SUCCESS and result.ticks == 3
    one = compile_inline(tmp_path, _root("""
parallel:
  policy: one
  children:
    - wait: {seconds: 100}
    - scripted: {label: b, ticks: 2}
"""), name="one.yaml")
    result, _ = run(one)
    assert result.status == Status.SUCCESS and result.ticks == 2
    failing = compile_inline(tmp_path, _root("""
parallel:
  children:
    - wait: {seconds: 100}
    - scripted: {outcomes: [failure]}
"""), name="f.yaml")
    result, _ = run(failing)
    assert result.status == Status.FAILURE and result.ticks == 1


def test_inverter_force_and_repeat(tmp_path: Path) -> None:
    cases = {
        "inverter: {child: {scripted: {outcomes: [failure]}}}": Status.SUCCESS,
        "force_success: {child: {scripted: {outcomes: [failure]}}}": Status.SUCCESS,
        "force_failure: {child: {scripted: {}}}": Status.FAILURE,
        "repeat: {times: 3, child: {scripted: {}}}": Status.SUCCESS,
        "repeat: {times: 3, child: {scripted: {outcomes: [success, failure]}}}": Status.FAILURE,
    }
    for i, (body, expected) in enumerate(cases.items()):
        tree = compile_inline(tmp_path, _root(body), name=f"c{i}.yaml")
        result, context = run(tree)
        assert result.status == expected, body
    assert context.log == ["s:success", "s:failure"]


def test_two_instances_of_a_subtree_keep_their_keys_apart(tmp_path: Path) -> None:
    write(tmp_path, "grab.yaml", """
        name: grab
        params:
          what: {required: true}
        root:
          sequence:
            children:
              - set: {key: held, value: $what}
              - scripted: {record: "{held}", ticks: 2}
    """)
    tree = compile_inline(tmp_path, _root("""
sequence:
  children:
    - subtree: {tree: grab, with: {what: knife}}
    - subtree: {tree: grab, with: {what: bread}}
    - scripted: {record: "{result}"}
""").replace("- scripted: {record: \"{result}\"}", "- set: {key: result, value: done}"))
    result, context = run(tree)
    assert result.status == Status.SUCCESS
    assert context.log == ["s:success:knife", "s:success:bread"]
    board = py_trees.blackboard.Blackboard.storage
    assert board["/t/grab/held"] == "knife" and board["/t/grab_2/held"] == "bread"
    assert [b.name for b in tree.root.children] == ["t/grab", "t/grab#2", "t/set"]


def test_a_parent_blackboard_value_passes_into_a_subtree(tmp_path: Path) -> None:
    write(tmp_path, "show.yaml", """
        name: show
        params:
          x: {required: true}
        root: {scripted: {record: $x}}
    """)
    tree = compile_inline(tmp_path, _root("""
sequence:
  children:
    - set: {key: tool, value: big_knife}
    - subtree: {tree: show, with: {x: "{tool}"}}
"""))
    _, context = run(tree)
    assert context.log == ["s:success:big_knife"]  # read in the parent's namespace


def test_names_are_stable_paths(tmp_path: Path) -> None:
    text = _root("""
sequence:
  children:
    - retry: {child: {scripted: {}}}
    - retry: {child: {scripted: {}}}
    - scripted: {name: final}
""")
    first = [b.name for b in compile_inline(tmp_path, text).root.iterate()]
    second = [b.name for b in compile_inline(tmp_path, text).root.iterate()]
    assert first == second == ["t/retry/scripted", "t/retry", "t/retry#2/scripted", "t/retry#2", "t/final", "t"]
