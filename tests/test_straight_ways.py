"""The straight motions a resolver's plan relies on are checked as lines, not only at their
ends: the way in to a source's side grasp, and the cut down from over the first and the last
slice; and a motion that can go neither straight nor over the top comes in level from beside
its goal, or swings to near it first, or follows a path a sampling planner found. Near the
end of the reach every key pose has an IK solution while no arm motion goes straight from one
to the next (the placements are sweep cases of seed 7, pour_sink 2 and 25, cut_sink 5, 22, 41 and 132,
cut_island 110, and of seed 1, pour_sink 29, where the robot had stopped).

Each test asserts the way the motion went. Where the point is one leaf's motion, it is
planned again from the state the run's robot was in as that leaf began (tests/states/, see
tests/planning_states.py), in a fraction of a second; the others run their case whole and
read the way from the trace."""

from __future__ import annotations

from pathlib import Path

from cutpour.running.scenario_run import RunOptions, run_scenario
from planning_states import first_motion, motions


def _run(tmp_path: Path, text: str):  # noqa: ANN202
    path = tmp_path / "case.yaml"
    path.write_text(text)
    report, _, _ = run_scenario(str(path), RunOptions(out=tmp_path / "out"))
    return report


#: Where the cut sweeps start the robot: bread_sink's place, and bread_island's.
AT_THE_SINK = "{xy: [0.73, 0.6], yaw_deg: 0}"
AT_THE_ISLAND = "{xy: [-0.3, 0.9], yaw_deg: 180}"


def _cut(tmp_path: Path, name: str, food: str, knife: str, base: str = AT_THE_SINK):  # noqa: ANN202
    """A cut of ``food`` with ``knife`` (flow-style YAML of each object), the robot where
    bread_sink puts it (or at ``base``): the run's report, its expect met."""
    report = _run(tmp_path, f"""
name: {name}
kitchen: kitchen
robot: {{base: {base}, torso: 0.2}}
objects:
  food: {food}
  knife: {knife}
task: {{tree: cut, with: {{object: food}}}}
expect: {{status: success, slices: {{min: 2}}, thickness_mm: {{min: 16, max: 24}}}}
""")
    assert report.expect["passed"], (report.expect, report.failures)
    return report


def test_a_source_is_taken_from_a_configuration_that_goes_straight_in() -> None:
    """cup1 at the sink area's room end, 1.2 m from cup2: from the place chosen, the IK from
    where the left arm was put it over the way in in a configuration whose straight line in
    stopped at its first waypoint 4 mm short (three tries the same, then the right arm, blocked
    by the left). The resolver now follows that line and hands pick_up the configuration it
    found: the cup is taken at the first try and poured."""
    went, _ = motions("far_source_at_the_sink", 2)  # planned again from where the run's robot was
    assert went == [("to the cup1", "JointMove"), ("reach the cup1", "Line")]  # and straight in from there


def test_a_cut_is_planned_from_where_the_knife_goes_straight_down() -> None:
    """A weisswurst at the sink area turned 166 degrees: from the first place tried every
    slice's pose is reached, but over slice 2 no arm configuration went straight down (8.7 mm
    short at waypoint 2 of 4, then sawing, four times). The resolver now follows the cut down
    over the first and the last slice and chooses another arm or place when it stops."""
    what, way, _ = first_motion("turned_weisswurst_at_the_sink")  # planned again from where the run's robot was as it began
    assert (what, way) == ("knife over slice 1", "AlongTheLine")


def test_a_knife_comes_in_level_to_a_slice_beside_the_holding_hand() -> None:
    """A weisswurst turned 136 degrees at the sink area, its knife 0.4 m away: the knife, lifted
    at the end of the arm's reach, could neither come down over slice 1 (it met the palm of
    the hand holding the weisswurst: "the knife would pass 45 mm into the left gripper palm")
    nor rise to go over the top (7 mm short). It now comes to 12 cm beside the slice at its
    height and in level from there."""
    what, way, _ = first_motion("knife_in_from_beside")  # planned again from where the run's robot was as it began
    assert (what, way) == ("knife over slice 1", "InFromTheSide")


def test_a_knife_swung_across_the_robot_comes_to_its_slice_from_nearer_the_robot() -> None:
    """Bread 0.26 m to the left of the robot, its big knife 0.8 m to the right: the knife,
    lifted at the end of the right arm's reach, swung in joint space round the far side of the
    bread, into the fingers of the hand holding it ("the knife would pass 30 mm into the left
    gripper r finger"), and no line reaches across (both ends near the end of the reach): nine
    tries failed. It now swings to 12 cm nearer the robot than slice 1 and comes in from there
    (cut_sink case 132 of seed 7)."""
    what, way, _ = first_motion("knife_swung_across")  # planned again from where the run's robot was as it began
    assert (what, way) == ("knife over slice 1", "Swing")


def test_a_knife_beside_the_fingers_holding_a_short_food_comes_down_on_a_sampled_path() -> None:
    """A weisswurst on the island, its knife 0.3 m to one side: slice 1 lies a few centimetres
    from the fingers holding it, and every straight, Cartesian and swung way of the knife
    there passed within 5 mm of them ("the knife would pass 21 mm into the left gripper l
    finger" on the straight joint move; nine tries). The sampling planner finds a path round
    them (cut_island case 110 of seed 7)."""
    what, way, _ = first_motion("knife_beside_the_fingers")  # planned again from where the run's robot was as it began
    assert (what, way) == ("knife over slice 1", "Sampled")


def test_the_knife_arm_in_the_way_of_the_holding_hand_is_parked_first(tmp_path: Path) -> None:
    """A weisswurst at the sink area with its knife 0.3 m to its left, taken with the right arm
    across the robot: the left hand coming to hold finds every configuration over the food
    through the right upper arm ("the left upper arm 54 mm into the right upper arm"). The
    tree parks the knife arm, knife in hand, and holds again (cut_sink case 22 of seed 7)."""
    report = _cut(tmp_path, "knife_arm_in_the_way",
                              "{type: weisswurst, on: sink_area, at: [1.435891, 0.678535], yaw_deg: 171.467541}",
                              "{type: knife, on: sink_area, at: [1.342099, 0.997609], yaw_deg: 187.64915}")
    holds = [f for f in report.failures if f["node"] == "hold"]
    assert [(f["path"], f["recovered_by"]) for f in holds] == [("cut/hold_the_food/hold/hold", "fallback")], \
        report.failures
    assert len(report.failures) == 1, report.failures


def test_a_knife_is_put_back_from_lower_when_no_way_down_from_higher() -> None:
    """Bread and its big knife at the sink area: the cut done, the knife goes back where it
    was, but from 15 cm over its place no arm configuration of the left arm went straight down
    (each put the left forearm into the held knife: "the left forearm 27 mm into the knife").
    `place` now tries from 8 and 4 cm over it too (cut_sink case 59 of seed 7)."""
    went, _ = motions("knife_put_back_from_lower", 2)  # planned again from where the run's robot was
    assert went == [("to above where the knife goes", "Swing"), ("put the knife down", "Line")]


def test_a_knife_whose_place_the_cut_food_lies_too_near_is_put_down_beside_it() -> None:
    """Bread at the sink area with its big knife beside it: after nine slices the loaf's end
    lies so near the knife's place that the blade coming down is held back 1.3 mm short,
    keeping its margin ("held back keeping clear: the knife is 6 mm from the food"), from every
    arm configuration. `place` puts it 5 cm beside its place instead (cut_sink case 149 of
    seed 7)."""
    went, leaf = motions("knife_put_down_beside", 2)  # planned again from where the run's robot was
    assert leaf.done == "the knife put down 5 cm beside where it was taken"
    assert went[1] == ("put the knife down", "Line")


def test_a_source_put_back_from_lower_is_lifted_off_to_where_it_came_down_from() -> None:
    """cup2 at the sink area's far edge is moved nearer, poured into, and cup1 put back where
    it was taken: from 15 cm over that place no configuration of the right arm goes straight
    down, so `place` brings it from lower, and the way back up was to the 15 cm the arm never
    came from ("retract: unreachable with the right arm (the only joint positions found put
    the right upper arm 84 mm into the sink_area)"). It now goes back up the way it came
    down (pour_sink case 2 of seed 7)."""
    went, _ = motions("source_put_back_from_lower", 3)  # planned again from where the run's robot was
    assert went == [("to above where the cup1 goes", "Swing"), ("put the cup1 down", "Line"), ("retract", "Line")]


def test_an_arm_that_put_a_cup_back_at_the_end_of_its_reach_parks_on_a_sampled_path() -> None:
    """cup1 near the sink area's end, 0.38 m in from its edge, poured into cup2 and put back where
    it was taken: from the hand low and far out beside it every straight and staged joint move
    to the park posture swept the fingers within 5 mm of the cup or of the worktop ("park right
    arm: the right gripper l finger tip would pass 5 mm from the cup1"). `park_arms` then
    follows a path the sampling planner found (pour_sink case 29 of seed 1)."""
    what, way, _ = first_motion("parked_on_a_sampled_path")  # planned again from where the run's robot was as it began
    assert (what, way) == ("park right arm", "Sampled")


