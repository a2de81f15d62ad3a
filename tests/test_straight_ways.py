"""The straight motions a resolver's plan relies on are checked as lines, not only at their
ends: the way in to a source's side grasp, and the cut down from over the first and the last
slice. Near the end of the reach every key pose has an IK solution while no arm motion goes
straight from one to the next (the placements are sweep cases, pour_sink 25 and cut_sink 5 of
seed 7, where the robot had stopped at the line's first waypoints)."""

from __future__ import annotations

from pathlib import Path

from cutpour.scenario_run import RunOptions, run_scenario


def _run(tmp_path: Path, text: str):  # noqa: ANN202
    path = tmp_path / "case.yaml"
    path.write_text(text)
    report, _, _ = run_scenario(str(path), RunOptions(out=tmp_path / "out"))
    return report


def test_a_source_is_taken_from_a_configuration_that_goes_straight_in(tmp_path: Path) -> None:
    """cup1 at the sink area's room end, 1.2 m from cup2: from the place chosen, the IK from
    where the left arm was put it over the way in in a configuration whose straight line in
    stopped at its first waypoint 4 mm short (three tries the same, then the right arm, blocked
    by the left). The resolver now follows that line and hands pick_up the configuration it
    found: the cup is taken at the first try and poured."""
    report = _run(tmp_path, """
name: far_source_at_the_sink
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  cup1: {type: cup, on: sink_area, at: [1.261028, -0.099723]}
  cup2: {type: cup, on: sink_area, at: [1.230038, 1.092659], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
""")
    assert report.expect["passed"], (report.expect, report.failures)
    assert not [f for f in report.failures if f["node"] == "pick_up"], report.failures


def test_a_cut_is_planned_from_where_the_knife_goes_straight_down(tmp_path: Path) -> None:
    """A weisswurst at the sink area turned 166 degrees: from the first place tried every
    slice's pose is reached, but over slice 2 no arm configuration went straight down (8.7 mm
    short at waypoint 2 of 4, then sawing, four times). The resolver now follows the cut down
    over the first and the last slice and chooses another arm or place when it stops."""
    report = _run(tmp_path, """
name: turned_weisswurst_at_the_sink
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: weisswurst, on: sink_area, at: [1.406641, 0.372324], yaw_deg: 165.614192}
  knife: {type: knife, on: sink_area, at: [1.33496, 0.621112], yaw_deg: 211.770717}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
""")
    assert report.expect["passed"], (report.expect, report.failures)
    assert not [f for f in report.failures if f["node"] in ("slice_down", "approach")], report.failures
