"""Property: whatever a caller or a plug-in hands cutpour, it answers with a result or with one
clear refusal, never with a bug of its own: the Python API's arguments, a plug-in leaf's
``update()`` answer, and a run's folder damaged before ``bt-run view`` reads it."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from py_trees.common import Status

from cutpour.faces.cli import main
from cutpour.language.compiler import TreeLibrary, compile_tree
from cutpour.errors import InputError
from cutpour.nodes import BadStatus, Leaf, leaf_type
from cutpour.language.nodes_registry import default_registry
from cutpour.running.runner import tick_tree
from cutpour.context import RunContext
from shared_runs import by_scenario, scenario_run

ODD_VALUES = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12), st.floats(allow_nan=True),
                       st.text(max_size=8), st.lists(st.integers(), max_size=2), st.just(math.inf))


@settings(max_examples=150, deadline=None)
@given(seed=ODD_VALUES, max_seconds=ODD_VALUES)
def test_run_options_take_a_seed_and_a_budget_or_refuse_them(seed: object, max_seconds: object) -> None:
    from cutpour.running.scenario_run import RunOptions

    try:
        options = RunOptions(seed=seed, max_seconds=max_seconds)
    except InputError as refused:
        assert str(refused).startswith(("seed: ", "max_seconds: "))
        return
    assert seed is None or (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0)
    assert isinstance(options.max_seconds, float) and math.isfinite(options.max_seconds) and options.max_seconds > 0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases=ODD_VALUES, seed=ODD_VALUES)
def test_a_sweep_takes_a_count_and_a_seed_or_refuses_them(cases: object, seed: object) -> None:
    from cutpour.running.sweeping import dry_run

    try:
        first = next(iter(dry_run("cut_island", cases=cases, seed=seed)), None)
    except InputError as refused:
        assert str(refused).startswith(("cases: ", "seed: "))
        return
    assert isinstance(cases, int) or cases is None
    assert first is None or first["id"] == 0


class Answering(Leaf):
    """A plug-in-like leaf whose update() answers whatever the test hands it."""

    NODE_TYPE = "answering"
    ANSWER: object = Status.SUCCESS

    def update(self):
        return type(self).ANSWER


@settings(max_examples=80, deadline=None)
@given(answer=st.one_of(ODD_VALUES, st.sampled_from(list(Status)), st.sampled_from(["SUCCESS", "RUNNING"])))
def test_a_leaf_that_answers_no_status_is_a_bug_named_at_once(answer: object, tmp_path_factory) -> None:
    registry = default_registry(plugins=False)
    registry.register(leaf_type(Answering, origin="plug-in 'odd' of odd-nodes 1.0"))
    folder = tmp_path_factory.mktemp("tree")
    (folder / "t.yaml").write_text("name: t\nroot: {sequence: {children: [{answering: {}}]}}\n")
    tree = compile_tree(folder / "t.yaml", {}, registry=registry, library=TreeLibrary([folder]))
    Answering.ANSWER = answer
    try:
        result = tick_tree(tree, RunContext(), max_seconds=0.2)
    except BadStatus as bug:
        assert not isinstance(answer, Status) and bug.cutpour_node == "t/answering"
        assert f"update() returned {answer!r}" in str(bug)
        return
    assert isinstance(answer, Status) and answer != Status.INVALID or result.status == Status.INVALID


def _damage(folder: Path, name: str, how: str, where: float, junk: bytes) -> None:
    path = folder / name
    data = path.read_bytes()
    at = int(where * len(data))
    if how == "cut":
        path.write_bytes(data[:at])
    elif how == "junk":
        path.write_bytes(data[:at] + junk + data[at + len(junk):])
    elif how == "empty":
        path.write_bytes(b"")
    else:
        path.unlink()


@pytest.mark.parametrize("name", by_scenario("bread_island"))
def test_bt_run_view_of_a_damaged_run_answers_or_says_what_is_wrong(name: str, tmp_path: Path) -> None:
    _, _, _, out = scenario_run(name)

    @settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(file=st.sampled_from(["report.json", "trace.jsonl", "tree.json", "states.npz"]),
           how=st.sampled_from(["cut", "junk", "empty", "gone"]), where=st.floats(0.0, 1.0),
           junk=st.binary(min_size=1, max_size=12))
    def damaged(file: str, how: str, where: float, junk: bytes) -> None:
        copy = tmp_path / "run"
        shutil.rmtree(copy, ignore_errors=True)
        shutil.copytree(out, copy)
        (copy / "view.html").unlink(missing_ok=True)
        _damage(copy, file, how, where, junk)
        code = main(["view", str(copy)])
        assert code in (0, 2)
        if code == 0:
            assert (copy / "view.html").is_file()

    damaged()
    # and an undamaged copy still draws, with the report it has
    copy = tmp_path / "whole"
    shutil.copytree(out, copy)
    assert main(["view", str(copy)]) == 0
    assert json.loads((copy / "report.json").read_text())["scenario"] in (copy / "view.html").read_text()
