"""Plug-ins as a third party ships them: distributions with a ``cutpour.nodes`` entry point,
found on the path. A plug-in's bug is exit 3 with a report; one that fails to load is one
warning naming it, and every other command goes on working; a clash names both."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cutpour.files.scenario import builtin_scenarios_dir

BEEP = '''
from py_trees.common import Status
from cutpour.nodes import Leaf, leaf_type
from cutpour.language.registry import Param


class Beep(Leaf):
    """Succeed, or raise when told to (a plug-in with a bug)."""

    NODE_TYPE = "beep"
    PARAMS = (Param("crash", "bool", False, "raise in update"),)

    def update(self):
        if self.value("crash"):
            raise ZeroDivisionError("beep crashed")
        return Status.SUCCESS


def register(registry):
    registry.register(leaf_type(Beep))
'''


def _distribution(site: Path, name: str, module: str, source: str | None, entry: str = "nodes") -> None:
    """A distribution ``name`` 1.0 whose entry point ``entry`` registers ``module``'s nodes."""
    info = site / f"{name.replace('-', '_')}-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[cutpour.nodes]\n{entry} = {module}:register\n")
    if source is not None:
        (site / f"{module}.py").write_text(source)


def _bt_run(site: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run([sys.executable, "-m", "cutpour.faces.cli", *args], capture_output=True, text=True, cwd=cwd,
                          env=env)


@pytest.fixture
def site(tmp_path: Path) -> Path:
    folder = tmp_path / "site"
    folder.mkdir()
    return folder


def _scenario(tmp_path: Path, root: str) -> Path:
    (tmp_path / "beeping.yaml").write_text(f"name: beeping\nroot: {root}\n")
    text = (builtin_scenarios_dir() / "weisswurst_island.yaml").read_text()
    start = text.index("task:")
    end = text.index("\n", start)
    path = tmp_path / "s.yaml"
    path.write_text(text[:start] + "task: {tree: beeping.yaml}" + text[end:].replace("slices: {min: 2}", "")
                    .replace("thickness_mm: {min: 16, max: 24}", ""))
    return path


def test_a_plugin_that_raises_is_exit_3_with_a_report(site: Path, tmp_path: Path) -> None:
    _distribution(site, "beep-nodes", "beep_nodes", BEEP)
    scenario = _scenario(tmp_path, "{sequence: {children: [{beep: {}}, {beep: {crash: true}}]}}")
    ran = _bt_run(site, str(scenario), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert ran.returncode == 3 and "Traceback" not in ran.stderr + ran.stdout, ran.stderr
    assert ran.stderr.startswith("bt-run: internal error in node beeping/beep#2: beep crashed (a bug in plug-in "
                                 "'nodes' of beep-nodes 1.0; the traceback is in "), ran.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["status"] == "error" and report["error"]["exception"] == "ZeroDivisionError"
    assert "ZeroDivisionError: beep crashed" in (tmp_path / "out" / "error.txt").read_text()


def test_a_plugin_that_fails_to_load_breaks_nothing_else(site: Path, tmp_path: Path) -> None:
    _distribution(site, "beep-nodes", "beep_nodes", BEEP)
    _distribution(site, "broken-nodes", "no_such_module", None, entry="broken")
    warning = ("bt-run: warning: plug-in 'broken' of broken-nodes 1.0 failed to load: ModuleNotFoundError: "
               "No module named 'no_such_module'")
    ran = _bt_run(site, "weisswurst_island", "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert ran.returncode == 0 and ran.stderr.count(warning) == 1, ran.stderr
    tree = tmp_path / "t.yaml"
    tree.write_text("name: t\nroot: {sequence: {children: [{beep: {}}, {bep: {}}]}}\n")
    ran = _bt_run(site, "validate", str(tree), cwd=tmp_path)
    assert ran.returncode == 2
    assert ("unknown node type 'bep'; plug-in 'broken' of broken-nodes 1.0 failed to load: ModuleNotFoundError"
            in ran.stderr) and "did you mean 'beep'?" in ran.stderr
    assert _bt_run(site, "nodes", cwd=tmp_path).stdout.count("beep  [leaf]") == 1  # the working one is there


def test_two_plugins_with_one_name_name_both_distributions(site: Path, tmp_path: Path) -> None:
    _distribution(site, "alpha-nodes", "alpha_nodes", BEEP, entry="a")
    _distribution(site, "beta-nodes", "beta_nodes", BEEP, entry="b")
    ran = _bt_run(site, "nodes", cwd=tmp_path)
    assert ran.returncode == 0
    assert ("plug-in 'b' of beta-nodes 1.0 failed to load: CutpourError: node type 'beep' of plug-in 'b' of "
            "beta-nodes 1.0 is already registered by plug-in 'a' of alpha-nodes 1.0") in ran.stderr


MISBEHAVING = '''
import sys
from py_trees.common import Status
from cutpour.nodes import Leaf, leaf_type
from cutpour.language.registry import Param


class Odd(Leaf):
    """A plug-in leaf that misbehaves as it is told."""

    NODE_TYPE = "odd"
    PARAMS = (Param("how", "str", "fine", "what goes wrong"),)

    def __init__(self, name, params, namespace=""):
        super().__init__(name, params, namespace)
        if params["how"] == "init":
            raise RuntimeError("odd cannot be built")

    def setup(self, **kwargs):
        super().setup(**kwargs)
        if self.params["how"] == "setup":
            raise RuntimeError("odd cannot set up")

    def update(self):
        how = self.params["how"]
        if how == "exit":
            sys.exit(0)
        return {"text": "SUCCESS", "none": None, "truth": True}.get(how, Status.SUCCESS)


def register(registry):
    registry.register(leaf_type(Odd))
'''


@pytest.mark.parametrize("how, says", [
    ("text", "update() returned 'SUCCESS' (str), not a py_trees.common.Status"),
    ("none", "update() returned None (NoneType), not a py_trees.common.Status"),
    ("truth", "update() returned True (bool), not a py_trees.common.Status"),
    ("setup", "odd cannot set up"),
    ("exit", "update() called sys.exit(0)"),
])
def test_a_plugin_leaf_that_misbehaves_is_blamed_with_a_report(how: str, says: str, site: Path, tmp_path: Path) -> None:
    """Exit 3, the plug-in named, report.json with status error, however it misbehaves: a
    status that is not one, a setup that raises, a sys.exit() (which had ended bt-run with 0)."""
    _distribution(site, "odd-nodes", "odd_nodes", MISBEHAVING)
    scenario = _scenario(tmp_path, f"{{sequence: {{children: [{{odd: {{}}}}, {{odd: {{how: {how}}}}}]}}}}")
    ran = _bt_run(site, str(scenario), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert ran.returncode == 3 and "Traceback" not in ran.stderr + ran.stdout, ran.stderr
    assert ran.stderr.startswith("bt-run: internal error in node beeping/odd#2: ") and says in ran.stderr, ran.stderr
    assert "(a bug in plug-in 'nodes' of odd-nodes 1.0;" in ran.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["status"] == "error" and says in report["error"]["message"]
    assert report["error"]["node"] == "beeping/odd#2"


def test_a_plugin_leaf_that_cannot_be_built_is_named_where_it_is_used(site: Path, tmp_path: Path) -> None:
    _distribution(site, "odd-nodes", "odd_nodes", MISBEHAVING)
    scenario = _scenario(tmp_path, "{sequence: {children: [{odd: {}}, {odd: {how: init}}]}}")
    for command in ([str(scenario), "--out", str(tmp_path / "out")], ["validate", str(scenario)]):
        ran = _bt_run(site, *command, cwd=tmp_path)
        assert ran.returncode == 2 and "Traceback" not in ran.stderr + ran.stdout, ran.stderr
        assert ran.stderr.startswith("beeping.yaml:2:") and "cannot build odd: plug-in 'nodes' of odd-nodes " \
            "1.0 raised RuntimeError: odd cannot be built (a bug in that plug-in)" in ran.stderr, ran.stderr


def test_a_leaf_that_writes_what_it_did_not_declare_is_found_where_it_writes() -> None:
    """A leaf declares the type of each key it writes (OUTPUT_TYPES): a write of anything else
    is the leaf's bug, raised where it happens with what was written; a type declared for a key
    it does not write is refused when the class is made."""
    from cutpour.nodes import Leaf
    from cutpour.plans import Stand

    class Resolver(Leaf):
        NODE_TYPE = "where_to"
        OUTPUTS = ("where",)
        OUTPUT_TYPES = {"where": "stand"}

        def update(self):  # noqa: ANN202
            raise NotImplementedError

    leaf = Resolver("where_to", {})
    leaf.write("where", Stand.of(0.5, 0.5, 0.0))
    assert leaf.blackboard.get(leaf.output_path("where")) == Stand.of(0.5, 0.5, 0.0)
    with pytest.raises(TypeError, match=r"where_to writes 'where' as stand, not 5 \(wrong type\)"):
        leaf.write("where", 5)
    with pytest.raises(TypeError, match="OUTPUT_TYPES names keys it does not write: elsewhere"):
        type("Wrong", (Leaf,), {"NODE_TYPE": "wrong", "OUTPUTS": ("where",), "OUTPUT_TYPES": {"elsewhere": "stand"}})
