"""Every scenario in scenarios/ runs headless and meets its expect block; reports tell the truth."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from cutpour.faces.cli import main
from cutpour.running.scenario_run import RunOptions, run_scenario
from cutpour.files.scenario import builtin_scenarios_dir
from shared_runs import SCENARIOS, by_scenario, scenario_run

@pytest.mark.parametrize("name", by_scenario(*(p.stem for p in SCENARIOS)))
def test_no_leaf_thinks_more_than_a_tick_s_steps_in_a_tick(name: str) -> None:
    """In every shipped run, each leaf that thinks over ticks took at most STEPS_PER_TICK
    steps in a tick (a tilt's, within its tick, are not bounded); the report's steps are its
    leaves' and the trace's."""
    from cutpour.planning.thinking import STEPS_PER_TICK

    report, trace, loaded, _ = scenario_run(name)
    within_a_tick = {b.name for b in loaded.tree.root.iterate() if getattr(b, "THINKS_WITHIN_A_TICK", False)}
    by_node = report.thinking["by_node"]
    over = {node: cost["most_in_a_tick"] for node, cost in by_node.items()
            if node not in within_a_tick and cost["most_in_a_tick"] > STEPS_PER_TICK}
    assert not over
    assert report.thinking["steps"] == sum(cost["steps"] for cost in by_node.values())
    spans = {(e["node"], tuple(span)) for e in trace for span in e.get("thought", ())}
    assert sum(steps for _, (_, _, steps) in spans) == report.thinking["steps"]


@pytest.mark.parametrize("name", by_scenario(*(p.stem for p in SCENARIOS)))
def test_scenario_meets_its_expect_block(name: str) -> None:
    report, trace, loaded, out = scenario_run(name)
    assert report.expect["passed"], report.expect
    data = json.loads((out / "report.json").read_text())
    assert data["scenario"] == loaded.scenario.name and data["status"] == report.status
    assert len((out / "trace.jsonl").read_text().splitlines()) == len(trace)
    expect = loaded.scenario.expect
    if expect and expect.slices:
        slices = data["outcome"]["slices"]
        assert expect.slices.min is None or len(slices) >= expect.slices.min
        assert expect.slices.max is None or len(slices) <= expect.slices.max
        # the slices are real bodies of the planned thickness, measured from the split
        low, high = ((expect.thickness_mm.min or 0) / 1000, (expect.thickness_mm.max or 1e9) / 1000) \
            if expect.thickness_mm else (0.016, 0.024)
        assert all(low <= s["thickness_m"] <= high for s in slices)
    if loaded.scenario.expect and loaded.scenario.expect.poured:
        pours = data["outcome"]["pours"]  # counted from the world's record of the beads, one per source
        assert pours and len({p["source"] for p in pours}) == len(pours)
        for pour in pours:
            assert pour["particles"] > 0 and pour["target"] in loaded.scenario.objects
            assert pour["in_target"] + pour["spilled"] + pour["in_source"] == pytest.approx(1.0)
            assert pour["in_target"] >= loaded.scenario.expect.poured.min
            arrived = sum(t["beads"] for t in pour["transfers"] if t["to"] == pour["target"])
            assert arrived >= round(pour["in_target"] * pour["particles"])  # each arrival is on the record


@pytest.mark.parametrize("name", by_scenario("bread_island"))
def test_bread_island_cuts_nine_slices_of_20_mm(name: str) -> None:
    """Nine: a tenth would bring the blade within the safety margin of the holding fingers."""
    report, trace, _, _ = scenario_run(name)
    slices = report.outcome["slices"]
    assert report.status == "success" and len(slices) == 9
    assert [s["slice"] for s in slices] == [f"bread_slice_{i}" for i in range(1, 10)]
    assert all(0.016 <= s["thickness_m"] <= 0.024 for s in slices)
    down = [e for e in trace if e["node"].endswith("/slice_down") and e["status"] == "SUCCESS"]
    assert len(down) == 9


@pytest.mark.parametrize("name", by_scenario("bread_island"))
def test_the_held_loaf_is_where_the_planner_thinks_as_slices_come_off_it(name: str) -> None:
    """The planner's model puts the held loaf where the piece that is left is (shorter, its
    centre nearer the hand), not where the whole loaf was: nothing in it touches its slices."""
    import numpy as np
    import pinocchio as pin

    from cutpour.nodes.base import HeldThing

    *_, out = scenario_run(name)
    with np.load(out / "states.npz") as states:
        assert np.nanmin(states["clearance"]) > 0.0
    grip = HeldThing("bread", pin.SE3(np.eye(3), np.array([0.08, 0.0, 0.0])), np.array([0.15, 0.05, 0.04]))
    # the gripper at x = -0.08 of the loaf: 2 cm cut off the +x end moves the centre 1 cm towards it
    left = grip.shortened(np.array([0.14, 0.05, 0.04]))
    assert np.allclose(left.in_gripper.inverse().translation, [-0.07, 0.0, 0.0]) and left.half[0] == 0.14
    assert grip.shortened(grip.half) is grip


def test_a_wrong_scenario_exits_2_and_a_failed_expect_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text((builtin_scenarios_dir() / "weisswurst_island.yaml").read_text().replace("on: island", "on: iland"))
    assert main([str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'island'?" in err and "Traceback" not in err
    strict = tmp_path / "strict.yaml"
    strict.write_text((builtin_scenarios_dir() / "weisswurst_island.yaml").read_text()
                      .replace("slices: {min: 2}", "slices: {min: 5}"))
    assert main([str(strict), "--out", str(tmp_path / "s")]) == 1
    out = capsys.readouterr().out
    assert "FAIL slices.min: expected 5.0, got 2.0" in out and "expect: NOT met" in out
    assert main([str(strict), "--no-expect", "--out", str(tmp_path / "s")]) == 0  # the task itself succeeded


def _before_it_moves(report) -> None:
    """The run ended while the robot only thought: no motion ever ran (the clearance is
    measured over each), and its simulated time is the thinking's (the ticks it waited for its
    planners)."""
    assert not report.clearance["motions"], "the robot moved"  # measured over every motion that ran
    assert report.thinking["steps"] > 0
    assert report.sim_time_s == pytest.approx(report.thinking["waited_s"], abs=0.04)


def test_a_cut_no_place_reaches_fails_before_the_robot_moves(tmp_path: Path) -> None:
    """The same for a food that cannot be picked up (a carrot, as tests/objects describes it):
    the cut fails before the robot moves, saying what is out of reach from where."""
    centre = tmp_path / "centre.yaml"
    objects = Path(__file__).parent / "objects"
    centre.write_text((builtin_scenarios_dir() / "weisswurst_island.yaml").read_text()
                      .replace("weisswurst: {type: weisswurst, on: island, at: [-0.92, 0.88]",
                               "weisswurst: {type: carrot, on: island, at: [-1.13, 0.9]")
                      .replace("kitchen: kitchen", f"kitchen: kitchen\nobject_dirs: [{objects}]"))
    report, _, _ = run_scenario(str(centre), RunOptions(out=tmp_path / "out"))
    assert report.status == "failure", report.failures
    _before_it_moves(report)
    reasons = [f["reason"] for f in report.failures if f["node"] == "other_arm"]
    assert any("and from no place to stand along the worktop" in r for r in reasons), report.failures
    assert any(re.search(r"where it comes closest, \[-?\d+\.\d\d, -?\d+\.\d\d\], the weisswurst is 0\.\d\d m "
                         r"from a shoulder; an arm reaches 0\.85 m", r) for r in reasons), reasons
    assert report.failures[-1]["reason"] == "the weisswurst cannot be picked up to be put nearer", report.failures


def test_a_missing_tool_is_a_clear_failure(tmp_path: Path) -> None:
    bare = tmp_path / "bare.yaml"
    text = (builtin_scenarios_dir() / "weisswurst_island.yaml").read_text()
    bare.write_text("\n".join(ln for ln in text.splitlines() if "type: knife" not in ln) + "\n")
    report, _, _ = run_scenario(str(bare), RunOptions(out=tmp_path))
    assert report.status == "failure"
    assert report.failures[0]["reason"] == "no knife in the scene to cut the weisswurst with"


@pytest.mark.parametrize("yaw", [33.0, 141.0, -100.0])
def test_a_new_food_without_poses_is_cut_at_a_yaw_the_arms_allow(yaw: float, tmp_path: Path) -> None:
    scenario = tmp_path / "carrot.yaml"
    objects = Path(__file__).parent / "objects"
    scenario.write_text(f"""
name: carrot_{int(yaw) % 360}
kitchen: kitchen
robot: {{base: {{xy: [-0.3, 0.9], yaw_deg: 180}}}}
objects:
  carrot: {{type: carrot, on: island, at: [-0.92, 0.9], yaw_deg: {yaw}}}
  knife: {{type: knife, on: island, at: [-0.85, 1.22], yaw_deg: 10}}
object_dirs: [{objects}]
task: {{tree: cut, with: {{object: carrot}}}}
expect: {{status: success, slices: {{min: 3}}, thickness_mm: {{min: 16, max: 24}}}}
""")
    report, _, _ = run_scenario(str(scenario), RunOptions(out=tmp_path / "out"))
    # turned 33 degrees, the first arms tried would meet over the carrot: the resolver finds
    # that before the robot moves and takes another end, arm or place
    assert report.expect["passed"], (report.expect, report.failures)


@pytest.mark.parametrize("name", by_scenario("pour_front"))
def test_every_run_records_its_states_for_a_replay(name: str) -> None:
    """states.npz (docs/states.md): every tick, every joint, every object while it exists,
    what each gripper holds, the beads in each container."""
    import numpy as np

    report, trace, loaded, out = scenario_run(name)
    states = np.load(out / "states.npz")
    ticks = report.ticks
    assert states["t"].shape == (ticks,) and states["q"].shape == (ticks, len(states["joint_names"]))
    assert {"torso_lift_joint", "r_gripper_l_finger_joint", "l_gripper_r_finger_tip_joint"} <= set(states["joint_names"])
    assert states["base"].shape == (ticks, 3) and states["held"].shape == (ticks, 2)
    names = list(states["object_names"])
    assert names == ["cup1", "cup2"]
    held = states["held"][:, 1]  # the left gripper (pour_front pours with it)
    assert set(held) == {-1, names.index("cup1")}  # it takes cup1, then puts it back
    assert set(states["held"][:, 0]) == {-1}
    assert states["cup1.pose"].shape == (ticks, 7) and not np.isnan(states["cup1.pose"]).any()
    total = states["cup1.beads"] + states["cup2.beads"]
    assert total[0] == 60 and states["cup2.beads"][-1] >= 54 and (total <= 60).all()


def test_the_replay_check_finds_a_robot_inside_the_furniture(tmp_path: Path) -> None:
    """cutpour.running.replay, independent of the planner: the parked robot where bread_island puts it
    touches nothing; the same robot moved into the island is found inside it."""
    import numpy as np

    from cutpour.running.replay import replay

    _, _, loaded = run_scenario("bread_island", RunOptions(out=tmp_path / "run", max_seconds=0.1))
    states = dict(np.load(tmp_path / "run" / "states.npz"))
    np.savez(tmp_path / "parked.npz", **states)
    assert replay(tmp_path / "parked.npz", loaded.kitchen).frames == 0
    states["base"] = states["base"] + np.array([-0.6, 0.0, 0.0])  # 0.6 m further: into the island
    np.savez(tmp_path / "inside.npz", **states)
    found = replay(tmp_path / "inside.npz", loaded.kitchen).as_row()
    assert found["frames"] == len(states["t"]) and found["deepest_mm"] > 100 and found["into"] == "island"


@pytest.mark.parametrize("name", by_scenario(*(p.stem for p in SCENARIOS)))
def test_no_motion_passes_through_anything(name: str) -> None:
    """Every shipped scenario's states.npz replayed in PyBullet (cutpour.running.replay, its own contact
    rules): no robot link and no held object goes more than 5 mm into anything not allowed.
    report.json gives the least clearance per motion and for the run, measured as states.npz's
    per tick (cutpour.running.clearance), and no tick comes under the safety margin."""
    import numpy as np

    from cutpour.kinematics.collision import SAFETY_MARGIN_M
    from cutpour.running.replay import PENETRATION_M, replay

    report, _, loaded, out = scenario_run(name)
    result = replay(out / "states.npz", loaded.kitchen)
    assert result.frames == 0, result.as_row()
    assert result.deepest[0] <= PENETRATION_M
    states = np.load(out / "states.npz")
    assert states["clearance"].shape == states["t"].shape
    assert len(states["object_shapes"]) == len(states["object_names"])
    clearance = json.loads((out / "report.json").read_text())["clearance"]
    assert set(clearance) == {"least_m", "between", "node", "range_m", "motions"}
    if report.ticks > 1:
        assert clearance["motions"], "no motion leaf reported its clearance"
    if clearance["least_m"] is not None:
        assert clearance["least_m"] >= SAFETY_MARGIN_M - 0.0005  # what the plan kept
        assert clearance["node"] in clearance["motions"]
    # one clearance: the report's least is the least of the states' ticks, between the same pair
    measured = states["clearance"]
    named = np.array([bool(a) for a, _ in states["clearance_between"]])
    if named.any():
        tick = int(np.nanargmin(np.where(named, measured, np.inf)))
        assert clearance["least_m"] == pytest.approx(measured[tick], abs=1e-4)
        assert clearance["between"] == list(states["clearance_between"][tick])
        # no tick under the safety margin, whatever moved or stood still
        assert measured[tick] >= SAFETY_MARGIN_M - 0.0005, (states["t"][tick], list(states["clearance_between"][tick]))
    else:
        assert clearance["least_m"] is None


def test_a_knife_out_of_reach_from_everywhere_is_what_the_run_blames(tmp_path: Path) -> None:
    """A table too deep to reach across, the loaf at its edge, the knife in its middle: putting
    the loaf nearer an edge would not help, and the last failure says the knife is the trouble
    (it had said there was no free spot for the bread)."""
    (tmp_path / "wide.yaml").write_text("name: wide\nfloor: {x: [-4.0, 1.8], y: [-1.5, 3.3]}\n"
                                        "surfaces:\n  table: {center: [-1.6, 0.9], size: [2.6, 2.2], height: 0.90}\n")
    path = tmp_path / "knife_far.yaml"
    path.write_text("name: knife_far\nkitchen: wide.yaml\nrobot: {base: {xy: [0.35, 0.9], yaw_deg: 180}, torso: 0.2}\n"
                    "objects:\n  bread: {type: bread, on: table, at: [-0.55, 0.9], yaw_deg: 90}\n"
                    "  knife: {type: big_knife, on: table, at: [-1.6, 0.9], yaw_deg: 0}\n"
                    "task: {tree: cut, with: {object: bread}}\n")
    report, _, _ = run_scenario(str(path), RunOptions(out=tmp_path / "out"))
    assert report.status == "failure"
    _before_it_moves(report)
    last = report.failures[-1]
    assert last["node"] == "where_to_put_the_food" and not last["recovered_by"]
    assert last["reason"].startswith("the knife is out of reach from every place to stand at its worktop")
    assert "moving the bread nearer an edge would not help" in last["reason"]
