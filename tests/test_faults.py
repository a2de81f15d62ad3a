"""Fault injection: what each fault does to the world, that the trees recover from it, that
what cannot be recovered is reported truthfully, and that a wrong fault is an input error."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from cutpour.faces.cli import main
from cutpour.files.scenario import builtin_scenarios_dir
from shared_runs import by_scenario, scenario_run

FAULTS = builtin_scenarios_dir() / "faults"
ROOT = Path(__file__).resolve().parents[1]


def test_no_node_reads_the_fault_list() -> None:
    """The nodes find out from the world: nothing in nodes/ imports or names the faults."""
    for path in (ROOT / "nodes").glob("*.py"):
        tree = ast.parse(path.read_text())
        names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
        names |= {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
        modules = {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        words = {word for name in names for word in name.lower().split("_")}
        assert not words & {"fault", "faults", "injector", "faultinjector", "struck"}, path
        assert not any("fault" in m or "injector" in m for m in modules), path


FOUND = {
    "cut_slip": ("slice_down", "the knife slipped out of the right gripper", "retry"),
    "cut_knocked_away": ("slice_down", "the knife slipped out of the right gripper", "retry"),
    "cut_tough": ("slice_down", "slice 4: the bread is not cut, the blade stopped 15 mm above the board", "retry"),
    "pour_moved": ("pick_up", "the cup1 is not between the left fingers", "retry"),
    "pour_target_moved": ("tilt", "the cup2 is not where the cup1 was brought: 40 mm off", "retry"),
    "pour_unreachable": ("pick_up", "the left arm does not move: l_", "retry"),
    "cut_unreachable": ("approach", "the right arm does not move: r_", "retry"),
}


@pytest.mark.parametrize("name", by_scenario(*FOUND))
def test_each_fault_is_found_from_the_world_and_recovered(name: str) -> None:
    node, reason, recovered_by = FOUND[name]
    report, _, _, _ = scenario_run(name)
    assert report.status == "success" and report.expect["passed"], (report.failures, report.faults)
    assert report.faults and report.faults[0]["what"] != "never struck"
    # resolvers turn down sides an arm cannot pour from (and a fallback takes the next): the
    # fault is found by the first other failure, after it struck
    found = [f for f in report.failures if not f["type"].startswith("resolve_")]
    assert all(f["recovered_by"] for f in report.failures if f not in found)
    first = found[0]
    assert first["sim_time_s"] >= report.faults[0]["sim_time_s"]  # found out after it struck, not before
    assert first["node"] == node and first["reason"].startswith(reason) and first["recovered_by"] == recovered_by


@pytest.mark.parametrize("name", by_scenario("cut_slip"))
def test_the_cut_goes_on_from_the_slice_the_knife_slipped_on(name: str) -> None:
    report, trace, _, _ = scenario_run(name)
    slices = report.outcome["slices"]
    assert [s["slice"] for s in slices] == [f"bread_slice_{i}" for i in range(1, 10)]  # none skipped, none twice
    picked = [e for e in trace if e["node"].endswith("recover/fallback#2/pick_up/sequence/pick_up")
              and e["status"] == "SUCCESS"]
    assert len(picked) == 1  # the knife, picked up again from where it fell


@pytest.mark.parametrize("name", by_scenario("cut_knocked_away"))
def test_a_knife_knocked_out_of_reach_is_fetched_and_the_cut_goes_on(name: str) -> None:
    """Out of reach from where the robot stands, the knife is fetched: the food let go of, a
    drive to where the knife arm takes it, back, the food held again, the slices from the one
    it slipped on; the knife goes back to where it was first taken from."""
    report, trace, _, out = scenario_run(name)
    assert [s["slice"] for s in report.outcome["slices"]] == [f"bread_slice_{i}" for i in range(1, 10)]
    done = [e["node"].split("/")[-1] for e in trace if "/fetch_the_knife/" in e["node"] and e["status"] == "SUCCESS"
            and e["node"].split("/fetch_the_knife/")[1].count("/") == 0]
    assert done == ["release", "retract", "resolve_pick_up", "to_the_fallen_knife", "pick_up", "park_arms",
                    "back_to_the_food", "hold"]
    here = [f for f in report.failures if f["type"] == "pick_up"]
    assert here and all(f["recovered_by"] for f in here)  # it was tried from where the robot stood first
    stand = next(e for e in trace if e["node"].endswith("/resolve_pick_up") and e["status"] == "SUCCESS")
    assert "standing at" in stand["message"]
    states = np.load(out / "states.npz")
    knife, base = states["knife.pose"][:, :3], states["base"]
    assert knife[:, 1].max() > 1.8  # it was knocked 0.9 m along the island...
    fetch = [e["sim_time_s"] for e in trace if e["node"].endswith("/to_the_fallen_knife") and e["status"] == "SUCCESS"]
    assert abs(base[np.searchsorted(states["t"], fetch[0]), 1] - base[0, 1]) > 0.2  # ...and driven to
    assert np.linalg.norm(knife[-1, :2] - [-0.85, 1.25]) < 0.02  # put back where it was first taken from


@pytest.mark.parametrize("name", by_scenario("cut_tough"))
def test_a_tough_slice_is_sawn_through(name: str) -> None:
    report, trace, _, _ = scenario_run(name)
    sawn = [e for e in trace if e["node"].endswith("/saw/slice_down") and e["status"] == "SUCCESS"]
    assert len(sawn) == 1 and len(report.outcome["slices"]) == 9
    # the first stop is tried again (the retry), the second sawn through (the fallback)
    assert [f["recovered_by"] for f in report.failures] == ["retry", "fallback"] and report.retries == 1


@pytest.mark.parametrize("name", by_scenario("cut_missing"))
def test_an_unrecoverable_fault_fails_truthfully(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = FAULTS / "cut_missing.yaml"
    report, _, _, _ = scenario_run(name)
    assert report.status == "failure" and report.expect["passed"]
    assert [(f["node"], f["reason"], f["recovered_by"]) for f in report.failures] == [
        ("resolve_cut", "no bread in the scene", None), ("other_arm", "no bread in the scene", None),
        ("where_to_put_the_food", "no bread in the scene", None)]
    assert report.faults == [{"kind": "missing", "sim_time_s": 0.0, "what": "not in the scene", "object": "bread"}]
    assert main([str(path), "--out", str(tmp_path / "a")]) == 0, capsys.readouterr().out
    capsys.readouterr()
    assert main([str(path), "--no-expect", "--out", str(tmp_path / "b")]) == 1
    assert "no bread in the scene" in capsys.readouterr().out


@pytest.mark.parametrize("fault, message", [
    ("{kind: slipp, object: knife, at: {node: slice_down}}", "unknown kind 'slipp' (expected one of slip, tough,"),
    ("{kind: slipp, object: knife, at: {node: slice_down}}", "did you mean 'slip'?"),
    ("{kind: slip, objet: knife, at: {node: slice_down}}", "unknown key 'objet' (expected kind, object, at); did you"),
    ("{kind: slip, object: knif, at: {node: slice_down}}", "did you mean 'knife'?"),
    ("{kind: slip, object: knife, at: {node: slice_dwn}}", "did you mean 'slice_down'?"),
    ("{kind: slip, object: knife, at: {node: slice_down, time_s: 3}}", "give either `node`"),
    ("{kind: unreachable, arm: right, lasts: node}", "`lasts: node` needs"),
    ("{kind: tough, object: bread, short_mm: 2}", "short_mm"),
])
def test_a_wrong_fault_is_one_clear_message_and_exit_2(fault: str, message: str, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    text = (FAULTS / "cut_slip.yaml").read_text()
    start = text.index("faults:")
    end = text.index("expect:")
    path = tmp_path / "wrong.yaml"
    path.write_text(text[:start] + f"faults:\n  - {fault}\n" + text[end:])
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and message in err and f"{path}:" in err, err


def test_a_node_stuck_running_fails_at_its_timeout_and_is_reported(tmp_path: Path) -> None:
    """A wait that would run for 100 s inside a 2 s timeout: the timeout fails it, and the
    report names the timeout, the leaf it stopped, and that nothing recovered it."""
    from cutpour.language.compiler import compile_tree
    from cutpour.context import RunContext
    from cutpour.running.report import TreeShape, failures_from_trace
    from cutpour.running.runner import tick_tree

    tree_file = tmp_path / "stuck.yaml"
    tree_file.write_text("name: stuck\nroot:\n  timeout:\n    seconds: 2\n    child: {wait: {seconds: 100}}\n")
    tree = compile_tree(tree_file)
    result = tick_tree(tree, RunContext(), tick_seconds=0.1, max_seconds=10)
    assert result.status.name == "FAILURE" and result.sim_time_s < 2.5
    failures = failures_from_trace(result.trace, TreeShape.of(tree.root))
    assert len(failures) == 1 and failures[0]["path"] == "stuck" and failures[0]["recovered_by"] is None
    assert failures[0]["reason"].startswith("timed out after 2.") and "in wait" in failures[0]["reason"]


FAULT_SCENARIOS = sorted(p.stem for p in FAULTS.glob("*.yaml"))


@pytest.mark.parametrize("name", by_scenario(*FAULT_SCENARIOS))
def test_no_fault_touches_the_planners_model(name: str) -> None:
    """The nodes plan with a kinematic model of their own; after the run it still equals a
    fresh one (limits, velocities, joints, the URDF's frames): every fault acted on the world."""
    import numpy as np

    from cutpour.kinematics import RobotModel
    from shared_runs import MODELS

    report, _, _, _ = scenario_run(name)
    assert report.faults and report.expect["passed"]
    fresh = RobotModel.pr2()
    assert len(MODELS[name]) == 2  # the world's, and the planner's own
    for model in MODELS[name]:
        assert model.joint_names == fresh.joint_names
        for attribute in ("lower", "upper", "velocity_limit"):
            assert np.array_equal(getattr(model, attribute), getattr(fresh, attribute)), attribute
        for i in range(len(fresh.model.frames)):
            assert model.model.frames[i].name == fresh.model.frames[i].name
            assert model.model.frames[i].placement.isApprox(fresh.model.frames[i].placement)


def test_the_nodes_see_the_world_only_through_its_interface() -> None:
    """What the nodes are handed senses and acts; the world's record of cuts and bead
    transfers, its bodies and its kinematic model are not part of it."""
    from cutpour.world.interface import SimulatedRobot

    public = {n for n in dir(SimulatedRobot) if not n.startswith("_")}
    assert public == {"time", "base", "joint_positions", "visible", "perceive", "detect", "holding", "gripper_opening", "wrist_force",
                      "beads_seen", "execute", "drive", "stop", "moving", "grasp", "release"}
    for path in (ROOT / "nodes").glob("*.py"):
        text = path.read_text()
        for internal in ("world.objects", "world.kinematics", "world.cuts", "world.transfers", "world.grasps",
                         "world.object_pose", "world.positions", "._world"):
            assert internal not in text, (path.name, internal)
