"""The base drives: timed paths within the PR2's speed and acceleration limits, and move_base,
which goes around the island on the floor with nothing of the robot passing through anything
(the replay check of the collision tests), and says why when it cannot."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import MotionError
from cutpour.kinematics.base_motion import PR2_BASE_LIMITS, base_path
from cutpour.kinematics.base_planner import standable
from cutpour.kinematics.collision import CollisionScene, Shape
from cutpour.files.scenario import load_scenario
from cutpour.planning.cut import CutSearch
from cutpour.planning.failure import NodeFailure
from cutpour.planning.state import scenario_state
from cutpour.running.replay import replay
from cutpour.running.scenario_run import RunOptions, run_scenario

SCENARIOS = Path(__file__).parent / "scenarios"

DRIVE_TREE = """name: drive_to
doc: park both arms, drive to a pose.
params:
  pose: {required: true}
root:
  sequence:
    children:
      - park_arms: {arms: both}
      - move_base: {pose: $pose}
"""


def test_a_base_path_keeps_to_the_speed_and_acceleration_limits() -> None:
    path = base_path([[0.0, 0.0, 0.0], [1.0, 0.5, 0.0], [1.0, 0.5, 3.0], [1.02, 0.5, 3.0]])
    dt = 1 / 240
    poses = np.array([path.sample(t) for t in np.arange(0.0, path.duration + dt, dt)])
    velocity = np.diff(poses, axis=0) / dt
    speed = np.hypot(velocity[:, 0], velocity[:, 1])
    assert speed.max() <= PR2_BASE_LIMITS.speed_m_s + 1e-6
    assert np.abs(velocity[:, 2]).max() <= PR2_BASE_LIMITS.turn_rad_s + 1e-6
    assert np.abs(np.diff(speed) / dt).max() <= PR2_BASE_LIMITS.accel_m_s2 + 1e-3
    assert np.abs(np.diff(velocity[:, 2]) / dt).max() <= PR2_BASE_LIMITS.turn_accel_rad_s2 + 1e-3
    assert np.allclose(path.sample(path.duration), [1.02, 0.5, 3.0])
    assert base_path([[0, 0, 3.0], [0, 0, -3.0]]).final[2] == pytest.approx(2 * math.pi - 3.0)  # the short way


def _scenario(tmp_path: Path, pose: str) -> Path:
    trees = tmp_path / "trees"
    trees.mkdir(exist_ok=True)
    (trees / "drive_to.yaml").write_text(DRIVE_TREE)
    scenario = tmp_path / "drive.yaml"
    scenario.write_text(f"""name: drive
kitchen: kitchen
robot: {{base: {{xy: [-0.3, 0.9], yaw_deg: 180}}, torso: 0.2}}
objects:
  cup1: {{type: cup, on: island, at: [-0.85, 0.65]}}
tree_dirs: [{trees}]
task: {{tree: drive_to, with: {{pose: {pose}}}}}
expect: {{status: success}}
""")
    return scenario


def test_move_base_goes_around_the_island_touching_nothing(tmp_path: Path) -> None:
    report, _, loaded = run_scenario(str(_scenario(tmp_path, "{xy: [-2.0, 0.9], yaw_deg: 0}")),
                                     RunOptions(out=tmp_path / "out"))
    assert report.status == "success", report.failures
    states = np.load(tmp_path / "out" / "states.npz")
    base = states["base"]
    assert np.allclose(base[0], [-0.3, 0.9, math.pi], atol=1e-6)
    assert np.linalg.norm(base[-1][:2] - [-2.0, 0.9]) < 0.01 and abs(base[-1][2]) < 0.02
    steps = np.diff(base[:, :2], axis=0) / np.diff(states["t"])[:, None]
    assert np.hypot(steps[:, 0], steps[:, 1]).max() <= PR2_BASE_LIMITS.speed_m_s + 1e-3
    assert (base[:, 1] < -0.2).any() or (base[:, 1] > 2.0).any()  # around an end: the island is in the way
    assert replay(tmp_path / "out" / "states.npz", loaded.kitchen).frames == 0


def test_move_base_says_why_it_cannot(tmp_path: Path) -> None:
    report, _, _ = run_scenario(str(_scenario(tmp_path, "{xy: [-1.1, 0.9], yaw_deg: 0}")),  # inside the island
                                RunOptions(out=tmp_path / "out"))
    assert report.status == "failure"
    reason = report.failures[0]["reason"]
    # the base is inside the island; the cup on the island's top stands over the base's height
    assert reason.startswith("the base cannot stand at [-1.10, 0.90]") and reason.endswith("within 15 mm of the island")


def test_the_base_stands_under_what_lies_on_the_worktop_not_beside_what_stands_on_the_floor(pr2) -> None:
    """A slice lying at a worktop's edge, over the front of the base, is 0.9 m above it: the
    base may stand there (it had been held where it stood, "within 15 mm of the food_slice_1",
    cut_island case 167 of seed 7). A post of the same outline that stands on the floor
    blocks it."""
    worktop_half = np.array([0.3, 0.6, 0.45])
    worktop = ("worktop", Shape.box(worktop_half), pin.SE3(np.eye(3), np.array([0.4 + 0.3, 0.0, 0.45])))
    positions = pr2.parked(pr2.neutral())
    here = (0.0, 0.0, 0.0)
    for height, bottom, blocks in ((0.02, 0.9, False), (0.46, 0.0, True)):
        piece = ("food_slice_1", Shape.box([0.03, 0.05, height]),
                 pin.SE3(np.eye(3), np.array([0.36, 0.0, bottom + height])))  # over the base's front edge
        scene = CollisionScene(pr2)
        scene.set_obstacles([worktop, piece])
        assert standable(scene, positions, None)(here) is not blocks, (bottom, blocks)


def test_a_knife_too_far_in_is_taken_with_the_arm_side_to_the_worktop(pr2) -> None:
    """A knife 0.39 m into the sink area (cut_sink case 58 of seed 7): from every place facing
    the worktop both arms fall short of it. The cut's search has the base turn its right side
    to the worktop to take it (that shoulder 0.15 m nearer the edge), then cut facing it."""
    loaded = load_scenario(str(SCENARIOS / "knife_far_in_at_the_sink.yaml"))
    state = scenario_state(loaded.scenario, loaded.kitchen, loaded.knowledge, pr2)
    food = state.senses.perceive("food")
    search = CutSearch(pr2)
    with pytest.raises(NodeFailure, match=r"^the right arm cannot reach the knife \(\d+ mm short\); the left arm"):
        search.search(state, food, food.knowledge.cut, food.knowledge.cut.thickness, ["right", "left"], "knife", False)
    choice = search.search(state, food, food.knowledge.cut, food.knowledge.cut.thickness, ["right", "left"],
                           "knife", True)
    assert choice.knife_arm == "right" and not choice.here
    assert choice.knife_stand[2] == pytest.approx(math.pi / 2)  # the right side to the worktop, to take it
    assert choice.stand[2] == pytest.approx(0.0)  # facing it, to cut


def _lowest_over(scene: CollisionScene, positions: np.ndarray, beyond_x: float) -> tuple[str, float]:
    """The robot's body that reaches lowest of those that reach beyond ``beyond_x`` (base at the
    origin, facing +x): its name and the height of its lowest point (m)."""
    robot = scene.robot
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, robot.to_q(positions))
    best = ("", math.inf)
    for body in scene.links:
        if not hasattr(body.geometry, "points"):
            continue
        pose = data.oMi[body.joint] * body.placement
        placed = (pose.rotation @ np.asarray(body.geometry.points()).T).T + pose.translation
        if placed[:, 0].max() > beyond_x and placed[:, 2].min() < best[1]:
            best = (body.name, float(placed[:, 2].min()))
    return best


def test_where_the_base_may_not_stand_it_says_what_is_in_the_way(pr2) -> None:
    """The free space the base planner searches and the reason it gives agree. A slice's top
    rounded up to the cm had made the free space up to 5 mm taller than the slice, so that a
    hand held just over the margin above it could not leave where it stood ("... within 15 mm
    of the floor's edge", naming nothing: cut_island case 23 of seed 1). With the lowest hand
    2 mm over the slice and its margin, the top rounding up by 4 mm, the base may stand; 4 mm
    lower, it may not, and the slice is named."""
    from cutpour.kinematics.base_planner import DRIVE_MARGIN_M, _in_the_way

    torso = list(pr2.joint_names).index("torso_lift_joint")
    positions = pr2.neutral()  # the arms out in front, the hands over the worktop
    positions[torso] = 0.27
    scene = CollisionScene(pr2)
    desk = 0.70  # a low worktop, the arms 8 cm over it and over a slab on it
    name, low = _lowest_over(scene, positions, 0.4 - DRIVE_MARGIN_M - 0.01)
    assert low > desk + 0.05, (name, low)
    # up a little more, until the slice top under that part's margin is x.xx6 m: rounded, 4 mm up
    wanted = low - DRIVE_MARGIN_M - 0.002
    lift = (0.006 - wanted % 0.01) % 0.01
    positions[torso] += lift
    for clearance, free in ((0.002, True), (-0.002, False)):
        top = low + lift - DRIVE_MARGIN_M - clearance
        worktop = ("worktop", Shape.box([0.3, 0.6, desk / 2]), pin.SE3(np.eye(3), np.array([0.7, 0.0, desk / 2])))
        slab = ("food_slice_1", Shape.box([0.3, 0.6, (top - desk) / 2]),
                pin.SE3(np.eye(3), np.array([0.7, 0.0, (top + desk) / 2])))
        scene.set_obstacles([worktop, slab])
        here = np.zeros(3)
        assert standable(scene, positions, None)(here) is free, (name, top, clearance)
        assert _in_the_way(scene, positions, here, DRIVE_MARGIN_M) == ([] if free else ["the food_slice_1"])


def test_the_knife_is_carried_over_the_slices_before_the_base_drives_it_back() -> None:
    """A loaf cut from the island's +x side, its knife taken at the far -x side: retracted after
    the last slice, the knife and the arm holding it were within the base's 15 mm of slices 7
    to 9, and the base could not leave ("the base cannot leave [-0.32, 1.06]", cut_island case 19
    of seed 1). cut.yaml carries the knife over what lies on the worktop first, and drives: the
    base planner, from the states the run's robot was in as carry_the_knife and then
    back_to_the_knife began (tests/states/), finds no way before the carry and one after it."""
    from planning_states import base_path_to, restored

    _, params, _ = restored("knife_carried_back")  # move_base back to the knife's place
    with pytest.raises(MotionError, match=r"the base cannot leave \[-0\.32, 1\.06\]: .* within 15 mm of the food_slice"):
        base_path_to("knife_before_carry", params["pose"])
    assert len(base_path_to("knife_carried_back", params["pose"])) >= 2




def _box(name: str, cx: float, cy: float, hx: float, hy: float, half_height: float = 0.45) -> tuple:
    return name, Shape.box([hx, hy, half_height]), pin.SE3(np.eye(3), np.array([cx, cy, half_height]))


def _planned(scene: CollisionScene, positions: np.ndarray, start: list, goal: list) -> tuple[np.ndarray | None, int, str]:
    """The way plan_base_path finds on a 5 x 5 m floor, the planning steps it took, and why
    not when it found none."""
    from cutpour.kinematics.base_planner import plan_base_path
    from cutpour.kinematics.steps import counting

    steps = [0]

    def meter() -> None:
        steps[0] += 1

    with counting(meter):
        try:
            return plan_base_path(scene, positions, start, goal, (-2.5, 2.5, -2.5, 2.5)), steps[0], ""
        except MotionError as why:
            return None, steps[0], str(why)


def test_the_way_around_an_island_is_the_shortest_and_the_search_keeps_near_it(pr2) -> None:
    """The base planner steers by the shortest ways on the floor's grid around what blocks the
    base at every heading, not by the straight line to the goal, which led it into every cell
    between the robot and the island first (5,247 steps here; 1,888 now, most of them the free
    space at the headings it turns through). The way is as short as before: the grid's bound is
    never more than the way."""
    scene = CollisionScene(pr2)
    scene.set_obstacles([_box("island", 0.0, 0.0, 0.6, 0.4)])
    way, steps, why = _planned(scene, pr2.neutral(), [-1.5, 0.1, 0.0], [1.5, 0.0, 0.0])
    assert way is not None, why
    assert np.allclose(way[0], [-1.5, 0.1, 0.0]) and np.allclose(way[-1], [1.5, 0.0, 0.0])
    length = sum(float(np.hypot(*(b[:2] - a[:2]))) for a, b in zip(way[:-1], way[1:]))
    assert 3.0 < length < 3.7  # round the island's end, never through it: 3.667 m
    free = standable(scene, pr2.neutral(), (-2.5, 2.5, -2.5, 2.5))
    assert all(free(p) for p in way)
    assert steps < 2500


def test_a_goal_walled_off_is_known_to_have_no_way_before_the_search_wanders(pr2) -> None:
    """A goal the base can stand at but not reach (walls all round it): no cell outside the
    walls has a way to it on the grid, so the search stops where it starts (481 steps, the free
    space at each heading made); steered by the straight line, it tried 44,000 states first."""
    scene = CollisionScene(pr2)
    walls = [_box("north", 1.5, 0.9, 0.95, 0.05), _box("south", 1.5, -0.9, 0.95, 0.05),
             _box("east", 2.4, 0.0, 0.05, 0.9), _box("west", 0.6, 0.0, 0.05, 0.9)]
    scene.set_obstacles([_box("island", -0.3, 0.0, 0.3, 0.4), *walls])
    way, steps, why = _planned(scene, pr2.neutral(), [-1.5, 0.1, 0.0], [1.5, 0.0, 0.0])
    assert way is None and why.startswith("no way on the floor for the base from [-1.50, 0.10] to [1.50, 0.00]")
    assert steps < 1000
