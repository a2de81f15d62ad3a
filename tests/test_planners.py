"""The planners on their own (cutpour.planning), each on a scenario's planning state with no
simulator: where to stand, where to take a thing from, the arm planner's ways, and what-ifs
that leave the state they were made from as it was. Each test plans in milliseconds."""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import PR2_GRIPPER_FRAMES, FrameTask, RobotModel, joint_motion
from cutpour.kinematics.reproducible import matmul, norm
from cutpour.nodes.pouring import FEEL_LEAD_DEG
from cutpour.planning.arm import (SIDE_IN_M, SWING_OVER_M, VIA_HEIGHT_M, WAYS, AlongTheLine, ArmPlanner, Carrying,
                                  InFromTheSide, Move, OverTheTop)
from cutpour.planning.cut import CutSearch
from cutpour.planning.failure import NodeFailure
from cutpour.planning.poses import down_pose, level_axes
from cutpour.planning.pour import PourSearch
from cutpour.planning.pour_geometry import PourAsk
from cutpour.planning.pour_shape import emptying_angle_deg, flow_angle_deg
from cutpour.planning.retreat import RETRACT_ASIDE_M, plan_retreat, retreat_ways
from cutpour.planning.standing import SHOULDER_REACH_M, STAND_OFF_M, from_shoulders, stand_candidates
from cutpour.planning.state import PlanningState, scenario_state
from cutpour.planning.take import where_to_take
from cutpour.files.scenario import load_scenario

FRAME = PR2_GRIPPER_FRAMES["right"]


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.pr2()


def _state(robot: RobotModel, name: str, kitchen_changes: dict | None = None, **at: list[float]) -> PlanningState:
    """Scenario ``name``'s state as it begins, objects moved to ``at`` (name: [x, y]), the
    island changed by ``kitchen_changes``."""
    loaded = load_scenario(name)
    objects = {key: placed.model_copy(update={"at": at[key]}) if key in at else placed
               for key, placed in loaded.scenario.objects.items()}
    kitchen = loaded.kitchen
    if kitchen_changes:
        surfaces = dict(kitchen.surfaces)
        surfaces["island"] = surfaces["island"].model_copy(update=kitchen_changes)
        kitchen = kitchen.model_copy(update={"surfaces": surfaces})
    return scenario_state(loaded.scenario.model_copy(update={"objects": objects}), kitchen, loaded.knowledge, robot)


# -- where to take a thing ------------------------------------------------------------------------


def test_a_knife_in_reach_is_taken_from_where_the_robot_stands(robot) -> None:
    state = _state(robot, "bread_island")
    place = where_to_take(state, "right", state.senses.perceive("knife"))
    assert place.here and np.allclose(place.stand, state.here())


def test_a_knife_beyond_the_near_edge_s_reach_is_taken_from_the_far_edge(robot) -> None:
    """The island is 0.9 m deep: a knife 0.52 m in from the edge the robot faces is out of the
    right arm's reach there, within it from the far edge (facing it, the knife nearest)."""
    state = _state(robot, "bread_island", knife=[-1.2, 1.25])
    place = where_to_take(state, "right", state.senses.perceive("knife"))
    x, y, yaw = place.stand
    island = state.kitchen.surfaces["island"]
    assert not place.here
    assert x == pytest.approx(island.center[0] - island.size[0] / 2 - STAND_OFF_M) and yaw == pytest.approx(0.0)
    assert from_shoulders(state, place.stand, state.senses.detect("knife").translation, "right") <= SHOULDER_REACH_M


def test_a_knife_out_of_reach_from_everywhere_says_how_far_it_is_where_it_comes_closest(robot) -> None:
    """On an island 1.7 m deep whose far side the room leaves no floor at, a knife in its
    middle is out of reach from every place: the answer says so, before anything moves."""
    state = _state(robot, "bread_island", {"size": (1.7, 2.2), "center": (-1.53, 0.9)}, knife=[-1.53, 0.9])
    with pytest.raises(NodeFailure) as failure:
        where_to_take(state, "right", state.senses.perceive("knife"))
    words = str(failure.value)
    assert words.startswith("the right arm cannot reach the way to the knife (")
    assert "from no place to stand along the worktop (where it comes closest" in words
    assert f"an arm reaches {SHOULDER_REACH_M:.2f} m)" in words


def test_a_gripper_that_holds_something_takes_nothing_else(robot) -> None:
    state = _state(robot, "bread_island")
    state.senses.held = {"right": "bread"}
    with pytest.raises(NodeFailure, match="the right gripper already holds the bread"):
        where_to_take(state, "right", state.senses.perceive("knife"))


# -- where to stand ---------------------------------------------------------------------------------


def test_places_to_stand_are_here_first_then_facing_the_worktop_nearest_first(robot) -> None:
    """Each place faces the island from STAND_OFF_M outside one of its edges, the nearest to
    where the robot stands first."""
    state = _state(robot, "pour_island")
    points = [state.senses.detect(name).translation for name in ("cup1", "cup2")]
    places = stand_candidates(state, points)
    assert np.allclose(places[0], state.here()) and len(places) > 10
    (cx, cy), (sx, sy) = state.kitchen.surfaces["island"].center, state.kitchen.surfaces["island"].size
    edges = {0.0: (0, cx - sx / 2 - STAND_OFF_M), math.pi: (0, cx + sx / 2 + STAND_OFF_M),
             math.pi / 2: (1, cy - sy / 2 - STAND_OFF_M), -math.pi / 2: (1, cy + sy / 2 + STAND_OFF_M)}
    for place in places[1:]:
        axis, line = next(edge for yaw, edge in edges.items() if abs(math.remainder(place[2] - yaw, 2 * math.pi)) < 1e-9)
        assert place[axis] == pytest.approx(line)
    distances = [float(norm(p[:2] - state.here()[:2])) for p in places[1:]]
    assert distances == sorted(distances)


def test_a_place_turned_side_on_is_offered_only_after_every_facing_one(robot) -> None:
    """With an arm's side to the worktop a base stands nearer to reach further in: those places
    come after every place facing it, which keep their order."""
    state = _state(robot, "bread_island")
    at = state.senses.detect("knife").translation
    facing = stand_candidates(state, [at])
    both = stand_candidates(state, [at], side_to=("right",))
    assert len(both) > len(facing)
    assert all(np.allclose(a, b) for a, b in zip(both, facing))
    turned = [math.remainder(p[2] - f[2], 2 * math.pi) for p in both[len(facing):] for f in facing[1:]
              if np.allclose(p[:2], f[:2], atol=0.15)]
    assert turned and all(abs(abs(t) - math.pi / 2) < 1e-9 for t in turned)


def test_the_map_of_where_the_base_may_stand_is_made_once_per_state(robot, monkeypatch) -> None:
    """A search along a worktop asks for the map of where the base may stand, the arms as they
    are, a few times from one state: it is made once. A state with an object moved makes its
    own, and finds the places a state that never had a map finds."""
    import cutpour.planning.standing as standing

    built = []
    real = standing.standable

    def counted(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        built.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(standing, "standable", counted)
    state = _state(robot, "pour_island")
    cup1, cup2 = (state.senses.detect(name).translation for name in ("cup1", "cup2"))
    first = stand_candidates(state, [cup1, cup2])
    stand_candidates(state, [cup2])
    stand_candidates(state, [cup1], side_to=("right",))
    assert len(built) == 1
    assert all(np.array_equal(a, b) for a, b in zip(first, stand_candidates(state, [cup1, cup2])))
    fresh = _state(robot, "pour_island", cup2=[-0.75, 0.6])
    moved = state.with_object_moved("cup2", fresh.senses.detect("cup2"))
    found = stand_candidates(moved, [cup1, cup2])
    assert len(built) == 2
    expected = stand_candidates(fresh, [cup1, cup2])
    assert len(built) == 3 and len(found) == len(expected)
    assert all(np.array_equal(a, b) for a, b in zip(found, expected))


# -- the arm planner ----------------------------------------------------------------------------------


def _across(robot: RobotModel, height_m: float) -> tuple[ArmPlanner, Move]:
    """The right gripper, pointing down, from 0.25 m to the right of the robot's centre line to
    0.1 m to the left of it, ``height_m`` over the island, the bread lying across the way."""
    state = _state(robot, "bread_island", bread=[-0.8, 1.0])
    planner = ArmPlanner(state, Carrying(state))
    guard = planner.guard("right")
    start_pose = down_pose(np.array([-0.8, 1.25, 0.9 + height_m]), np.array([1.0, 0.0, 0.0]))
    goal_pose = down_pose(np.array([-0.8, 0.8, 0.9 + height_m]), np.array([1.0, 0.0, 0.0]))
    start = planner.clear_solution("right", FrameTask(FRAME, planner.to_base(start_pose)), state.joint_positions(),
                                   guard)
    goal = planner.clear_solution("right", FrameTask(FRAME, planner.to_base(goal_pose)), start.positions, guard)
    assert start.success and goal.success
    return planner, Move("right", FRAME, goal_pose, start.positions, goal.positions, guard, "across", 0.8)


def test_a_move_clear_in_joint_space_goes_straight_there(robot) -> None:
    planner, move = _across(robot, 0.10)
    trajectory = planner.path_to(move)
    assert planner.way == "JointMove"
    assert np.allclose(trajectory.positions[0], move.start) and np.allclose(trajectory.final, move.goal)
    assert move.guard.check(trajectory.positions).collision is None


def test_a_move_through_the_bread_goes_over_the_top_of_it(robot) -> None:
    """5 cm over the island, the joint move and the straight line both pass through the bread
    (10 cm high): the gripper goes up VIA_HEIGHT_M over the higher end, across and down, and
    the collision check the planner made is kept for the leaf that runs it."""
    planner, move = _across(robot, 0.05)
    straight = joint_motion(robot, move.start, move.goal, velocity_scale=move.velocity_scale)
    assert move.guard.check(straight.positions).collision is not None
    trajectory = planner.path_to(move)
    assert planner.way == "OverTheTop"
    heights = [planner.frame_pose(FRAME, q).translation[2] for q in trajectory.positions]
    assert max(heights) == pytest.approx(move.goal_world.translation[2] + VIA_HEIGHT_M, abs=2e-3)
    assert move.guard.check(trajectory.positions).collision is None
    assert planner.checks[id(trajectory)][0] is trajectory


def _frame_path(planner: ArmPlanner, trajectory) -> np.ndarray:  # noqa: ANN001
    return np.array([planner.frame_pose(FRAME, q).translation for q in trajectory.positions])


def test_each_way_on_its_own_ends_at_the_goal_clear_of_everything_and_keeps_its_shape(robot) -> None:
    """Each way asked for the move 10 cm over the island (clear): the line keeps to its line, over
    the top rises VIA_HEIGHT_M over the higher end, in from the side comes level from SIDE_IN_M
    beside the goal, a swing ends over the goal and comes down from SWING_OVER_M, a sampled path
    reaches the goal through corners; every one ends at the goal with nothing hit."""
    planner, move = _across(robot, 0.10)
    goal, start = move.goal_world.translation, planner.frame_pose(FRAME, move.start).translation
    paths = {}
    for way in WAYS:
        trajectory = way.plan(planner, move)
        assert trajectory is not None, type(way).__name__
        assert move.guard.check(trajectory.positions).collision is None
        path = paths[type(way).__name__] = _frame_path(planner, trajectory)
        assert float(norm(path[-1] - goal)) < 1e-3, type(way).__name__
    line = goal - start
    off_line = [float(norm(np.cross(p - start, line))) / float(norm(line)) for p in paths["AlongTheLine"]]
    assert max(off_line) < 2e-3
    assert paths["OverTheTop"][:, 2].max() == pytest.approx(goal[2] + VIA_HEIGHT_M, abs=2e-3)
    beside = [goal + SIDE_IN_M * side for axis in level_axes(move.goal_world) for side in (axis, -axis)]
    assert min(float(norm(p - b)) for p in paths["InFromTheSide"] for b in beside) < 2e-3
    assert paths["InFromTheSide"][:, 2].max() == pytest.approx(goal[2], abs=2e-3)  # level all the way
    assert paths["Swing"][:, 2].max() == pytest.approx(goal[2] + SWING_OVER_M[0], abs=2e-3)


def test_with_the_bread_in_the_way_the_line_is_refused_and_every_other_way_goes_round(robot) -> None:
    planner, move = _across(robot, 0.05)
    assert AlongTheLine().plan(planner, move) is None
    for way in WAYS[1:]:
        trajectory = way.plan(planner, move)
        assert trajectory is not None and move.guard.check(trajectory.positions).collision is None, type(way).__name__
        path = _frame_path(planner, trajectory)
        assert float(norm(path[-1] - move.goal_world.translation)) < 1e-3
        assert path[:, 2].max() > move.goal_world.translation[2] + 0.04  # over the bread, 10 cm high


def test_the_ways_are_tried_in_order_and_those_from_the_side_only_when_asked(robot) -> None:
    assert [type(way).__name__ for way in WAYS] == ["AlongTheLine", "OverTheTop", "InFromTheSide", "Swing", "Sampled"]
    assert [way.sideways for way in WAYS] == [False, False, True, True, True]
    planner, move = _across(robot, 0.05)
    over = OverTheTop().routes(planner, move)
    assert len(over) == 1 and len(over[0]) == 3
    sides = InFromTheSide().routes(planner, move)
    assert len(sides) == 4 * len(level_axes(move.goal_world))  # each axis both ways, straight or over
    assert all(route[-1] is move.goal_world for route in sides)


def test_a_what_if_leaves_the_state_it_was_made_from_as_it_was(robot) -> None:
    state = _state(robot, "bread_island")
    here, joints = state.here(), state.joint_positions()
    there = state.standing_at(np.array([-1.9, 0.9, 0.0])).with_torso_at(0.31)
    assert np.allclose(there.here(), [-1.9, 0.9, 0.0])
    assert there.joint_positions()[robot.joint_index("torso_lift_joint")] == pytest.approx(0.31)
    assert np.allclose(state.here(), here) and np.array_equal(state.joint_positions(), joints)
    moved = pin.SE3(np.eye(3), np.array([-0.9, 0.7, 0.95]))
    assert np.allclose(there.with_object_moved("bread", moved).senses.detect("bread").translation, moved.translation)
    assert not np.allclose(there.senses.detect("bread").translation, moved.translation)


# -- a cut's search -------------------------------------------------------------------------------


def _cut(state: PlanningState, food_name: str, moving: bool):  # noqa: ANN202
    food = state.senses.perceive(food_name)
    cut = food.knowledge.cut
    tool = next(n for n in state.senses.visible() if state.senses.perceive(n).type == cut.tool)
    return CutSearch(state.robot).search(state, food, cut, cut.thickness, ["right", "left"], tool, moving)


def test_a_cut_in_reach_is_planned_from_here_the_knife_in_the_right_hand(robot) -> None:
    """bread_island: the 0.2 m loaf in 20 mm slices, one kept for the holding hand; the knife
    in the right hand, the left holds the end on its side; each slice across the loaf."""
    state = _state(robot, "bread_island")
    choice = _cut(state, "bread", moving=False)
    assert choice.here and np.allclose(choice.stand, state.here()) and np.allclose(choice.knife_stand, choice.stand)
    assert (choice.tool, choice.knife_arm, choice.hold_arm) == ("knife", "right", "left")
    assert [s.index for s in choice.slices] == list(range(1, 10)) and {s.of for s in choice.slices} == {9}
    bread = state.senses.detect("bread")
    along = [float(bread.actInv(np.array(s.at))[0]) for s in choice.slices]
    assert np.allclose(np.diff(along), np.diff(along)[0]) and abs(np.diff(along)[0]) == pytest.approx(0.02)
    hold_side = float(bread.actInv(state.frame_pose(PR2_GRIPPER_FRAMES["left"]).translation)[0])
    assert np.sign(choice.hold_x) == np.sign(hold_side)  # the end nearer the left hand
    assert choice.slices[0].over_joints and choice.slices[-1].over_joints  # the straight cut down found there
    assert all(s.over_joints is None for s in choice.slices[1:-1])


def test_a_cut_out_of_reach_here_says_why_and_with_moving_drives_to_the_far_side(robot) -> None:
    state = _state(robot, "bread_island_far_side")
    with pytest.raises(NodeFailure, match=r"^the right arm cannot reach the knife \(\d+ mm short\); the left arm"):
        _cut(state, "bread", moving=False)
    choice = _cut(state, "bread", moving=True)
    island = state.kitchen.surfaces["island"]
    assert not choice.here and np.allclose(choice.knife_stand, choice.stand)
    assert choice.stand[0] == pytest.approx(island.center[0] - island.size[0] / 2 - STAND_OFF_M)
    assert choice.stand[2] == pytest.approx(0.0)  # facing the island from its far side


def test_a_weisswurst_out_of_reach_here_is_cut_from_the_island_s_far_side(robot) -> None:
    """The weisswurst at the island's far side: neither arm reaches its ends from where the
    robot stands (said before anything moves); with moving, the cut is from the far edge."""
    state = _state(robot, "weisswurst_island", weisswurst=[-1.5, 0.88])
    with pytest.raises(NodeFailure, match=r"cannot reach the weisswurst's end \(\d+ mm short\)"):
        _cut(state, "weisswurst", moving=False)
    choice = _cut(state, "weisswurst", moving=True)
    island = state.kitchen.surfaces["island"]
    assert not choice.here
    assert choice.stand[0] == pytest.approx(island.center[0] - island.size[0] / 2 - STAND_OFF_M)
    assert choice.stand[2] == pytest.approx(0.0)  # facing the island from its far side


def test_a_food_no_place_reaches_is_to_be_put_nearer_an_edge(robot) -> None:
    """The weisswurst at the island's centre, 0.45 m from every edge: no cut reaches it from
    anywhere, and the answer says what is out of reach from where it comes closest; the food
    is to be moved 0.2 m in from an edge, from a place beside the island that reaches it."""
    state = _state(robot, "weisswurst_island", weisswurst=[-1.13, 0.9])
    with pytest.raises(NodeFailure) as failure:
        _cut(state, "weisswurst", moving=True)
    assert "and from no place to stand along the worktop" in str(failure.value)
    assert re.search(r"where it comes closest, \[-?\d+\.\d\d, -?\d+\.\d\d\], the weisswurst is 0\.\d\d m "
                     rf"from a shoulder; an arm reaches {SHOULDER_REACH_M:.2f} m", str(failure.value)), failure.value
    food = state.senses.perceive("weisswurst")
    _, move = CutSearch(robot).move_food(state, food, food.knowledge.cut, food.knowledge.cut.thickness,
                                         ["right", "left"], "knife")
    island = state.kitchen.surfaces["island"]
    edges = (island.center[0] - island.size[0] / 2, island.center[0] + island.size[0] / 2)
    assert min(move.spot[0] - edges[0], edges[1] - move.spot[0]) < 0.3, move
    assert from_shoulders(state, move.stand, move.spot, move.arm) <= SHOULDER_REACH_M


def test_a_knife_the_asked_arm_cannot_reach_is_taken_by_the_other(robot) -> None:
    """The knife far on the robot's left: the right arm asked for cannot reach it (said before
    anything moves); with any free arm, the left takes it from where the robot stands."""
    state = _state(robot, "bread_island", knife=[-0.8, 0.3], bread=[-0.95, 0.95])
    food = state.senses.perceive("bread")
    cut = food.knowledge.cut
    with pytest.raises(NodeFailure, match=r"^the right arm cannot reach the knife \(\d+ mm short\)$"):
        CutSearch(robot).search(state, food, cut, cut.thickness, ["right"], "knife", False)
    choice = CutSearch(robot).search(state, food, cut, cut.thickness, ["right", "left"], "knife", True)
    assert choice.here and (choice.knife_arm, choice.hold_arm) == ("left", "right")


# -- the retreat after a slice ------------------------------------------------------------------------


def _over_the_island(robot: RobotModel, bread_over_m: float | None = None) -> tuple[PlanningState, np.ndarray]:
    """bread_island's state with the right gripper pointing down 12 cm over the island, 0.6 m
    in front of the robot (where a slice ends); the bread hanging ``bread_over_m`` over the
    worktop above it, when given (something in the way up)."""
    from cutpour.kinematics import pose_from_xyz_rpy
    from cutpour.planning.state import SeenObject

    state = _state(robot, "bread_island")
    planner = ArmPlanner(state, Carrying(state))
    over = down_pose(np.array([-0.9, 1.0, 1.02]), np.array([1.0, 0.0, 0.0]))
    reached = planner.clear_solution("right", FrameTask(FRAME, planner.to_base(over)), state.joint_positions(),
                                     planner.guard("right"))
    assert reached.success
    state.senses.joints = reached.positions
    if bread_over_m is not None:
        bread = state.senses.objects["bread"]
        state.senses.objects = {**state.senses.objects, "bread": SeenObject(
            bread.seen, pose_from_xyz_rpy([-0.9, 1.0, 0.9 + bread_over_m], [0.0, 0.0, 0.0]))}
    return state, reached.positions


def test_a_retreat_tries_its_thirteen_ways_in_order(robot) -> None:
    state, _ = _over_the_island(robot)
    ways = retreat_ways(state, "right", 0.12)
    assert [(w.how, w.where) for w in ways[:4]] == [("line", "straight up"), ("line", "up and back"),
                                                    ("line", "up and away from the other gripper"),
                                                    ("line", "half as high and twice as far back")]
    assert [w.how for w in ways] == ["line"] * 4 + ["move"] * 4 + ["loosely"] * 4 + ["line"]
    here = state.frame_pose(FRAME).translation
    assert np.allclose(ways[0].target.translation, here + [0.0, 0.0, 0.12])
    assert np.allclose(ways[-1].target.translation, here + [0.0, 0.0, 0.06])
    back = ways[1].target.translation - here
    assert back[2] == pytest.approx(0.12) and float(norm(back[:2])) == pytest.approx(RETRACT_ASIDE_M)
    assert float(matmul(back[:2], state.base.translation[:2] - here[:2])) > 0  # towards the robot


def test_a_retreat_with_nothing_above_goes_straight_up(robot) -> None:
    state, positions = _over_the_island(robot)
    planner = ArmPlanner(state, Carrying(state))
    trajectory, way = plan_retreat(planner, "right", retreat_ways(state, "right", 0.12), positions)
    assert (way.how, way.where) == ("line", "straight up")
    assert np.allclose(state.frame_pose(FRAME, trajectory.final).translation, way.target.translation, atol=2e-3)


def test_a_retreat_after_the_last_slice_lifts_the_knife_straight_up_out_of_the_loaf(robot) -> None:
    """The knife held as pick_up takes it, its blade 2 cm over bread_island's loaf (where the
    last slice_up leaves it): the knife is one of the held things the motion is checked with,
    and it goes straight up by the height asked."""
    from cutpour.planning.grasps import top_grasp
    from cutpour.planning.state import HeldThing

    state = _state(robot, "bread_island")
    knife, knife_pose = state.senses.perceive("knife"), state.senses.detect("knife")
    grasp = top_grasp(knife, knife_pose)
    in_gripper = grasp.actInv(knife_pose)
    bread = state.senses.detect("bread")
    top = bread.translation[2] + state.senses.perceive("bread").half[2]
    hanging = float(matmul(grasp.rotation, in_gripper.translation)[2])  # the knife's centre under the grip
    over = pin.SE3(grasp.rotation, np.array([bread.translation[0], bread.translation[1] + 0.05,
                                             top + 0.02 + float(knife.half.min()) - hanging]))
    planner = ArmPlanner(state, Carrying(state))
    reached = planner.clear_solution("right", FrameTask(FRAME, planner.to_base(over)), state.joint_positions(),
                                     planner.guard("right"))
    assert reached.success
    state.senses.joints, state.senses.held = reached.positions, {"right": "knife"}
    state.memory.grasps["right"] = HeldThing("knife", in_gripper, knife.half.copy())
    planner = ArmPlanner(state, Carrying(state))
    assert planner.guard("right").scene.held["right"].name == "knife"  # checked as part of the arm
    trajectory, way = plan_retreat(planner, "right", retreat_ways(state, "right", 0.12), reached.positions)
    assert (way.how, way.where) == ("line", "straight up")
    rise = (state.frame_pose(FRAME, trajectory.final) * in_gripper).translation - (over * in_gripper).translation
    assert np.allclose(rise, [0.0, 0.0, 0.12], atol=2e-3)


def test_a_retreat_blocked_above_takes_the_next_way_that_is_clear(robot) -> None:
    """The bread hanging 35 cm over the worktop, its bottom a little over the gripper's top:
    up is blocked for the palm, and the first way that is clear goes aside."""
    state, positions = _over_the_island(robot, bread_over_m=0.35)
    planner = ArmPlanner(state, Carrying(state))
    trajectory, way = plan_retreat(planner, "right", retreat_ways(state, "right", 0.12), positions)
    assert way.where != "straight up"
    assert planner.guard("right").check(trajectory.positions).collision is None
    assert state.frame_pose(FRAME, trajectory.final).translation[2] > state.frame_pose(FRAME).translation[2] + 0.1


# -- a pour's search --------------------------------------------------------------------------------


def _pour(robot: RobotModel, name: str, moving: bool, **at: list[float]):  # noqa: ANN202
    """Scenario ``name``'s pour (its objects moved to ``at``) searched as resolve_pour does with
    its defaults (any arm and side, the angle from the source's shape and beads), from here only
    or (``moving``) from anywhere: the search, and what it found (None, and why not from here)."""
    loaded = load_scenario(name)
    state = _state(robot, name, **at)
    asked = loaded.scenario.task.with_
    source, target = state.senses.perceive(asked["source"]), state.senses.perceive(asked["target"])
    contents = loaded.scenario.objects[source.name].contents or source.knowledge.contents
    state.senses.beads = {source.name: contents.particles}
    angle = flow_angle_deg(source.knowledge, contents.particles, contents.radius)
    extra = max(emptying_angle_deg(source.knowledge, contents.radius), angle + FEEL_LEAD_DEG) - angle
    points = [state.senses.detect(n).translation for n in (source.name, target.name)]
    search = PourSearch(robot, extra, allow_short=True, raise_torso=False)
    reasons, _ = search.search(state, PourAsk(["right", "left"], "auto", None, source, target, angle, None),
                               stand_candidates(state, points) if moving else [state.here()], points, moving, None)
    return state, search, reasons


def test_a_pour_in_reach_is_planned_from_here_with_the_nearer_arm_from_its_side(robot) -> None:
    """pour_sink: cup1 to the right of cup2, in front of the robot: the right arm takes it and
    pours from cup2's right side, standing where it is, the torso as it is."""
    state, search, reasons = _pour(robot, "pour_sink", moving=False)
    assert reasons is None
    choice = search.choice()
    assert (choice.pour_arm, choice.pour.side, choice.held) == ("right", "right", False)
    assert np.allclose(choice.stand.xy, state.here()[:2]) and choice.source_stand == choice.stand
    assert choice.torso == pytest.approx(0.2) and choice.said == "pour from the right of the cup2 with the right arm"
    assert choice.pour.max_angle_deg > choice.pour.angle_deg  # room to tip further to empty it
    assert choice.pour.beads.source == 40 and choice.pour.beads.target == 0


def test_a_pour_out_of_reach_here_takes_the_source_at_one_place_and_pours_from_another(robot) -> None:
    """pour_sink_apart: the cups 1.1 m apart along the sink area, out of one place's reach: from
    here the right arm falls short of cup1; moving, it takes cup1 standing in front of it and
    pours standing in front of cup2, the grasp turned as the base turns on the way."""
    state, _, reasons = _pour(robot, "pour_sink_apart", moving=False)
    assert reasons and reasons[0].startswith("right side with the right arm: cannot reach the way to the source (")
    state, search, reasons = _pour(robot, "pour_sink_apart", moving=True)
    assert reasons is None
    choice = search.choice()
    cup1, cup2 = (state.senses.detect(n).translation for n in ("cup1", "cup2"))
    assert choice.source_stand != choice.stand
    assert abs(choice.source_stand.xy[1] - cup1[1]) < abs(choice.source_stand.xy[1] - cup2[1])
    assert abs(choice.stand.xy[1] - cup2[1]) < abs(choice.stand.xy[1] - cup1[1])
    assert f"(the cup1 taken at {choice.source_stand.xy})" in choice.said


def test_a_pour_from_two_places_pours_from_the_one_nearest_the_target_s_shoulder(robot) -> None:
    """cup1 0.38 m into the island from the robot's edge, cup2 at its far corner (pour_island case
    77 of seed 1): no one place has both in reach; the five places to pour from that were tried
    were once the nearest to the robot, all along the far end's edge with cup2 at the end of an
    arm's reach. Those nearest a shoulder to cup2 are tried first, and the first is chosen."""
    state, search, reasons = _pour(robot, "pour_island", moving=True, cup1=[-1.057388, 0.856353],
                                   cup2=[-1.243619, 1.584678])
    assert reasons is None
    choice = search.choice()
    assert "(the cup1 taken at" in choice.said
    cup2 = state.senses.detect("cup2").translation
    nearest = min((p for p in stand_candidates(state, [cup2])[1:]), key=lambda p: from_shoulders(state, p, cup2))
    assert np.allclose(choice.stand.xy, nearest[:2], atol=1e-4)



def test_a_recorded_state_reads_back_to_the_same_bits(robot) -> None:
    """A planning state written down (cutpour.planning.record) and read back is the same to the
    last bit: the senses, the memory, the tool frames, the typed plans among the parameters;
    what makes a leaf planned again from a run's record plan what it planned in the run."""
    import json

    from cutpour.planning.record import record_state, restore_state
    from cutpour.planning.state import HeldThing
    from cutpour.plans import SlicePlan, Stand

    loaded = load_scenario("bread_island")
    state = scenario_state(loaded.scenario, loaded.kitchen, loaded.knowledge, RobotModel.pr2())
    grip = pin.SE3(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3), np.array([0.01, -0.02, 0.123456789]))
    state.memory.grasps["right"] = HeldThing("knife", grip, np.array([0.1, 0.01, 0.02]))
    state.senses.held = {"right": "knife"}
    state.robot.add_tool_frame("right_held_tool_edge", FRAME, grip.inverse())
    params = {"arm": "right", "slice": SlicePlan(1, 9, [-0.9, 0.8512345678, 0.95], True, [0.1, 0.2]),
              "stand": Stand.of(-0.3, 0.9, math.pi), "x": 0.1 + 0.2}
    text = json.dumps(record_state(state, params))
    again, read = restore_state(json.loads(text), RobotModel.pr2(), loaded.knowledge, loaded.kitchen)
    assert read == params
    assert np.array_equal(again.joint_positions(), state.joint_positions())
    assert np.array_equal(again.base.homogeneous, state.base.homogeneous)
    for name in state.senses.visible():
        assert np.array_equal(again.senses.detect(name).homogeneous, state.senses.detect(name).homogeneous)
        assert np.array_equal(again.senses.perceive(name).half, state.senses.perceive(name).half)
    assert again.senses.holding("right") == "knife" and again.senses.holding("left") is None
    assert np.array_equal(again.grasps["right"].in_gripper.homogeneous, grip.homogeneous)
    edge = "right_held_tool_edge"
    assert np.array_equal(again.robot.frame_pose(again.joint_positions(), edge).homogeneous,
                          state.robot.frame_pose(state.joint_positions(), edge).homogeneous)
